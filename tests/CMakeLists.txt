# Unit and property tests (Catch2 v2) and the plant cross-check against the independent Python
# reference. One executable per area; catch_discover_tests registers every TEST_CASE with ctest.
# The closed-loop goal tests are added separately.
include(Catch)

add_library(sftc_catch_main STATIC main.cpp)
target_link_libraries(sftc_catch_main PUBLIC Catch2::Catch2)

add_executable(sftc_firmware_tests
  firmware/test_levant_differentiator.cpp
  firmware/test_rate_estimator.cpp
  firmware/test_allocation.cpp
  firmware/test_adaptive_pid.cpp
  firmware/test_invert_valve.cpp
  firmware/test_pressure_smc.cpp
  firmware/test_chassis_smc.cpp
  firmware/test_effectiveness_estimator.cpp
  firmware/test_controller_guards.cpp
  firmware/test_link_supervisor.cpp)
target_link_libraries(sftc_firmware_tests PRIVATE sftc_firmware sftc_catch_main sftc_warnings)
catch_discover_tests(sftc_firmware_tests)

# The ECU application over the in-memory bus (E2E, range checks, link supervisor, frames out).
add_executable(sftc_ecu_app_tests firmware/test_ecu_app.cpp)
target_link_libraries(sftc_ecu_app_tests PRIVATE
  sftc_ecu_app sftc_hal_inmemory sftc_catch_main sftc_warnings)
catch_discover_tests(sftc_ecu_app_tests)

# Zero-allocation proof: its own executable, because it replaces the global operator new/delete
# and wraps the C allocator at link time (global state no other test should share).
add_executable(sftc_zero_allocation_test firmware/test_zero_allocation.cpp)
target_link_libraries(sftc_zero_allocation_test PRIVATE sftc_firmware sftc_catch_main sftc_warnings)
target_link_options(sftc_zero_allocation_test PRIVATE
  "LINKER:--wrap=malloc,--wrap=calloc,--wrap=realloc,--wrap=free"
  "LINKER:--wrap=aligned_alloc,--wrap=posix_memalign,--wrap=memalign")
catch_discover_tests(sftc_zero_allocation_test)

add_executable(sftc_plant_tests
  plant/test_plant_physics.cpp
  plant/test_road.cpp
  plant/test_road_iso8608.cpp
  plant/test_road_events.cpp
  plant/test_road_profile_csv.cpp
  plant/test_plant_options.cpp
  plant/test_fault_schedule.cpp
  plant/test_uncertainty.cpp
  plant/test_sensors.cpp)
target_link_libraries(sftc_plant_tests PRIVATE sftc_plant sftc_catch_main sftc_warnings)
catch_discover_tests(sftc_plant_tests)

add_executable(sftc_sil_tests sil/test_metrics.cpp sil/test_candump_log.cpp sil/test_lockstep_bus.cpp
  sil/test_plant_link_degradation.cpp sil/test_scenario_sensors.cpp sil/test_fault_injection.cpp
  sil/test_ride_criteria.cpp)
target_link_libraries(sftc_sil_tests PRIVATE sftc_sil_core sftc_catch_main sftc_warnings)
catch_discover_tests(sftc_sil_tests)

# The C++ plant (sftc-sil plant) against tests/reference/plant_reference.py, written independently
# from model.md: same valve commands, RK4 at 1e-4 s, traces equal to 1e-9 of each column's range.
# Debian's interpreter: the python3-* packages (numpy, can) are installed for it, not for a
# python3 that may come first on PATH (pyenv and the like).
if(EXISTS /usr/bin/python3 AND NOT DEFINED Python3_EXECUTABLE)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 REQUIRED COMPONENTS Interpreter)
foreach(road_case IN ITEMS road no-road)
  set(extra_args "")
  if(road_case STREQUAL "no-road")
    set(extra_args "--no-road")
  endif()
  add_test(NAME plant_matches_python_reference_${road_case}
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/reference/crosscheck.sh ${Python3_EXECUTABLE}
            $<TARGET_FILE:sftc-sil> ${CMAKE_CURRENT_BINARY_DIR}/crosscheck/${road_case} ${extra_args})
  set_tests_properties(plant_matches_python_reference_${road_case} PROPERTIES
    LABELS crosscheck TIMEOUT 300)
endforeach()

