# Host-only physics: the 22-state car with its actuators, the road, faults and uncertainty.
add_library(sftc_plant
  src/plant.cpp
  src/road.cpp
  src/road_samples.cpp
  src/road_track.cpp
  src/road_iso8608.cpp
  src/road_events.cpp
  src/road_profile_csv.cpp
  src/fft.cpp
  src/fault_schedule.cpp
  src/uncertainty.cpp
  src/sensors.cpp)
target_include_directories(sftc_plant PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(sftc_plant PUBLIC Eigen3::Eigen sftc_vehicle PRIVATE sftc_warnings)
# Plant::derivative's corner lanes are the scalar equations' bits only without fused
# multiply-adds (GCC's ISO mode has this by default, clang does not).
target_compile_options(sftc_plant PRIVATE -ffp-contract=off)
# Unoptimized, the Eigen expressions of the corner lanes run 2.5x slower than real time, and the
# sanitizer build's real-time test needs the plant on the wall clock: the plant is optimized
# there too (the sanitizers still check it).
target_compile_options(sftc_plant PRIVATE $<$<CONFIG:Debug>:-O2>)
