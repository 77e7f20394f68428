# Firmware tests, mirroring firmware/: the control core, the protocol, the ECU app.
add_executable(sftc_control_tests
  control/test_levant_differentiator.cpp
  control/test_rate_estimator.cpp
  control/test_allocation.cpp
  control/test_adaptive_pid.cpp
  control/test_invert_valve.cpp
  control/test_pressure_smc.cpp
  control/test_chassis_smc.cpp
  control/test_effectiveness_estimator.cpp
  control/test_actuator_model_fdi.cpp
  control/test_controller_guards.cpp
  control/test_ride_law.cpp
  control/test_bypass_latch.cpp)
target_link_libraries(sftc_control_tests PRIVATE sftc_control sftc_catch_main sftc_warnings)
catch_discover_tests(sftc_control_tests)

# Zero-allocation proof: its own executable, because it replaces the global operator new/delete
# and wraps the C allocator at link time (global state no other test should share).
add_executable(sftc_zero_allocation_test control/test_zero_allocation.cpp)
target_link_libraries(sftc_zero_allocation_test PRIVATE sftc_control sftc_catch_main sftc_warnings)
target_link_options(sftc_zero_allocation_test PRIVATE
  "LINKER:--wrap=malloc,--wrap=calloc,--wrap=realloc,--wrap=free"
  "LINKER:--wrap=aligned_alloc,--wrap=posix_memalign,--wrap=memalign")
catch_discover_tests(sftc_zero_allocation_test)

add_subdirectory(protocol)

# The ECU application over the in-memory bus (E2E, range checks, link supervisor, frames out).
add_executable(sftc_ecu_app_tests app/test_ecu_app.cpp app/test_link_supervisor.cpp)
target_link_libraries(sftc_ecu_app_tests PRIVATE
  sftc_ecu_app sftc_hal_inmemory sftc_catch_main sftc_warnings)
catch_discover_tests(sftc_ecu_app_tests)
