# Protocol tests (DBC vs codec, E2E CRC/alive counter, bus load).
# The DBC is parsed at build time by dbc_reader.py (beside this file) into JSON; the Catch2 tests
# compare the firmware codec's constexpr tables with it, and round-trip every frame.
set(sftc_dbc ${PROJECT_SOURCE_DIR}/sil/protocol/suspension.dbc)
set(sftc_dbc_json ${CMAKE_CURRENT_BINARY_DIR}/suspension_dbc.json)
add_custom_command(OUTPUT ${sftc_dbc_json}
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/dbc_reader.py ${sftc_dbc}
          --out ${sftc_dbc_json}
  DEPENDS ${sftc_dbc} ${CMAKE_CURRENT_SOURCE_DIR}/dbc_reader.py
  COMMENT "Parsing sil/protocol/suspension.dbc to JSON")
add_custom_target(sftc_protocol_dbc_json DEPENDS ${sftc_dbc_json})

add_executable(sftc_protocol_tests
  test_dbc_matches_codec.cpp
  test_codec_round_trip.cpp
  test_crc8_j1850.cpp
  test_e2e.cpp
  test_bit_packing.cpp)
add_dependencies(sftc_protocol_tests sftc_protocol_dbc_json)
target_compile_definitions(sftc_protocol_tests PRIVATE SFTC_DBC_JSON="${sftc_dbc_json}")
target_link_libraries(sftc_protocol_tests PRIVATE
  sftc_protocol sftc_control nlohmann_json::nlohmann_json sftc_catch_main sftc_warnings)
catch_discover_tests(sftc_protocol_tests)

# Bus load with worst-case bit stuffing: within 50 % at the DBC's bit rates (CAN FD 500 k / 2 M),
# and the tool does fail a DBC that is over budget (same frames on a 250 kbit/s arbitration).
add_test(NAME busload_of_suspension_dbc_is_at_most_half_the_bus
  COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tools/busload.py ${sftc_dbc} --max-load 50)
add_test(NAME busload_fails_when_the_bus_is_too_slow
  COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tools/busload.py ${sftc_dbc}
          --bitrate 250000 --max-load 50)
set_tests_properties(busload_fails_when_the_bus_is_too_slow PROPERTIES WILL_FAIL TRUE)

# The quantization bound of issue 3 item 2 is measured through the real lockstep path in
# tests/sil/bus/test_lockstep_bus.cpp.
