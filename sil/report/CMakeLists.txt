# What a run and a campaign write: metrics.json, trace.csv, the summary, the campaign report.
add_library(sftc_report src/run_output.cpp src/campaign_report.cpp)
target_include_directories(sftc_report PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(sftc_report PUBLIC sftc_experiment nlohmann_json::nlohmann_json Threads::Threads
  PRIVATE sftc_warnings)
