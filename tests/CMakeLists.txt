# Unit and property tests (Catch2 v2) and the plant cross-check against the independent Python
# reference. One executable per area; catch_discover_tests registers every TEST_CASE with ctest.
# The closed-loop goal tests are added separately.
include(Catch)

add_library(sftc_catch_main STATIC main.cpp)
target_link_libraries(sftc_catch_main PUBLIC Catch2::Catch2)

# Debian's interpreter: the python3-* packages (numpy, can) are installed for it, not for a
# python3 that may come first on PATH (pyenv and the like).
if(EXISTS /usr/bin/python3 AND NOT DEFINED Python3_EXECUTABLE)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 REQUIRED COMPONENTS Interpreter)

add_subdirectory(hal)
add_subdirectory(firmware)
add_subdirectory(plant)
add_subdirectory(sil)
add_subdirectory(faults)

# Closed-loop goals of the core issue (in-process runs of the built-in scenarios). Label
# closed-loop: tools/run-tests.sh runs them in Release only.
add_executable(sftc_closed_loop_tests
  closed_loop/test_nominal_goals.cpp
  closed_loop/test_fault_goals.cpp
  closed_loop/test_ride_goals.cpp
  closed_loop/test_fdi_goals.cpp)
target_link_libraries(sftc_closed_loop_tests PRIVATE sftc_experiment sftc_catch_main sftc_warnings)
target_compile_definitions(sftc_closed_loop_tests PRIVATE SFTC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
catch_discover_tests(sftc_closed_loop_tests PROPERTIES LABELS closed-loop)
# The FDI and robustness measurement (README "Fault handling"; not a test: it prints figures).
add_executable(sftc_fdi_report closed_loop/fdi_report.cpp)
target_link_libraries(sftc_fdi_report PRIVATE sftc_experiment sftc_warnings)

# Benchmark, reported not asserted (README "Measured"): build only.
add_executable(sftc_bench_in_process bench/bench_in_process.cpp)
target_link_libraries(sftc_bench_in_process PRIVATE sftc_experiment sftc_warnings)
# The dead-corner goals on many unseen vehicles, with and without the bypass (issue 11): reported.
add_executable(sftc_dead_corner_sweep bench/dead_corner_sweep.cpp)
target_link_libraries(sftc_dead_corner_sweep PRIVATE sftc_experiment sftc_warnings)
# The SAFE state on every built-in road through the real ECU app (issue 11): reported.
add_executable(sftc_safe_roads bench/safe_roads.cpp)
target_link_libraries(sftc_safe_roads PRIVATE sftc_bus sftc_warnings)

# All C++ follows the top-level .clang-format; clang-tidy runs on every translation unit with the
# top-level .clang-tidy (firmware) or its host folder's (tools/lint.sh).
find_program(CLANG_FORMAT clang-format)
find_program(CLANG_TIDY clang-tidy)
if(CLANG_FORMAT AND CLANG_TIDY)
  add_test(NAME all_cpp_passes_clang_format_and_clang_tidy
    COMMAND ${PROJECT_SOURCE_DIR}/tools/lint.sh ${PROJECT_BINARY_DIR})
  set_tests_properties(all_cpp_passes_clang_format_and_clang_tidy PROPERTIES LABELS lint
    TIMEOUT 1800)
else()
  message(STATUS "clang-format/clang-tidy not found: the lint test is not registered")
endif()

# Real SocketCAN in a VM (tools/vcan-vm.py: Debian's kernel under qemu TCG, vcan0, candump): the
# lockstep run of synchronous-faults over vcan0 against the same run over udp on the host. Release
# only (label vm, left out of the debug preset by tools/run-tests.sh). RUN_SERIAL: the emulated pair
# spins while waiting for each other, so the VM needs both host cores to finish in ~1-2 min.
if(CMAKE_BUILD_TYPE STREQUAL "Release")
  add_test(NAME sil_vm_vcan0_synchronous_faults_matches_udp
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/vm/vm_synchronous_faults.sh ${PROJECT_SOURCE_DIR}/tools/vcan-vm.py
            $<TARGET_FILE_DIR:sftc-sil> $<TARGET_FILE:sftc_socketcan_loopback_check>
            ${Python3_EXECUTABLE} ${CMAKE_CURRENT_BINARY_DIR}/vm_synchronous_faults
            $<TARGET_FILE:sftc_bus_degradation_tests> $<TARGET_FILE:sftc-replay>)
  set_tests_properties(sil_vm_vcan0_synchronous_faults_matches_udp PROPERTIES
    LABELS vm TIMEOUT 600 RUN_SERIAL TRUE SKIP_RETURN_CODE 77)
endif()

# The layering rule (README "Layout"): every include and link points down; and the check does
# fail on an upward include.
add_test(NAME layers_include_and_link_only_downwards
  COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tools/check-layers.py ${PROJECT_SOURCE_DIR})
add_test(NAME layers_check_fails_on_an_upward_include
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/lint/upward_include_is_caught.sh ${Python3_EXECUTABLE}
          ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/layers)
set_tests_properties(layers_include_and_link_only_downwards layers_check_fails_on_an_upward_include
  PROPERTIES LABELS lint)
