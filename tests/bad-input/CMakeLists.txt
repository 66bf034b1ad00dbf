# Hostile input (label bad_input): each input family - test, rig, design, analysis and sweep
# files, ground-motion records, command logs, candump logs, images, result folders - fed the
# values a careless or hostile user gives (NaN, infinities, 1e308, 1e-300, negative, zero,
# integers that wrap), and a generated sweep of those values over every numeric field of the
# example files. Each refusal must be clean and name the field; anything accepted must run to
# finite results. Every test has a CTest TIMEOUT, so a hang fails it instead of stalling CI.
file(GLOB RTHS_BAD_INPUT_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
add_executable(rths_bad_input_tests ${RTHS_BAD_INPUT_TEST_SOURCES})
target_link_libraries(rths_bad_input_tests PRIVATE rths_host_tools GTest::gtest_main)
target_compile_definitions(rths_bad_input_tests PRIVATE
  RTHS_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  RTHS_GROUND_MOTION_DIR="${PROJECT_SOURCE_DIR}/../shared/data/ground-motions"
  RTHS_BINARY="$<TARGET_FILE:rths>"
  RTHS_SCRATCH_DIR="${CMAKE_CURRENT_BINARY_DIR}/scratch")
add_dependencies(rths_bad_input_tests rths)
include(GoogleTest)
# The generated sweeps (NumericFieldSweep.*) run some 400 full tests each: they run in the plain
# build only (label "plain", tests/CMakeLists.txt), the rest under ASan as well. 600 s: a hang
# still fails, it only fails later on a loaded 2-core machine.
gtest_discover_tests(rths_bad_input_tests TEST_FILTER "NumericFieldSweep.*" TEST_LIST rths_numeric_field_sweep_tests
                     PROPERTIES LABELS bad_input TIMEOUT 600 DISCOVERY_TIMEOUT 60)
gtest_discover_tests(rths_bad_input_tests TEST_FILTER "-NumericFieldSweep.*"
                     PROPERTIES LABELS bad_input TIMEOUT 600 DISCOVERY_TIMEOUT 60)
# The second label goes on after discovery: gtest_discover_tests writes a list-valued property
# as separate words (LABELS bad_input plain sets only bad_input).
set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${CMAKE_CURRENT_SOURCE_DIR}/numeric_field_sweep_is_plain.cmake)
rths_plain_suite_programs(rths_bad_input_tests)
