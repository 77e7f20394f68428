# sftc-replay: resimulate the firmware on recorded CAN logs, play logs onto a bus, decode them,
# on the log and DBC readers of sil/canlog.
add_library(sftc_replay STATIC src/resim.cpp src/decode.cpp src/play.cpp)
target_include_directories(sftc_replay PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(sftc_replay PUBLIC sftc_canlog sftc_ecu_app sftc_hal_linux
  PRIVATE nlohmann_json::nlohmann_json sftc_warnings)

add_executable(sftc-replay src/main.cpp)
target_link_libraries(sftc-replay PRIVATE sftc_replay sftc_experiment CLI11::CLI11 sftc_warnings)
# decode's default DBC is sil/protocol/suspension.dbc in the source tree.
target_compile_definitions(sftc-replay PRIVATE SFTC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Benchmark receiver (tools/bench-replay.sh): timestamps playback arrivals on the loopback bus.
add_executable(sftc_bench_playback bench/bench_playback.cpp)
target_link_libraries(sftc_bench_playback PRIVATE sftc_canlog sftc_hal_linux CLI11::CLI11 sftc_warnings)
set_target_properties(sftc-replay sftc_bench_playback PROPERTIES
  RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
