# Plant tests (physics, road, faults, uncertainty, sensors) and the cross-check of the plant against
# an independent Python reference.
find_package(Threads REQUIRED)  # the shared road samples are raced on two threads
add_executable(sftc_plant_tests
  test_plant_physics.cpp
  test_small_angle.cpp
  test_road.cpp
  test_road_samples.cpp
  test_road_iso8608.cpp
  test_road_events.cpp
  test_road_profile_csv.cpp
  test_plant_options.cpp
  test_fault_schedule.cpp
  test_uncertainty.cpp
  test_sensors.cpp)
target_link_libraries(sftc_plant_tests PRIVATE sftc_plant sftc_catch_main sftc_warnings Threads::Threads)
# The per-corner reference of Plant::derivative must round as the plant does: no fused multiply-add.
target_compile_options(sftc_plant_tests PRIVATE -ffp-contract=off)
catch_discover_tests(sftc_plant_tests)

# The C++ plant (sftc-sil plant) against tests/plant/reference/plant_reference.py, written independently
# from model.md: same valve commands, RK4 at 1e-4 s, traces equal to 1e-9 of each column's range.
foreach(road_case IN ITEMS road no-road)
  set(extra_args "")
  if(road_case STREQUAL "no-road")
    set(extra_args "--no-road")
  endif()
  add_test(NAME plant_matches_python_reference_${road_case}
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/reference/crosscheck.sh ${Python3_EXECUTABLE}
            $<TARGET_FILE:sftc-sil> ${CMAKE_CURRENT_BINARY_DIR}/crosscheck/${road_case} ${extra_args})
  set_tests_properties(plant_matches_python_reference_${road_case} PROPERTIES
    LABELS crosscheck TIMEOUT 300)
endforeach()

