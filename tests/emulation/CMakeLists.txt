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

# `rths sweep` on two threads (label threads: the tsan preset runs it under ThreadSanitizer),
# RFC 4180 labels in results.csv, and an output folder refused unless --force.
add_test(NAME sweep_runs_cases_on_two_threads
  COMMAND ${CMAKE_COMMAND} -DRTHS=$<TARGET_FILE:rths> -DSOURCE=${PROJECT_SOURCE_DIR}
          -DOUT=${CMAKE_CURRENT_BINARY_DIR}/two-threads-sweep -P ${CMAKE_CURRENT_SOURCE_DIR}/sweep_threads_check.cmake)
set_tests_properties(sweep_runs_cases_on_two_threads PROPERTIES LABELS "emulation;threads" TIMEOUT 300)
# A sweep whose first axis is the controller: its plots by position, with the controllers' names.
add_test(NAME sweep_plots_a_first_axis_of_names
  COMMAND ${CMAKE_COMMAND} -DRTHS=$<TARGET_FILE:rths> -DSOURCE=${PROJECT_SOURCE_DIR}
          -DOUT=${CMAKE_CURRENT_BINARY_DIR}/named-first-axis-sweep -P ${CMAKE_CURRENT_SOURCE_DIR}/sweep_named_axis_check.cmake)
set_tests_properties(sweep_plots_a_first_axis_of_names PROPERTIES LABELS emulation TIMEOUT 300)
# `rths analyze` on the MDOF frame: every point of its table consistent, and its figure drawn.
add_test(NAME analyze_mdof_frame_table_and_figure
  COMMAND ${CMAKE_COMMAND} -DRTHS=$<TARGET_FILE:rths> -DSOURCE=${PROJECT_SOURCE_DIR}
          -DOUT=${CMAKE_CURRENT_BINARY_DIR}/mdof-frame-analysis -P ${CMAKE_CURRENT_SOURCE_DIR}/mdof_analysis_check.cmake)
set_tests_properties(analyze_mdof_frame_table_and_figure PROPERTIES LABELS emulation TIMEOUT 300)
