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

# `make test` runs each test once. The tests that need QEMU, User-Mode Linux or an optimised
# build (benchmarks), and the generated bad-input sweep (too slow under a sanitizer), carry the
# label "plain" and run in the plain host build (test preset "plain"); every other test runs
# under ASan + UBSan instead (preset "asan", which excludes the label). So the plain build need
# only make the programs of the "plain" tests: the target rths_plain_suite.
#  - The groups below are "plain" as a whole; a sanitizer build does not build them at all.
#  - A "plain" test elsewhere (the UML sessions, the sweep, the benchmarks) is labelled where it
#    is defined, and names its programs with rths_plain_suite_programs().
set(RTHS_PLAIN_ONLY_TEST_GROUPS bench-emulation bench-substructure can-a53 fuzz slicot target target-a53
    target-safety target-step-benchmark)
add_custom_target(rths_plain_suite)
add_dependencies(rths_plain_suite rths)
function(rths_plain_suite_programs)
  add_dependencies(rths_plain_suite ${ARGN})
endfunction()
# Every target a plain-only group defines (in its folder or below) that a full build makes.
function(rths_plain_suite_group directory)
  get_property(targets DIRECTORY ${directory} PROPERTY BUILDSYSTEM_TARGETS)
  foreach(target ${targets})
    get_target_property(excluded ${target} EXCLUDE_FROM_ALL)
    if(NOT excluded)
      add_dependencies(rths_plain_suite ${target})
    endif()
  endforeach()
  get_property(subdirectories DIRECTORY ${directory} PROPERTY SUBDIRECTORIES)
  foreach(subdirectory ${subdirectories})
    rths_plain_suite_group(${subdirectory})
  endforeach()
endfunction()

set(RTHS_SKIP_TEST_GROUPS "" CACHE STRING "folders under tests/ not built (a ;-list)")
foreach(group ${RTHS_TEST_GROUPS})
  get_filename_component(group_name ${group} NAME)
  if(NOT IS_DIRECTORY ${group} OR NOT EXISTS ${group}/CMakeLists.txt OR group_name IN_LIST RTHS_SKIP_TEST_GROUPS)
    continue()
  endif()
  set(plain_only FALSE)
  if(group_name IN_LIST RTHS_PLAIN_ONLY_TEST_GROUPS)
    set(plain_only TRUE)
  endif()
  if(plain_only AND RTHS_SANITIZER_LABEL)
    continue()  # a sanitizer build would only spend CI time building what it never runs
  endif()
  add_subdirectory(${group})
  if(plain_only)
    set_property(DIRECTORY ${group} APPEND PROPERTY LABELS plain)
    rths_plain_suite_group(${group})
  endif()
endforeach()
