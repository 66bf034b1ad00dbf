# The fixed-point (Q31) and single-precision controller and filter against the double-precision
# design (issue 8): the host tool's scaling, and step and frequency responses with SNR in dB.
add_executable(fixed_point_tests
  fixed_point_scaling_test.cpp
  fixed_point_accuracy_test.cpp
  closed_loop_q31_test.cpp
  arithmetic_command_test.cpp
  q31_format_test.cpp
  rig_displacement_range_test.cpp)
target_link_libraries(fixed_point_tests PRIVATE rths_host_tools GTest::gtest_main)
target_compile_definitions(fixed_point_tests PRIVATE RTHS_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
                                                     RTHS_TEST_OUT_DIR="${CMAKE_CURRENT_BINARY_DIR}/out")
gtest_discover_tests(fixed_point_tests PROPERTIES LABELS fixed_point DISCOVERY_TIMEOUT 60)

# Host cost of one controller tick (output + commit) and one filter step, double / float / Q31,
# on the thesis H-infinity image: ratios in one run (the target's instruction counts are in
# tests/target, docs/target.md).
find_package(benchmark QUIET)
if(benchmark_FOUND)
  add_executable(fixed_point_benchmarks fixed_point_benchmark.cpp)
  target_link_libraries(fixed_point_benchmarks PRIVATE rths_host_tools benchmark::benchmark)
  target_compile_definitions(fixed_point_benchmarks PRIVATE RTHS_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  add_test(NAME fixed_point_benchmarks COMMAND fixed_point_benchmarks --benchmark_min_time=0.05)
  set_tests_properties(fixed_point_benchmarks PROPERTIES LABELS bench)
endif()
