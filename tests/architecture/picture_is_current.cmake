# cmake -DSOURCE=<repository> -DWORK=<scratch folder> -DPYTHON=<python3> -P picture_is_current.cmake
# The module graph of the current CMake files (cmake/module_graph.cmake, as the target
# architecture_graph makes it) must be the committed docs/architecture-modules.dot: the picture
# in docs/architecture.md is the build's, not a drawing that drifted.
execute_process(COMMAND ${CMAKE_COMMAND} -DSOURCE=${SOURCE} -DWORK=${WORK} -DOUT=${WORK}/architecture-modules.dot
                        -DPYTHON=${PYTHON} -P ${SOURCE}/cmake/module_graph.cmake
                RESULT_VARIABLE generated)
if(NOT generated EQUAL 0)
  message(FATAL_ERROR "the module graph could not be generated")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} -E compare_files ${WORK}/architecture-modules.dot ${SOURCE}/docs/architecture-modules.dot
                RESULT_VARIABLE differs)
if(NOT differs EQUAL 0)
  execute_process(COMMAND diff -u ${SOURCE}/docs/architecture-modules.dot ${WORK}/architecture-modules.dot)
  message(FATAL_ERROR "docs/architecture-modules.dot is not the graph of the current CMake files: "
                      "cmake --build build --target architecture_graph, and commit docs/architecture-modules.{dot,svg}")
endif()
message(STATUS "docs/architecture-modules.dot is the graph of the current CMake files")
