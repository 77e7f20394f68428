# Fault tests of the bus processes (issue 12): kills and signals at random points, floods,
# overlapping runs, a stray ECU, full disks, bad inputs. Label faults; RUN_SERIAL because each case
# times how fast processes stop, which a loaded machine would blur. tests/faults/kill_trials.sh is
# the 100-trial measurement (not in CI).
set(sftc_fault_cases
  ecu_killed plant_killed sigint_group sigterm_harness harness_sigkill plant_no_ecu_flood
  overlapping_runs stray_ecu proxy_same_bus proxy_sigterm usage_exit_codes full_disk
  stale_outputs realtime_plant_vanishes memory_flat_inproc memory_flat_bus)
foreach(case IN LISTS sftc_fault_cases)
  add_test(NAME faults_${case}
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/faults.sh ${PROJECT_BINARY_DIR}/bin
            ${CMAKE_CURRENT_BINARY_DIR}/${case} ${case})
  set_tests_properties(faults_${case} PROPERTIES LABELS faults RUN_SERIAL TRUE
    SKIP_RETURN_CODE 77 TIMEOUT 120)
endforeach()
add_test(NAME faults_kill_trials_few
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/kill_trials.sh ${PROJECT_BINARY_DIR}/bin
          ${CMAKE_CURRENT_BINARY_DIR}/kill_trials 3)
set_tests_properties(faults_kill_trials_few PROPERTIES LABELS faults RUN_SERIAL TRUE TIMEOUT 300)
