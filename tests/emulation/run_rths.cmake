# The opening of the host-tool checks in this folder (cmake -P scripts given RTHS, SOURCE, OUT):
# run_rths_into_empty_out(SUBCOMMAND ARGS...) clears ${OUT}, runs `${RTHS} SUBCOMMAND ARGS...`,
# prints its output, and fails the test naming the subcommand, its exit status and its errors
# when it does not exit 0.
function(run_rths_into_empty_out subcommand)
  file(REMOVE_RECURSE ${OUT})
  execute_process(COMMAND ${RTHS} ${subcommand} ${ARGN}
                  RESULT_VARIABLE result OUTPUT_VARIABLE output ERROR_VARIABLE errors)
  message("${output}")
  if(NOT result EQUAL 0)
    message(FATAL_ERROR "rths ${subcommand} failed (${result}): ${errors}")
  endif()
endfunction()
