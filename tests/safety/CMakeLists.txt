# Safety: the supervisor's state machine, fault injection on the emulated rig for every input and
# every limit, the unstable RTHS stopped in time, and seeded random fault sequences.
# The scenario logic (fault_board.hpp, fault_scenarios.hpp, random_fault_sequences.hpp,
# safety_invariants.hpp) is plain, portable C++ so that the target image can run it too.
add_executable(safety_tests
  supervisor_state_machine_test.cpp
  fault_injection_test.cpp
  unstable_rths_test.cpp
  random_fault_sequences_test.cpp
  rig_limits_file_test.cpp
  tick_watchdog_test.cpp
  detection_time_test.cpp
  anti_windup_test.cpp
  rate_limit_oscillation_test.cpp
  q31_fault_injection_test.cpp)
target_link_libraries(safety_tests PRIVATE rths_host_tools GTest::gtest_main)
target_compile_definitions(safety_tests PRIVATE RTHS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
include(GoogleTest)
gtest_discover_tests(safety_tests PROPERTIES LABELS safety TIMEOUT 180 DISCOVERY_TIMEOUT 60)
