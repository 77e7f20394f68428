# sftc-replay and the log/DBC readers (issue 5). Unit tests (Catch2) plus scripts against the real
# clients: python-can (Debian's, at /usr/bin/python3) and lockstep SIL runs over the loopback bus.
find_package(ZLIB REQUIRED)  # test_blf_gzip.cpp makes gzip input
set(replay_fixture_dbc ${CMAKE_CURRENT_SOURCE_DIR}/data/fixture.dbc)
set(replay_fixture_json ${CMAKE_CURRENT_BINARY_DIR}/fixture_dbc.json)
add_custom_command(OUTPUT ${replay_fixture_json}
  COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tests/protocol/dbc_reader.py ${replay_fixture_dbc}
          --out ${replay_fixture_json}
  DEPENDS ${replay_fixture_dbc} ${PROJECT_SOURCE_DIR}/tests/protocol/dbc_reader.py
  COMMENT "Parsing tests/replay/data/fixture.dbc to JSON")
add_custom_target(sftc_replay_fixture_json DEPENDS ${replay_fixture_json})

add_executable(sftc_replay_tests
  test_candump_reader.cpp
  test_asc_reader.cpp
  test_dbc.cpp
  test_resim.cpp
  test_decode_play.cpp
  test_blf_gzip.cpp)
add_dependencies(sftc_replay_tests sftc_replay_fixture_json sftc_protocol_dbc_json)
target_compile_definitions(sftc_replay_tests PRIVATE
  SFTC_SUSPENSION_DBC="${PROJECT_SOURCE_DIR}/sil/protocol/suspension.dbc"
  SFTC_SUSPENSION_DBC_JSON="${PROJECT_BINARY_DIR}/tests/protocol/suspension_dbc.json"
  SFTC_FIXTURE_DBC="${replay_fixture_dbc}"
  SFTC_FIXTURE_DBC_JSON="${replay_fixture_json}")
target_link_libraries(sftc_replay_tests PRIVATE
  sftc_replay_core sftc_sil_core nlohmann_json::nlohmann_json ZLIB::ZLIB sftc_catch_main sftc_warnings)
catch_discover_tests(sftc_replay_tests)

# Lockstep SIL runs over udp resimulate bit-identically (the issue's acceptance), also after
# python-can rewrote the log as .log and .asc; decode agrees with a Python decoder.
foreach(scenario IN ITEMS nominal synchronous-faults)
  add_test(NAME replay_resim_of_udp_lockstep_log_is_bit_identical_${scenario}
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/resim_lockstep.sh $<TARGET_FILE:sftc-sil> $<TARGET_FILE:sftc-replay>
            ${Python3_EXECUTABLE} ${CMAKE_CURRENT_BINARY_DIR}/lockstep-${scenario} ${scenario})
  set_tests_properties(replay_resim_of_udp_lockstep_log_is_bit_identical_${scenario} PROPERTIES
    LABELS "bus;replay" TIMEOUT 300 RESOURCE_LOCK udp_lockstep SKIP_RETURN_CODE 77)
endforeach()

# python-can reads what we write, and we read what python-can writes (every frame kind).
add_test(NAME replay_python_can_interop
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/python_can_interop.py
          --replay $<TARGET_FILE:sftc-replay> --work ${CMAKE_CURRENT_BINARY_DIR}/interop)
set_tests_properties(replay_python_can_interop PROPERTIES LABELS replay SKIP_RETURN_CODE 77)

# Playback onto the loopback bus arrives complete and in order, with --map, --id and --speed.
add_test(NAME replay_play_onto_udp_delivers_every_frame
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/play_udp.sh $<TARGET_FILE:sftc-replay> $<TARGET_FILE:sftc_bench_playback>
          ${CMAKE_CURRENT_BINARY_DIR}/play)
set_tests_properties(replay_play_onto_udp_delivers_every_frame PROPERTIES LABELS "bus;replay" TIMEOUT 120)

# decode's CSV is what tools/plots/plot_signals.py draws (wide and long).
add_test(NAME replay_decode_csv_is_plottable
  COMMAND sh -c "'$<TARGET_FILE:sftc-replay>' decode '${CMAKE_CURRENT_SOURCE_DIR}/data/short.log' --out wide.csv && '$<TARGET_FILE:sftc-replay>' decode '${CMAKE_CURRENT_SOURCE_DIR}/data/short.log' --format long --out long.csv && '${Python3_EXECUTABLE}' '${PROJECT_SOURCE_DIR}/tools/plots/plot_signals.py' wide.csv --signals SNS_Roll,CMD_SpoolFr --out wide.png && '${Python3_EXECUTABLE}' '${PROJECT_SOURCE_DIR}/tools/plots/plot_signals.py' long.csv --out long.png && test -s wide.png && test -s long.png"
  WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(replay_decode_csv_is_plottable PROPERTIES LABELS replay)

# Input and usage errors of the command line: exit 2 and the exact message.
add_test(NAME replay_cli_errors_are_exact
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli_errors.sh $<TARGET_FILE:sftc-replay> ${CMAKE_CURRENT_BINARY_DIR}/cli)
set_tests_properties(replay_cli_errors_are_exact PROPERTIES LABELS replay)
