# Campaigns at scale: campaign files, the plan of runs (ids, reproduce lines, shards), the worker
# that runs a shard and its results in SQLite, assembly of shards, the Slurm job array.
find_package(SQLite3 REQUIRED)  # Debian: libsqlite3-dev
add_library(sftc_campaign
  src/campaign_file.cpp
  src/plan.cpp
  src/result_store.cpp
  src/runner.cpp)
target_include_directories(sftc_campaign PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(sftc_campaign PUBLIC sftc_report sftc_experiment Threads::Threads
  PRIVATE SQLite::SQLite3 tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json sftc_warnings)
