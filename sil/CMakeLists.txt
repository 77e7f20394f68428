# CAN log files (candump -L, Vector ASC) and DBC files: host code about files, on the frame type only
# (also built alone by tests/fuzz).
# The streaming readers (issue 14: BLF, TRC, gzip) are their own files, listed apart.
find_package(ZLIB REQUIRED)
set(sftc_can_log_streaming_sources src/byte_input.cpp src/frame_source.cpp src/blf_log.cpp src/trc_log.cpp
    src/frame_sink.cpp)
add_library(sftc_can_log src/candump_log.cpp src/asc_log.cpp src/can_log.cpp src/dbc.cpp
            ${sftc_can_log_streaming_sources})
target_include_directories(sftc_can_log PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(sftc_can_log PUBLIC sftc_hal PRIVATE ZLIB::ZLIB sftc_warnings)

# The only place that knows about processes and files: scenarios, the in-process run, traces,
# metrics, the sftc-sil command.
add_library(sftc_sil_core
  src/scenario.cpp
  src/simulation.cpp
  src/trace.cpp
  src/metrics.cpp
  src/controller_config.cpp
  src/controller_variant.cpp
  src/scenario_file.cpp
  src/experiment.cpp
  src/run_output.cpp
  src/plant_link.cpp
  src/realtime.cpp
  src/fault_injection.cpp)
target_include_directories(sftc_sil_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(sftc_sil_core PUBLIC sftc_can_log sftc_plant sftc_firmware sftc_ecu_app sftc_hal_inmemory nlohmann_json::nlohmann_json
  tomlplusplus::tomlplusplus PRIVATE sftc_warnings)

find_package(Threads REQUIRED)
# `sftc-sil run` and the experiment resolution the bus processes share with it.
add_library(sftc_sil_run STATIC src/run_command.cpp src/bus_harness.cpp)
target_link_libraries(sftc_sil_run PUBLIC sftc_sil_core CLI11::CLI11 Threads::Threads sftc_hal_linux
  PRIVATE sftc_warnings)

add_executable(sftc-sil
  src/main.cpp
  src/plant_cli.cpp
  src/campaign.cpp
  src/campaign_report.cpp)
target_link_libraries(sftc-sil PRIVATE sftc_sil_core sftc_sil_run CLI11::CLI11 Threads::Threads sftc_warnings)
# campaign locates tools/plots/plot_figures.py in the source tree.
target_compile_definitions(sftc-sil PRIVATE SFTC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The two processes of a SIL run over a CAN bus.
add_executable(sftc-ecu src/ecu_main.cpp)
target_link_libraries(sftc-ecu PRIVATE sftc_sil_core sftc_sil_run sftc_hal_linux CLI11::CLI11 sftc_warnings)
add_executable(sftc-plant src/plant_main.cpp)
target_link_libraries(sftc-plant PRIVATE sftc_sil_core sftc_sil_run sftc_hal_linux CLI11::CLI11 sftc_warnings)
# Fault injection between plant and ECU (degradation tests on any transport).
add_executable(sftc-can-proxy src/proxy_main.cpp)
target_link_libraries(sftc-can-proxy PRIVATE sftc_sil_core sftc_hal_linux CLI11::CLI11 sftc_warnings)
