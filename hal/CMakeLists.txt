# hal/include: the interfaces the firmware app sees (portable, header-only).
add_library(sftc_hal INTERFACE)
target_include_directories(sftc_hal INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)

if(SFTC_BUILD_HOST OR SFTC_TARGET STREQUAL "aarch64-linux")
  # The in-memory bus: unit tests and `--bus inproc`.
  add_library(sftc_hal_inmemory STATIC inmemory/src/in_memory_bus.cpp)
  target_include_directories(sftc_hal_inmemory PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/inmemory/include)
  target_link_libraries(sftc_hal_inmemory PUBLIC sftc_hal PRIVATE sftc_warnings)
endif()

# Cortex-M targets (cortex-m4f / cortex-m7 presets): startup, SysTick, semihosting, CAN port.
if(SFTC_TARGET MATCHES "^cortex-m")
  add_subdirectory(cortex_m)
endif()

if(SFTC_BUILD_HOST)
  # Linux: the real-time helpers, clock, periodic tick, SocketCAN, CAN-over-loopback UDP, the
  # --bus factory.
  add_library(sftc_hal_linux STATIC
    linux/src/realtime.cpp
    linux/src/linux_monotonic_clock.cpp
    linux/src/linux_periodic_tick.cpp
    linux/src/socket_receive.cpp
    linux/src/udp_can_datagram.cpp
    linux/src/udp_can_port.cpp
    linux/src/can_error_frame.cpp
    linux/src/socketcan_port.cpp
    linux/src/bus_factory.cpp)
  target_include_directories(sftc_hal_linux PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/linux/include)
  target_link_libraries(sftc_hal_linux PUBLIC sftc_hal sftc_hal_inmemory PRIVATE sftc_warnings)
endif()
