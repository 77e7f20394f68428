# The only place that knows about processes and files: scenarios, the in-process run, traces,
# metrics, the sftc-sil command.
add_library(sftc_sil_core
  src/scenario.cpp
  src/simulation.cpp
  src/trace.cpp
  src/metrics.cpp
  src/controller_config.cpp)
target_include_directories(sftc_sil_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(sftc_sil_core PUBLIC sftc_plant sftc_firmware nlohmann_json::nlohmann_json
  tomlplusplus::tomlplusplus PRIVATE sftc_warnings)

add_executable(sftc-sil src/main.cpp)
target_link_libraries(sftc-sil PRIVATE sftc_sil_core CLI11::CLI11 sftc_warnings)
