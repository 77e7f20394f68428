# SIL over a CAN bus: the plant's side of the lockstep bus (and the in-process bus run), the
# real-time loops of the ECU and the plant, fault injection between them, and the harness that
# starts the processes and records the bus.
add_library(sftc_bus
  src/plant_link.cpp
  src/realtime_loops.cpp
  src/fault_injection.cpp
  src/bus_harness.cpp
  src/send_order.cpp)
target_include_directories(sftc_bus PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(sftc_bus PUBLIC sftc_experiment sftc_ecu_app sftc_canlog sftc_hal_linux
  sftc_hal_inmemory Threads::Threads PRIVATE sftc_warnings)
