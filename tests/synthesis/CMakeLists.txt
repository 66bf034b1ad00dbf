# Controller synthesis and RTHS analysis (issue 4): Riccati, NCF, Butterworth, design, bad input,
# identification, and the analysis's stability predictions against lockstep emulation runs.
add_executable(synthesis_tests
  riccati_test.cpp
  butterworth_test.cpp
  design_test.cpp
  analysis_test.cpp
  emulation_agreement_test.cpp
  identify_test.cpp
  real_loop_test.cpp
  plant_set_test.cpp
  controller_export_test.cpp
  precompensator_options_test.cpp
  damping_floor_test.cpp
  strategies_test.cpp)
target_link_libraries(synthesis_tests PRIVATE rths_host_tools GTest::gtest_main)
target_compile_definitions(synthesis_tests PRIVATE RTHS_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
gtest_discover_tests(synthesis_tests PROPERTIES LABELS synthesis TIMEOUT 120 DISCOVERY_TIMEOUT 60)

find_package(benchmark QUIET)
if(benchmark_FOUND)
  add_executable(synthesis_benchmarks synthesis_benchmark.cpp)
  target_link_libraries(synthesis_benchmarks PRIVATE rths_host_tools benchmark::benchmark)
  target_compile_definitions(synthesis_benchmarks PRIVATE RTHS_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  add_test(NAME synthesis_benchmarks COMMAND synthesis_benchmarks --benchmark_min_time=0.05)
  set_tests_properties(synthesis_benchmarks PROPERTIES LABELS bench)
endif()
