# The experiment model: scenarios (built-in and TOML files), the controller variants and their
# parameters, the in-process closed loop, traces and metrics, and what a command line asks for.
add_library(sftc_experiment
  src/scenario.cpp
  src/scenario_file.cpp
  src/toml_key_depth.cpp
  src/controller_config.cpp
  src/controller_variant.cpp
  src/simulation.cpp
  src/experiment.cpp
  src/run_options.cpp
  src/metrics.cpp
  src/ride_criteria.cpp
  src/trace.cpp
  src/whole_file.cpp)
target_include_directories(sftc_experiment PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(sftc_experiment PUBLIC sftc_plant sftc_control
  PRIVATE tomlplusplus::tomlplusplus sftc_warnings)
