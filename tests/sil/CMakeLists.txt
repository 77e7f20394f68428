# SIL tests, mirroring sil/: the CAN log readers, the experiment model, the bus, replay.
set(SFTC_PAPER_BASELINE_TRACE /work/baseline/before/inproc/trace.csv CACHE FILEPATH
    "trace.csv of synchronous-faults/apid-smc recorded before the road work (test skipped if absent)")
set(sftc_dbc ${PROJECT_SOURCE_DIR}/sil/protocol/suspension.dbc)

# The DBC reader against tests/firmware/protocol/dbc_reader.py on the fixture and our DBC.
set(canlog_fixture_dbc ${CMAKE_CURRENT_SOURCE_DIR}/canlog/data/fixture.dbc)
set(canlog_fixture_json ${CMAKE_CURRENT_BINARY_DIR}/fixture_dbc.json)
add_custom_command(OUTPUT ${canlog_fixture_json}
  COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tests/firmware/protocol/dbc_reader.py
          ${canlog_fixture_dbc} --out ${canlog_fixture_json}
  DEPENDS ${canlog_fixture_dbc} ${PROJECT_SOURCE_DIR}/tests/firmware/protocol/dbc_reader.py
  COMMENT "Parsing tests/sil/canlog/data/fixture.dbc to JSON")
add_custom_target(sftc_canlog_fixture_json DEPENDS ${canlog_fixture_json})

add_executable(sftc_canlog_tests
  canlog/test_candump_log.cpp
  canlog/test_asc_reader.cpp
  canlog/test_dbc.cpp
  canlog/test_blf_gzip.cpp
  canlog/test_trc_log.cpp)
add_dependencies(sftc_canlog_tests sftc_canlog_fixture_json sftc_protocol_dbc_json)
target_compile_definitions(sftc_canlog_tests PRIVATE
  SFTC_SUSPENSION_DBC="${sftc_dbc}"
  SFTC_SUSPENSION_DBC_JSON="${PROJECT_BINARY_DIR}/tests/firmware/protocol/suspension_dbc.json"
  SFTC_FIXTURE_DBC="${canlog_fixture_dbc}"
  SFTC_FIXTURE_DBC_JSON="${canlog_fixture_json}")
find_package(ZLIB REQUIRED)  # test_blf_gzip.cpp makes gzip input
target_link_libraries(sftc_canlog_tests PRIVATE
  sftc_canlog sftc_ecu_app nlohmann_json::nlohmann_json ZLIB::ZLIB sftc_catch_main sftc_warnings)
catch_discover_tests(sftc_canlog_tests)

add_executable(sftc_experiment_tests
  experiment/test_metrics.cpp
  experiment/test_scenario_sensors.cpp
  experiment/test_ride_criteria.cpp
  experiment/test_road_scenarios.cpp
  experiment/test_toml_key_depth.cpp
  experiment/test_trace_format.cpp
  experiment/test_streaming.cpp
  experiment/test_side_by_side.cpp
  experiment/test_whole_file.cpp)
target_link_libraries(sftc_experiment_tests PRIVATE sftc_experiment sftc_catch_main sftc_warnings)
catch_discover_tests(sftc_experiment_tests)

add_executable(sftc_report_tests report/test_trace_file_writer.cpp)
target_link_libraries(sftc_report_tests PRIVATE sftc_report sftc_catch_main sftc_warnings)
catch_discover_tests(sftc_report_tests)

add_executable(sftc_bus_tests
  bus/test_lockstep_bus.cpp
  bus/test_plant_link_degradation.cpp
  bus/test_plant_link_udp.cpp
  bus/test_send_order.cpp
  bus/test_fault_injection.cpp)
target_link_libraries(sftc_bus_tests PRIVATE sftc_bus sftc_catch_main sftc_warnings)
catch_discover_tests(sftc_bus_tests)

# SIL over a bus: udp (two processes) bit-identical to inproc; python-can reads the log.
add_test(NAME sil_bus_udp_trace_is_bit_identical_to_inproc
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/bus/bus_determinism.sh $<TARGET_FILE:sftc-sil>
          ${Python3_EXECUTABLE} ${CMAKE_CURRENT_BINARY_DIR}/bus_determinism)
set_tests_properties(sil_bus_udp_trace_is_bit_identical_to_inproc PROPERTIES LABELS bus)
add_test(NAME sil_bus_handshake_makes_inject_indices_exact
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/bus/ready_handshake.sh $<TARGET_FILE:sftc-sil>
          ${Python3_EXECUTABLE} ${CMAKE_CURRENT_BINARY_DIR}/ready_handshake)
set_tests_properties(sil_bus_handshake_makes_inject_indices_exact PROPERTIES LABELS bus)
add_test(NAME sil_realtime_mode_runs_the_loop_on_the_wall_clock
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/bus/realtime_run.sh $<TARGET_FILE:sftc-sil>
          ${Python3_EXECUTABLE} ${CMAKE_CURRENT_BINARY_DIR}/realtime_run)
set_tests_properties(sil_realtime_mode_runs_the_loop_on_the_wall_clock PROPERTIES LABELS bus)

# The paper's scenarios are untouched by the road work: trace.csv's values bit for bit as recorded
# before it (skipped, exit 77, where the baseline is not on this machine). Compared as doubles:
# the number format became the shortest round-trip decimal (issue 15), the values did not change.
# Two changes since are deliberate and undone here: the APID gain ceiling of 1× while every corner
# is healthy (README "Robustness on unseen vehicles"; the old 2.08× restored) and ρ̂ from both
# sources (README "Fault detection"; the residual alone restored).
add_test(NAME sil_paper_trace_is_byte_identical_to_baseline
  COMMAND sh -c "test -f \"$1\" || exit 77; \"$0\" run --scenario synchronous-faults --controller apid-smc --set apid.gain_ceiling=2.08 --set faults.source=residual --out \"$2\" >/dev/null && \"$3\" \"$4\" \"$2/trace.csv\" \"$1\""
          $<TARGET_FILE:sftc-sil> ${SFTC_PAPER_BASELINE_TRACE} ${CMAKE_CURRENT_BINARY_DIR}/paper_baseline
          ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/experiment/trace_values_equal.py)
# Label baseline: Release only (tools/run-tests.sh), the build that recorded the baseline.
set_tests_properties(sil_paper_trace_is_byte_identical_to_baseline PROPERTIES SKIP_RETURN_CODE 77
  LABELS baseline)

# Degradation on the bus: plant and ECU processes with sftc-can-proxy injecting each fault.
add_executable(sftc_bus_degradation_tests bus/test_bus_degradation.cpp)
target_link_libraries(sftc_bus_degradation_tests PRIVATE sftc_bus sftc_catch_main sftc_warnings)
target_compile_definitions(sftc_bus_degradation_tests PRIVATE SFTC_SIL_EXE="$<TARGET_FILE:sftc-sil>"
  SFTC_TEST_WORKDIR="${CMAKE_CURRENT_BINARY_DIR}")
add_dependencies(sftc_bus_degradation_tests sftc-sil sftc-ecu sftc-plant sftc-can-proxy)
catch_discover_tests(sftc_bus_degradation_tests PROPERTIES LABELS bus)


add_subdirectory(replay)
add_subdirectory(campaign)
