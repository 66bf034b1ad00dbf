# rths: real-time hybrid simulation control image and host tools.
#
# One tree, two kinds of build (see CMakePresets.json):
#  - host: the firmware compiled for Linux, the host-emulation board, the host tools, the tests
#  - mps2-an386: the same firmware cross-compiled for a Cortex-M4F and linked into a QEMU image
cmake_minimum_required(VERSION 3.25)
project(rths VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

# Floating-point contraction (fused multiply-add) is switched off on every build: with it off,
# IEEE double arithmetic gives the same bits on x86-64 (SSE2) and on the Cortex-M (soft double),
# which is what lets the host and target runs of one configuration be compared bit for bit.
add_compile_options(-ffp-contract=off -Wall -Wextra)

if(CMAKE_SYSTEM_NAME STREQUAL "Generic")
  set(RTHS_TARGET_BUILD ON)
else()
  set(RTHS_TARGET_BUILD OFF)
endif()

if(NOT RTHS_TARGET_BUILD)
  set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
endif()

add_subdirectory(firmware)
add_subdirectory(drivers)
add_subdirectory(bsp)

if(NOT RTHS_TARGET_BUILD)
  add_subdirectory(host-tools)
  enable_testing()
  # The sanitizer presets (asan, tsan) label every test with the sanitizer too, so that CTest's
  # label summary shows what ran under it.
  set(RTHS_SANITIZER_LABEL "" CACHE STRING "extra label of every test: the sanitizer of this build (asan, tsan)")
  if(RTHS_SANITIZER_LABEL)
    set_property(DIRECTORY APPEND PROPERTY LABELS ${RTHS_SANITIZER_LABEL})
  endif()
  # The module picture's own configure (cmake/module_graph.cmake) needs the modules, not the tests.
  option(RTHS_MODULE_GRAPH_ONLY "configure for the module graph only: no tests" OFF)
  if(NOT RTHS_MODULE_GRAPH_ONLY)
    add_subdirectory(tests)
  endif()
endif()

# The modules and their allowed arrows as a picture (docs/architecture.md), from CMake's own
# target graph: `cmake --build build --target architecture_graph` configures the project once
# more with --graphviz (in <build>/graphviz), keeps the modules (cmake/module_graph.py) and
# draws docs/architecture-modules.svg with Graphviz's dot. tests/architecture/ checks that the
# committed .dot is the graph of the current CMake files.
include(${PROJECT_SOURCE_DIR}/cmake/rths_module.cmake)
rths_write_module_list()
if(NOT RTHS_TARGET_BUILD)
  find_program(RTHS_DOT dot)
  find_package(Python3 REQUIRED COMPONENTS Interpreter)
  set(RTHS_GRAPHVIZ_DIR ${CMAKE_BINARY_DIR}/graphviz)
  add_custom_target(architecture_graph
    COMMAND ${CMAKE_COMMAND} -DSOURCE=${PROJECT_SOURCE_DIR} -DWORK=${RTHS_GRAPHVIZ_DIR}
            -DOUT=${PROJECT_SOURCE_DIR}/docs/architecture-modules.dot -DPYTHON=${Python3_EXECUTABLE}
            -P ${PROJECT_SOURCE_DIR}/cmake/module_graph.cmake
    COMMAND ${RTHS_DOT} -Tsvg ${PROJECT_SOURCE_DIR}/docs/architecture-modules.dot -o ${PROJECT_SOURCE_DIR}/docs/architecture-modules.svg
    COMMENT "Module graph from cmake --graphviz -> docs/architecture-modules.{dot,svg}"
    VERBATIM)
endif()
