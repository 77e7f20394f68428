# Campaigns: campaign files and plans (unit), shards/merge/resume through sftc-sil (script).
add_executable(sftc_campaign_tests test_campaign_file.cpp)
target_link_libraries(sftc_campaign_tests PRIVATE sftc_campaign sftc_catch_main sftc_warnings)
catch_discover_tests(sftc_campaign_tests)

add_test(NAME sil_campaign_shards_merge_and_resume_match_one_machine
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/campaign_shards.sh $<TARGET_FILE:sftc-sil>
          ${CMAKE_CURRENT_BINARY_DIR}/shards)
set_tests_properties(sil_campaign_shards_merge_and_resume_match_one_machine PROPERTIES
  LABELS campaign)

add_test(NAME sil_campaign_runs_are_byte_identical_to_single_runs
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/campaign_single.sh $<TARGET_FILE:sftc-sil>
          ${CMAKE_CURRENT_BINARY_DIR}/single)
set_tests_properties(sil_campaign_runs_are_byte_identical_to_single_runs PROPERTIES
  LABELS campaign)

# Label slurm: a one-node Slurm (tools/slurm-local.sh, root and Debian's slurm packages); skipped
# (exit 77) where it cannot start.
add_test(NAME sil_campaign_slurm_job_array_matches_local
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/campaign_slurm.sh $<TARGET_FILE:sftc-sil> ${PROJECT_SOURCE_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/slurm)
set_tests_properties(sil_campaign_slurm_job_array_matches_local PROPERTIES LABELS slurm
  SKIP_RETURN_CODE 77 RUN_SERIAL TRUE)
