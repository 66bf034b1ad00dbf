# Every folder under tests/ with a CMakeLists.txt is one group of tests (unit, emulation, CAN,
# safety, target, benchmarks); each registers its own CTest tests with a label of its group.
find_package(GTest REQUIRED)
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
