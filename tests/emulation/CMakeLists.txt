# Host-emulation runs: determinism, the analysis tools of `rths run`, bad test files, and the
# thesis's stability results in emulation.
# A hung reader or run fails its test instead of holding the suite (the bad-input tests refuse
# before anything runs, in milliseconds).
rths_gtest_group(rths_emulation_tests LABEL emulation TIMEOUT 300
                 DEFINITIONS RTHS_GROUND_MOTION_DIR="${PROJECT_SOURCE_DIR}/../shared/data/ground-motions")

# The README's main job, end to end (its plots need gnuplot).
add_test(NAME main_job_runs_and_writes_results
  COMMAND ${CMAKE_COMMAND} -DRTHS=$<TARGET_FILE:rths> -DSOURCE=${PROJECT_SOURCE_DIR}
          -DOUT=${CMAKE_CURRENT_BINARY_DIR}/main-job -P ${CMAKE_CURRENT_SOURCE_DIR}/main_job_check.cmake)
set_tests_properties(main_job_runs_and_writes_results PROPERTIES LABELS emulation)
