# Target tests of the cross presets (tools/toolchains): `ctest --preset cortex-m4f`, `cortex-m7`,
# `aarch64-linux`. The golden vectors come from a host run (host/golden_vectors.cpp), built and run
# in SFTC_HOST_BUILD_DIR at build time so they always match the current firmware and plant.
set(SFTC_HOST_BUILD_DIR ${PROJECT_SOURCE_DIR}/build/h4 CACHE PATH
    "Host build tree for the golden-vector generator")
find_package(Python3 REQUIRED COMPONENTS Interpreter)
set(sftc_golden ${CMAKE_CURRENT_BINARY_DIR}/golden-synchronous-faults.bin)
set(sftc_golden_scalar ${CMAKE_CURRENT_BINARY_DIR}/golden-synchronous-faults-scalar.bin)
# The ride law (README "Ride control") on an ISO 8608 class B road: the path the paper's
# scenarios never take, timed and checked bit-exact the same way.
set(sftc_golden_ride ${CMAKE_CURRENT_BINARY_DIR}/golden-iso-b-20-ride.bin)
set(sftc_golden_ride_scalar ${CMAKE_CURRENT_BINARY_DIR}/golden-iso-b-20-ride-scalar.bin)
add_custom_target(sftc_golden_vectors ALL
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DHOST_BUILD_DIR=${SFTC_HOST_BUILD_DIR}
          -DOUT=${sftc_golden} -DOUT_SCALAR=${sftc_golden_scalar}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/host/build_golden.cmake
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DHOST_BUILD_DIR=${SFTC_HOST_BUILD_DIR}
          -DOUT=${sftc_golden_ride} -DOUT_SCALAR=${sftc_golden_ride_scalar}
          -DSCENARIO=iso-b-20 -DLAW=ride
          -P ${CMAKE_CURRENT_SOURCE_DIR}/host/build_golden.cmake
  BYPRODUCTS ${sftc_golden} ${sftc_golden_scalar} ${sftc_golden_ride} ${sftc_golden_ride_scalar}
  COMMENT "Golden vectors: host runs of synchronous-faults and iso-b-20 (ride law, 5 s each) in ${SFTC_HOST_BUILD_DIR}"
  VERBATIM)

