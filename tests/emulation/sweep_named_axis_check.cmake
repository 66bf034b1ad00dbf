# `rths sweep` whose first axis is named values (controllers), not numbers: the plots used that
# axis as gnuplot's x column, gnuplot found no valid points, and the sweep failed (exit 1) after
# writing results.csv. Now such an axis is plotted by position, each tic named: the sweep exits
# 0, every plot is written, and its script places points by row with the names as tics.
include(${CMAKE_CURRENT_LIST_DIR}/run_rths.cmake)
run_rths_into_empty_out(sweep ${SOURCE}/tests/emulation/data/named-first-axis-sweep.json --out ${OUT})
file(GLOB scripts ${OUT}/*.gp)
list(LENGTH scripts script_count)
if(script_count EQUAL 0)
  message(FATAL_ERROR "no plot script in ${OUT}")
endif()
foreach(script ${scripts})
  string(REGEX REPLACE "\\.gp$" ".png" png ${script})
  if(NOT EXISTS ${png})
    message(FATAL_ERROR "${png} was not written")
  endif()
  file(READ ${script} text)
  if(NOT text MATCHES "using 0:2:xtic\\(1\\)")
    message(FATAL_ERROR "${script} does not plot the named axis by position: ${text}")
  endif()
endforeach()
# The report names the controllers (its tables take the labels as they are).
file(READ ${OUT}/report.md report)
if(NOT report MATCHES "inner loop only")
  message(FATAL_ERROR "report.md does not name the controllers")
endif()
