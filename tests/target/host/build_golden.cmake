# cmake -DSOURCE_DIR=.. -DHOST_BUILD_DIR=.. -DOUT=golden.bin -DOUT_SCALAR=golden-scalar.bin
#       [-DSCENARIO=synchronous-faults -DLAW=paper|ride] -P build_golden.cmake
# Builds sftc-golden-vectors and sftc-golden-replay in a host tree (configured once, Release),
# writes the vectors and their scalar reference; each file is replaced only when its content
# changes.
foreach(var SOURCE_DIR HOST_BUILD_DIR OUT OUT_SCALAR)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "build_golden.cmake: -D${var}=... is required")
  endif()
endforeach()
if(NOT EXISTS ${HOST_BUILD_DIR}/CMakeCache.txt)
  execute_process(COMMAND ${CMAKE_COMMAND} -S ${SOURCE_DIR} -B ${HOST_BUILD_DIR} -G Ninja
                          -DCMAKE_BUILD_TYPE=Release
                  RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "build_golden.cmake: configuring the host build ${HOST_BUILD_DIR} failed")
  endif()
endif()
execute_process(COMMAND ${CMAKE_COMMAND} --build ${HOST_BUILD_DIR}
                        --target sftc-golden-vectors sftc-golden-replay
                RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "build_golden.cmake: building the generators in ${HOST_BUILD_DIR} failed")
endif()
if(NOT DEFINED SCENARIO)
  set(SCENARIO synchronous-faults)
endif()
if(NOT DEFINED LAW)
  set(LAW paper)
endif()
execute_process(COMMAND ${HOST_BUILD_DIR}/tests/target/host/sftc-golden-vectors --out ${OUT}.tmp
                        --scenario ${SCENARIO} --law ${LAW}
                RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "build_golden.cmake: sftc-golden-vectors failed (exit ${rc})")
endif()
file(COPY_FILE ${OUT}.tmp ${OUT} ONLY_IF_DIFFERENT)
file(REMOVE ${OUT}.tmp)
execute_process(COMMAND ${HOST_BUILD_DIR}/tests/target/host/sftc-golden-replay --in ${OUT}
                        --out ${OUT_SCALAR}.tmp
                RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "build_golden.cmake: sftc-golden-replay failed (exit ${rc})")
endif()
file(COPY_FILE ${OUT_SCALAR}.tmp ${OUT_SCALAR} ONLY_IF_DIFFERENT)
file(REMOVE ${OUT_SCALAR}.tmp)