if(SFTC_TARGET MATCHES "^cortex-m")
  find_program(SFTC_QEMU_SYSTEM_ARM qemu-system-arm REQUIRED)
  find_program(SFTC_ARM_SIZE arm-none-eabi-size REQUIRED)
  # One instruction = 1 ns of virtual time; sleep=off lets idle (wfi) time pass instantly.
  set(sftc_qemu ${SFTC_QEMU_SYSTEM_ARM} -M ${SFTC_QEMU_MACHINE} -nographic -monitor none
      -icount shift=0,sleep=off)

  sftc_add_image(sftc_golden_test golden_mcu.cpp shadow_step.cpp)
  target_include_directories(sftc_golden_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(sftc_golden_test PRIVATE sftc_control)
  add_dependencies(sftc_golden_test sftc_golden_vectors)

  # The host's synchronous-faults inputs through Controller::step on the target: outputs bit-exact.
  add_test(NAME target_golden_vectors_match_host
    COMMAND ${sftc_qemu} -semihosting-config
            enable=on,target=native,arg=sftc_golden_test,arg=${sftc_golden},arg=${sftc_golden_scalar}
            -kernel $<TARGET_FILE:sftc_golden_test>)
  add_test(NAME target_golden_vectors_of_the_ride_law_match_host
    COMMAND ${sftc_qemu} -semihosting-config
            enable=on,target=native,arg=sftc_golden_test,arg=${sftc_golden_ride},arg=${sftc_golden_ride_scalar}
            -kernel $<TARGET_FILE:sftc_golden_test>)
  set_tests_properties(target_golden_vectors_match_host target_golden_vectors_of_the_ride_law_match_host
    PROPERTIES PASS_REGULAR_EXPRESSION "RESULT PASS" FAIL_REGULAR_EXPRESSION "RESULT FAIL" TIMEOUT 300)

  # Costs of the image (flash, RAM, step stack, instructions per step and per part) -> costs.json,
  # held to the issue's goals (set for the M4; the M7 meets them too).
  add_test(NAME target_costs_within_goals
    COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tools/target-costs.py
            --qemu ${SFTC_QEMU_SYSTEM_ARM} --machine ${SFTC_QEMU_MACHINE} --size ${SFTC_ARM_SIZE}
            --golden-elf $<TARGET_FILE:sftc_golden_test> --golden ${sftc_golden}
            --golden-scalar ${sftc_golden_scalar}
            --image-elf $<TARGET_FILE:sftc_ecu_skeleton> --target ${SFTC_TARGET}
            --out ${CMAKE_BINARY_DIR}/costs.json --check-goals)
  add_test(NAME target_costs_of_the_ride_law_within_goals
    COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tools/target-costs.py
            --qemu ${SFTC_QEMU_SYSTEM_ARM} --machine ${SFTC_QEMU_MACHINE} --size ${SFTC_ARM_SIZE}
            --golden-elf $<TARGET_FILE:sftc_golden_test> --golden ${sftc_golden_ride}
            --golden-scalar ${sftc_golden_ride_scalar}
            --image-elf $<TARGET_FILE:sftc_ecu_skeleton> --target ${SFTC_TARGET}
            --out ${CMAKE_BINARY_DIR}/costs-ride.json --check-goals)
  set_tests_properties(target_costs_within_goals target_costs_of_the_ride_law_within_goals
    PROPERTIES TIMEOUT 600)
endif()

if(SFTC_TARGET MATCHES "^cortex-m")
  # The port skeleton end to end: EcuApp over McuCanPort on the loopback mock, VALVE_CMD bytes
  # against the host EcuApp's for the same frames.
  sftc_add_image(sftc_ecu_loopback_test ecu_loopback_mcu.cpp)
  target_include_directories(sftc_ecu_loopback_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(sftc_ecu_loopback_test PRIVATE sftc_ecu_app)
  add_dependencies(sftc_ecu_loopback_test sftc_golden_vectors)
  add_test(NAME target_ecu_app_over_loopback_can_matches_host
    COMMAND ${sftc_qemu} -semihosting-config
            enable=on,target=native,arg=sftc_ecu_loopback_test,arg=${sftc_golden},arg=${sftc_golden_scalar}
            -kernel $<TARGET_FILE:sftc_ecu_loopback_test>)
  set_tests_properties(target_ecu_app_over_loopback_can_matches_host PROPERTIES
    PASS_REGULAR_EXPRESSION "RESULT PASS" FAIL_REGULAR_EXPRESSION "RESULT FAIL" TIMEOUT 300)

  # The port skeleton image boots, runs its SysTick loop and reports (INIT: nobody drives the bus).
  add_test(NAME target_ecu_skeleton_runs_its_tick_loop
    COMMAND ${sftc_qemu} -semihosting-config enable=on,target=native
            -kernel $<TARGET_FILE:sftc_ecu_skeleton>)
  set_tests_properties(target_ecu_skeleton_runs_its_tick_loop PROPERTIES
    PASS_REGULAR_EXPRESSION "ecu skeleton: 100 periods, mode 0" TIMEOUT 60)

  # The no-heap proof runs after every link (sftc_add_image); here it is shown to fail on an image
  # that does use the heap, naming the symbol and who pulled it in.
  sftc_add_image(sftc_heap_canary heap_canary.cpp NO_HEAP_CHECK)
  add_test(NAME target_no_heap_check_catches_malloc_and_names_its_user
    COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tools/check-no-heap.py
            --elf $<TARGET_FILE:sftc_heap_canary>
            --map $<TARGET_FILE_DIR:sftc_heap_canary>/sftc_heap_canary.map --nm ${SFTC_ARM_NM})
  set_tests_properties(target_no_heap_check_catches_malloc_and_names_its_user PROPERTIES
    PASS_REGULAR_EXPRESSION "malloc: defined.*pulled in by [^\n]*heap_canary.cpp")
  add_test(NAME target_no_heap_check_catches_operator_new
    COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tools/check-no-heap.py
            --elf $<TARGET_FILE:sftc_heap_canary>
            --map $<TARGET_FILE_DIR:sftc_heap_canary>/sftc_heap_canary.map --nm ${SFTC_ARM_NM})
  set_tests_properties(target_no_heap_check_catches_operator_new PROPERTIES
    PASS_REGULAR_EXPRESSION "_Znwj: defined")
  foreach(image sftc_golden_test sftc_ecu_loopback_test sftc_ecu_skeleton)
    add_test(NAME target_no_heap_symbols_in_${image}
      COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tools/check-no-heap.py
              --elf $<TARGET_FILE:${image}> --map $<TARGET_FILE_DIR:${image}>/${image}.map
              --nm ${SFTC_ARM_NM})
  endforeach()
endif()

if(SFTC_TARGET STREQUAL "aarch64-linux")
  # Every firmware unit test (tests/firmware/{control,protocol,app}), cross-built and run by ctest under
  # qemu-aarch64 (CMAKE_CROSSCOMPILING_EMULATOR). Catch2 and nlohmann-json are header-only host
  # packages; their headers are copied into the build so that no -I/usr/include (the host's libc
  # headers) reaches the cross compiler.
  find_package(Catch2 2.13 REQUIRED CONFIG)
  find_path(sftc_catch_dir catch2/catch.hpp PATHS /usr/include NO_CMAKE_FIND_ROOT_PATH REQUIRED)
  find_path(sftc_json_dir nlohmann/json.hpp PATHS /usr/include NO_CMAKE_FIND_ROOT_PATH REQUIRED)
  set(sftc_shim ${CMAKE_CURRENT_BINARY_DIR}/host-headers)
  file(COPY ${sftc_catch_dir}/catch2 ${sftc_json_dir}/nlohmann DESTINATION ${sftc_shim})
  include(Catch)

  set(tests_dir ${PROJECT_SOURCE_DIR}/tests)
  add_library(sftc_target_catch_main STATIC ${tests_dir}/main.cpp)
  target_include_directories(sftc_target_catch_main SYSTEM PUBLIC ${sftc_shim})

  file(GLOB control_tests CONFIGURE_DEPENDS ${tests_dir}/firmware/control/test_*.cpp)
  list(FILTER control_tests EXCLUDE REGEX "test_zero_allocation\\.cpp$")
  add_executable(sftc_control_tests ${control_tests})
  target_link_libraries(sftc_control_tests PRIVATE sftc_control sftc_target_catch_main sftc_warnings)
  catch_discover_tests(sftc_control_tests TEST_PREFIX "aarch64: ")

  file(GLOB app_tests CONFIGURE_DEPENDS ${tests_dir}/firmware/app/test_*.cpp)
  add_executable(sftc_ecu_app_tests ${app_tests})
  target_link_libraries(sftc_ecu_app_tests PRIVATE
    sftc_ecu_app sftc_hal_inmemory sftc_target_catch_main sftc_warnings)
  catch_discover_tests(sftc_ecu_app_tests TEST_PREFIX "aarch64: ")

  add_executable(sftc_zero_allocation_test ${tests_dir}/firmware/control/test_zero_allocation.cpp)
  target_link_libraries(sftc_zero_allocation_test PRIVATE
    sftc_control sftc_target_catch_main sftc_warnings)
  target_link_options(sftc_zero_allocation_test PRIVATE
    "LINKER:--wrap=malloc,--wrap=calloc,--wrap=realloc,--wrap=free"
    "LINKER:--wrap=aligned_alloc,--wrap=posix_memalign,--wrap=memalign")
  catch_discover_tests(sftc_zero_allocation_test TEST_PREFIX "aarch64: ")

  # The protocol codec against the DBC (parsed on the build host by dbc_reader.py).
  set(sftc_dbc ${PROJECT_SOURCE_DIR}/sil/protocol/suspension.dbc)
  set(sftc_dbc_json ${CMAKE_CURRENT_BINARY_DIR}/suspension_dbc.json)
  add_custom_command(OUTPUT ${sftc_dbc_json}
    COMMAND ${Python3_EXECUTABLE} ${tests_dir}/firmware/protocol/dbc_reader.py ${sftc_dbc} --out ${sftc_dbc_json}
    DEPENDS ${sftc_dbc} ${tests_dir}/firmware/protocol/dbc_reader.py
    COMMENT "Parsing sil/protocol/suspension.dbc to JSON")
  add_custom_target(sftc_target_dbc_json DEPENDS ${sftc_dbc_json})
  file(GLOB protocol_tests CONFIGURE_DEPENDS ${tests_dir}/firmware/protocol/test_*.cpp)
  add_executable(sftc_protocol_tests ${protocol_tests})
  add_dependencies(sftc_protocol_tests sftc_target_dbc_json)
  target_compile_definitions(sftc_protocol_tests PRIVATE SFTC_DBC_JSON="${sftc_dbc_json}")
  target_link_libraries(sftc_protocol_tests PRIVATE
    sftc_protocol sftc_control sftc_target_catch_main sftc_warnings)
  catch_discover_tests(sftc_protocol_tests TEST_PREFIX "aarch64: ")

  # The golden vectors on aarch64 Linux too: the product build (Eigen's NEON kernels, fused
  # multiply-adds) within one VALVE_CMD LSB, and the firmware built scalar (EIGEN_DONT_VECTORIZE,
  # its own copy of the sources) bit-exact with the host's scalar reference (golden_linux.cpp).
  add_executable(sftc_golden_test_linux golden_linux.cpp)
  target_include_directories(sftc_golden_test_linux PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(sftc_golden_test_linux PRIVATE sftc_control sftc_warnings)
  add_dependencies(sftc_golden_test_linux sftc_golden_vectors)
  add_test(NAME aarch64_golden_vectors_neon_within_one_lsb_of_host
    COMMAND sftc_golden_test_linux ${sftc_golden} ${sftc_golden_scalar})
  get_target_property(fw_srcs sftc_control SOURCES)
  list(TRANSFORM fw_srcs PREPEND ${PROJECT_SOURCE_DIR}/firmware/control/)
  add_executable(sftc_golden_test_linux_scalar golden_linux.cpp ${fw_srcs})
  target_include_directories(sftc_golden_test_linux_scalar PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}
    ${PROJECT_SOURCE_DIR}/firmware/control/include ${PROJECT_SOURCE_DIR}/firmware/vehicle/include)
  target_compile_definitions(sftc_golden_test_linux_scalar PRIVATE
    EIGEN_DONT_VECTORIZE EIGEN_NO_IO EIGEN_MPL2_ONLY)
  target_link_libraries(sftc_golden_test_linux_scalar PRIVATE Eigen3::Eigen sftc_hal sftc_warnings)
  add_dependencies(sftc_golden_test_linux_scalar sftc_golden_vectors)
  add_test(NAME aarch64_golden_vectors_scalar_build_bitexact_with_host_scalar
    COMMAND sftc_golden_test_linux_scalar ${sftc_golden} ${sftc_golden_scalar})
  add_test(NAME aarch64_golden_vectors_of_the_ride_law_neon_within_one_lsb_of_host
    COMMAND sftc_golden_test_linux ${sftc_golden_ride} ${sftc_golden_ride_scalar})
  add_test(NAME aarch64_golden_vectors_of_the_ride_law_scalar_build_bitexact_with_host_scalar
    COMMAND sftc_golden_test_linux_scalar ${sftc_golden_ride} ${sftc_golden_ride_scalar})
  set_tests_properties(aarch64_golden_vectors_neon_within_one_lsb_of_host
    aarch64_golden_vectors_scalar_build_bitexact_with_host_scalar
    aarch64_golden_vectors_of_the_ride_law_neon_within_one_lsb_of_host
    aarch64_golden_vectors_of_the_ride_law_scalar_build_bitexact_with_host_scalar PROPERTIES
    PASS_REGULAR_EXPRESSION "RESULT PASS" TIMEOUT 120)
endif()
