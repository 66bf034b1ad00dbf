# The physical servo-hydraulic actuator (bsp/specimen/servo_hydraulic_actuator) against the
# thesis's identified G(s) and its own analytic linearisation, its integration error, the rig
# file's "servo_hydraulic" model, and the opt-in real-time pacer (bsp/host-emu/realtime_pacer).
file(GLOB RTHS_HYDRAULICS_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
add_executable(rths_hydraulics_tests ${RTHS_HYDRAULICS_TEST_SOURCES})
target_link_libraries(rths_hydraulics_tests PRIVATE rths_host_tools rths_host_emu GTest::gtest_main)
target_compile_definitions(rths_hydraulics_tests PRIVATE RTHS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_include_directories(rths_hydraulics_tests PRIVATE ${PROJECT_SOURCE_DIR})
include(GoogleTest)
gtest_discover_tests(rths_hydraulics_tests PROPERTIES LABELS hydraulics TIMEOUT 300)

# Speed of each actuator model per tick; built, not run as a test (no timed assertions).
find_package(benchmark REQUIRED)
add_executable(rths_hydraulics_bench servo_hydraulic_benchmark.cpp)
target_link_libraries(rths_hydraulics_bench PRIVATE rths_specimen benchmark::benchmark)
