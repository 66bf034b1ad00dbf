# cmake -DSOURCE=<repository> -DWORK=<scratch build folder> -DOUT=<modules.dot> -DPYTHON=<python3>
#       -P module_graph.cmake
# Configures the project in WORK with `cmake --graphviz` (only the configure: nothing is
# built) and keeps the modules and their links (cmake/module_graph.py) in OUT.
foreach(variable SOURCE WORK OUT PYTHON)
  if(NOT DEFINED ${variable})
    message(FATAL_ERROR "module_graph.cmake: -D${variable}=... is required")
  endif()
endforeach()
file(MAKE_DIRECTORY ${WORK})
# Only the whole graph: no per-target files, no external libraries.
file(WRITE ${WORK}/CMakeGraphVizOptions.cmake
     "set(GRAPHVIZ_EXTERNAL_LIBS OFF)\nset(GRAPHVIZ_GENERATE_PER_TARGET OFF)\nset(GRAPHVIZ_GENERATE_DEPENDERS OFF)\n")
execute_process(COMMAND ${CMAKE_COMMAND} -S ${SOURCE} -B ${WORK} -G Ninja -DRTHS_MODULE_GRAPH_ONLY=ON --graphviz=${WORK}/rths.dot
                OUTPUT_FILE ${WORK}/configure.log ERROR_FILE ${WORK}/configure.log RESULT_VARIABLE configured)
if(NOT configured EQUAL 0)
  message(FATAL_ERROR "module_graph.cmake: configuring ${SOURCE} in ${WORK} failed (${WORK}/configure.log)")
endif()
execute_process(COMMAND ${PYTHON} ${SOURCE}/cmake/module_graph.py ${WORK}/rths.dot ${WORK}/modules/modules.txt ${OUT}
                RESULT_VARIABLE drawn)
if(NOT drawn EQUAL 0)
  message(FATAL_ERROR "module_graph.cmake: cmake/module_graph.py refused the graph")
endif()
