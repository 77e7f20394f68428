# Host side of the target tests: the golden-vector generator (built in a host tree; the cross
# presets build it in SFTC_HOST_BUILD_DIR and run it, tests/target/CMakeLists.txt).
# EXCLUDE_FROM_ALL: host builds do not pay for them; build_golden.cmake asks for them by name.
add_executable(sftc-golden-vectors EXCLUDE_FROM_ALL golden_vectors.cpp)
target_include_directories(sftc-golden-vectors PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(sftc-golden-vectors PRIVATE sftc_experiment sftc_ecu_app CLI11::CLI11 sftc_warnings)

# The scalar reference: the firmware core and the ECU app compiled once more for the host with
# EIGEN_DONT_VECTORIZE (same operations, same order as the SIMD-less Cortex-M), replaying the
# golden inputs. Its own copy of the sources, so nothing else links two Controllers.
set(sftc_scalar_sources "")
foreach(lib sftc_control sftc_ecu_app)
  get_target_property(srcs ${lib} SOURCES)
  get_target_property(dir ${lib} SOURCE_DIR)
  foreach(src IN LISTS srcs)
    list(APPEND sftc_scalar_sources ${dir}/${src})
  endforeach()
endforeach()
add_executable(sftc-golden-replay EXCLUDE_FROM_ALL golden_replay.cpp ${sftc_scalar_sources})
target_include_directories(sftc-golden-replay PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..
  ${PROJECT_SOURCE_DIR}/firmware/control/include ${PROJECT_SOURCE_DIR}/firmware/app/include)
target_compile_definitions(sftc-golden-replay PRIVATE EIGEN_DONT_VECTORIZE EIGEN_NO_IO EIGEN_MPL2_ONLY)
target_link_libraries(sftc-golden-replay PRIVATE Eigen3::Eigen sftc_vehicle sftc_protocol sftc_hal sftc_warnings)
