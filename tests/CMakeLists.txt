# Every folder under tests/ with a CMakeLists.txt is one group of tests (unit, emulation, CAN,
# safety, target, benchmarks); each registers its own CTest tests with a label of its group.
find_package(GTest REQUIRED)
# The tests sit above every module (cmake/rths_module.cmake): they include what they test, and
# their own helpers, by the path from the repository root.
include_directories(${PROJECT_SOURCE_DIR})
file(GLOB RTHS_TEST_GROUPS LIST_DIRECTORIES true CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(group ${RTHS_TEST_GROUPS})
  if(IS_DIRECTORY ${group} AND EXISTS ${group}/CMakeLists.txt)
    add_subdirectory(${group})
  endif()
endforeach()
