# sftc-replay: resimulate the firmware on recorded CAN logs, play logs onto a bus, decode them.
# The log and DBC readers live in sil/ (sftc_can_log); this is the tool around them.
add_library(sftc_replay_core STATIC src/resim.cpp src/decode.cpp src/play.cpp)
target_include_directories(sftc_replay_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(sftc_replay_core PUBLIC sftc_can_log sftc_ecu_app sftc_hal_linux
  PRIVATE nlohmann_json::nlohmann_json sftc_warnings)

add_executable(sftc-replay src/main.cpp)
target_link_libraries(sftc-replay PRIVATE sftc_replay_core sftc_sil_core sftc_sil_run CLI11::CLI11 sftc_warnings)
# decode's default DBC is sil/protocol/suspension.dbc in the source tree.
target_compile_definitions(sftc-replay PRIVATE SFTC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Benchmark receiver (tools/replay/bench): timestamps playback arrivals on the loopback bus.
add_executable(sftc_bench_playback bench/bench_playback.cpp)
target_link_libraries(sftc_bench_playback PRIVATE sftc_can_log sftc_hal_linux CLI11::CLI11 sftc_warnings)
