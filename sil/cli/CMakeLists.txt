# The command-line layer: sftc-sil (run, plant, campaign) and the bus processes sftc-ecu,
# sftc-plant and sftc-can-proxy. Exceptions of the layers below stop here.
add_library(sftc_cli STATIC run_command.cpp plant_cli.cpp campaign.cpp campaign_slurm.cpp)
target_include_directories(sftc_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(sftc_cli PUBLIC sftc_bus sftc_report sftc_campaign CLI11::CLI11 PRIVATE sftc_warnings)
# campaign locates tools/plots/plot_figures.py in the source tree.
target_compile_definitions(sftc_cli PRIVATE SFTC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(sftc-sil main.cpp)
target_link_libraries(sftc-sil PRIVATE sftc_cli sftc_warnings)
# The two processes of a SIL run over a CAN bus.
add_executable(sftc-ecu ecu_main.cpp)
target_link_libraries(sftc-ecu PRIVATE sftc_cli sftc_warnings)
add_executable(sftc-plant plant_main.cpp)
target_link_libraries(sftc-plant PRIVATE sftc_cli sftc_warnings)
# Fault injection between plant and ECU (degradation tests on any transport).
add_executable(sftc-can-proxy proxy_main.cpp)
target_link_libraries(sftc-can-proxy PRIVATE sftc_bus CLI11::CLI11 sftc_warnings)

# Every command in one place, build/<preset>/bin (the harness finds sftc-ecu and sftc-plant beside
# sftc-sil).
set_target_properties(sftc-sil sftc-ecu sftc-plant sftc-can-proxy PROPERTIES
  RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