# Closed-loop goals of the core issue (in-process runs of the built-in scenarios). Label
# closed-loop: tools/run-tests runs them in Release only.
add_executable(sftc_closed_loop_tests
  closed_loop/test_nominal_goals.cpp
  closed_loop/test_fault_goals.cpp)
target_link_libraries(sftc_closed_loop_tests PRIVATE sftc_sil_core sftc_catch_main sftc_warnings)
target_compile_definitions(sftc_closed_loop_tests PRIVATE SFTC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
catch_discover_tests(sftc_closed_loop_tests PROPERTIES LABELS closed-loop)

# Benchmark, reported not asserted (README "Measured"): build only.
add_executable(sftc_bench_in_process bench/bench_in_process.cpp)
target_link_libraries(sftc_bench_in_process PRIVATE sftc_sil_core sftc_warnings)

# The firmware follows the top-level .clang-format and .clang-tidy.
find_program(CLANG_FORMAT clang-format)
find_program(CLANG_TIDY clang-tidy)
if(CLANG_FORMAT AND CLANG_TIDY)
  add_test(NAME firmware_passes_clang_format_and_clang_tidy
    COMMAND ${PROJECT_SOURCE_DIR}/tools/lint ${PROJECT_BINARY_DIR})
  set_tests_properties(firmware_passes_clang_format_and_clang_tidy PROPERTIES LABELS lint)
else()
  message(STATUS "clang-format/clang-tidy not found: the lint test is not registered")
endif()

add_subdirectory(hal)
add_subdirectory(protocol)
add_subdirectory(replay)

# SIL over a bus: udp (two processes) bit-identical to inproc; python-can reads the log.
add_test(NAME sil_bus_udp_trace_is_bit_identical_to_inproc
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/sil/bus_determinism.sh $<TARGET_FILE:sftc-sil>
          ${Python3_EXECUTABLE} ${CMAKE_CURRENT_BINARY_DIR}/bus_determinism)
set_tests_properties(sil_bus_udp_trace_is_bit_identical_to_inproc PROPERTIES LABELS bus)
add_test(NAME sil_realtime_mode_runs_the_loop_on_the_wall_clock
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/sil/realtime_run.sh $<TARGET_FILE:sftc-sil>
          ${Python3_EXECUTABLE} ${CMAKE_CURRENT_BINARY_DIR}/realtime_run)
set_tests_properties(sil_realtime_mode_runs_the_loop_on_the_wall_clock PROPERTIES LABELS bus)

# Degradation on the bus: plant and ECU processes with sftc-can-proxy injecting each fault.
add_executable(sftc_bus_degradation_tests sil/test_bus_degradation.cpp)
target_link_libraries(sftc_bus_degradation_tests PRIVATE sftc_sil_core sftc_catch_main sftc_warnings)
target_compile_definitions(sftc_bus_degradation_tests PRIVATE SFTC_SIL_EXE="$<TARGET_FILE:sftc-sil>"
  SFTC_TEST_WORKDIR="${CMAKE_CURRENT_BINARY_DIR}")
add_dependencies(sftc_bus_degradation_tests sftc-sil sftc-ecu sftc-plant sftc-can-proxy)
catch_discover_tests(sftc_bus_degradation_tests PROPERTIES LABELS bus)

# Real SocketCAN in a VM (tools/vcan-vm: Debian's kernel under qemu TCG, vcan0, candump): the
# lockstep run of synchronous-faults over vcan0 against the same run over udp on the host. Release
# only (label vm, left out of the debug preset by tools/run-tests). RUN_SERIAL: the emulated pair
# spins while waiting for each other, so the VM needs both host cores to finish in ~1-2 min.
if(CMAKE_BUILD_TYPE STREQUAL "Release")
  add_test(NAME sil_vm_vcan0_synchronous_faults_matches_udp
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/vm/vm_synchronous_faults.sh ${PROJECT_SOURCE_DIR}/tools/vcan-vm
            $<TARGET_FILE_DIR:sftc-sil> $<TARGET_FILE:sftc_socketcan_loopback_check>
            ${Python3_EXECUTABLE} ${CMAKE_CURRENT_BINARY_DIR}/vm_synchronous_faults
            $<TARGET_FILE:sftc_bus_degradation_tests> $<TARGET_FILE:sftc-replay>)
  set_tests_properties(sil_vm_vcan0_synchronous_faults_matches_udp PROPERTIES
    LABELS vm TIMEOUT 600 RUN_SERIAL TRUE SKIP_RETURN_CODE 77)
endif()
