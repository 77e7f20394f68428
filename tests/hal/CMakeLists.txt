# HAL tests (in-memory bus, loopback transport, SocketCAN where AF_CAN exists).
add_executable(sftc_hal_tests
  test_can_frame.cpp
  test_in_memory_bus.cpp
  test_udp_can_datagram.cpp
  test_udp_can_port.cpp
  test_udp_can_processes.cpp
  test_can_error_frame.cpp
  test_bus_argument.cpp
  test_periodic_tick.cpp
  test_timing_stats.cpp)
target_link_libraries(sftc_hal_tests PRIVATE sftc_hal_linux sftc_catch_main sftc_warnings)
# The prefix keeps every HAL test selectable with `ctest -R hal`.
catch_discover_tests(sftc_hal_tests TEST_PREFIX "hal: ")

# SocketCAN on a real vcan: exits 77 (reported as skipped) where the kernel has no AF_CAN.
add_executable(sftc_socketcan_loopback_check socketcan_loopback_check.cpp)
target_link_libraries(sftc_socketcan_loopback_check PRIVATE sftc_hal_linux sftc_warnings)
add_test(NAME hal_socketcan_vcan0_semantics COMMAND sftc_socketcan_loopback_check vcan0)
set_tests_properties(hal_socketcan_vcan0_semantics PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 30)
