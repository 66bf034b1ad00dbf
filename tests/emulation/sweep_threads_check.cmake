# `rths sweep` runs its cases on two threads: a small sweep, run as the README does, must give
# one row per case (and, in the tsan build, no ThreadSanitizer report: it fails the process).
# Its second axis's labels hold a comma and a double quote, which results.csv must quote
# (RFC 4180) so that every row keeps its column count.
include(${CMAKE_CURRENT_LIST_DIR}/run_rths.cmake)
run_rths_into_empty_out(sweep ${SOURCE}/tests/emulation/data/two-threads-sweep.json --out ${OUT} --no-plots)
file(STRINGS ${OUT}/results.csv rows)
list(LENGTH rows count)
if(NOT count EQUAL 9)
  message(FATAL_ERROR "results.csv has ${count} lines, expected a header and 8 cases")
endif()
foreach(row ${rows})
  if(row MATCHES "^[0-9]")
    if(NOT row MATCHES "^[0-9],(\"linear inverse, alpha = 15\"|\"PID \"\"only\"\"\"),")
      message(FATAL_ERROR "a row does not quote its label per RFC 4180: ${row}")
    endif()
  endif()
endforeach()
# A second run into the same folder is refused (it holds this run's results) ...
execute_process(COMMAND ${RTHS} sweep ${SOURCE}/tests/emulation/data/two-threads-sweep.json --out ${OUT} --no-plots
                RESULT_VARIABLE again ERROR_VARIABLE again_errors OUTPUT_QUIET)
if(again EQUAL 0 OR NOT again_errors MATCHES "earlier run")
  message(FATAL_ERROR "a second sweep into ${OUT} was not refused (${again}): ${again_errors}")
endif()
# ... unless --force, which clears it first.
file(WRITE ${OUT}/report-of-an-old-run.md "old")
execute_process(COMMAND ${RTHS} sweep ${SOURCE}/tests/emulation/data/two-threads-sweep.json --out ${OUT} --no-plots --force
                RESULT_VARIABLE forced ERROR_VARIABLE forced_errors OUTPUT_QUIET)
if(NOT forced EQUAL 0 OR EXISTS ${OUT}/report-of-an-old-run.md)
  message(FATAL_ERROR "--force did not clear ${OUT} (${forced}): ${forced_errors}")
endif()
