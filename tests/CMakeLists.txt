# Every folder under tests/ with a CMakeLists.txt is one group of tests (unit, emulation, CAN,
# safety, target, benchmarks); each registers its own CTest tests with a label of its group.
find_package(GTest REQUIRED)
# The tests sit above every module (cmake/rths_module.cmake): they include what they test, and
# their own helpers, by the path from the repository root.
include_directories(${PROJECT_SOURCE_DIR})
include(GoogleTest)

# rths_gtest_group(TARGET LABEL label [SOURCES src...] [LINKS lib...] [DEFINITIONS def...]
#                  [TIMEOUT s] [DISCOVERY_TIMEOUT s])
# A group's GTest executable, as every group had spelled it out: its sources (default: every
# *_test.cpp of the group's folder), LINKS (default: the host tools) and GTest's main,
# RTHS_SOURCE_DIR and DEFINITIONS, and each test discovered with the group's label (and
# TIMEOUT, when given: a hung test fails instead of holding the suite).
function(rths_gtest_group target)
  cmake_parse_arguments(PARSE_ARGV 1 GROUP "" "LABEL;TIMEOUT;DISCOVERY_TIMEOUT" "SOURCES;LINKS;DEFINITIONS")
  if(NOT GROUP_LABEL)
    message(FATAL_ERROR "rths_gtest_group(${target}): LABEL is required")
  endif()
  if(NOT GROUP_SOURCES)
    file(GLOB GROUP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
  endif()
  if(NOT GROUP_LINKS)
    set(GROUP_LINKS rths_host_tools)
  endif()
  add_executable(${target} ${GROUP_SOURCES})
  target_link_libraries(${target} PRIVATE ${GROUP_LINKS} GTest::gtest_main)
  target_compile_definitions(${target} PRIVATE RTHS_SOURCE_DIR="${PROJECT_SOURCE_DIR}" ${GROUP_DEFINITIONS})
  set(properties LABELS ${GROUP_LABEL})
  if(GROUP_TIMEOUT)
    list(APPEND properties TIMEOUT ${GROUP_TIMEOUT})
  endif()
  set(discovery "")
  if(GROUP_DISCOVERY_TIMEOUT)
    set(discovery DISCOVERY_TIMEOUT ${GROUP_DISCOVERY_TIMEOUT})
  endif()
  gtest_discover_tests(${target} ${discovery} PROPERTIES ${properties})
endfunction()
file(GLOB RTHS_TEST_GROUPS LIST_DIRECTORIES true CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*)
# The sanitizer presets skip the groups whose tests they do not run (benchmarks, QEMU images,
# the fuzzer, the SLICOT cross-check): building them would only cost CI time.
set(RTHS_SKIP_TEST_GROUPS "" CACHE STRING "folders under tests/ not built (a ;-list)")
foreach(group ${RTHS_TEST_GROUPS})
  get_filename_component(group_name ${group} NAME)
  if(group_name IN_LIST RTHS_SKIP_TEST_GROUPS)
    continue()
  endif()
  if(IS_DIRECTORY ${group} AND EXISTS ${group}/CMakeLists.txt)
    add_subdirectory(${group})
  endif()
endforeach()
