# The CAN protocol of sil/protocol/suspension.dbc: hand-written codec, checked against the parsed
# DBC by tests/firmware/protocol. Firmware rules: no heap, no exceptions, no RTTI.
add_library(sftc_protocol
  src/bit_packing.cpp
  src/crc8_j1850.cpp
  src/e2e.cpp
  src/signal.cpp
  src/messages.cpp)
target_include_directories(sftc_protocol PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
# The corner count comes from the vehicle (header only, no Eigen).
target_link_libraries(sftc_protocol PUBLIC sftc_vehicle PRIVATE sftc_warnings)
target_compile_options(sftc_protocol PRIVATE -fno-exceptions -fno-rtti)
