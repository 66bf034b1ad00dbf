# The physical servo-hydraulic actuator (bsp/specimen/servo_hydraulic_actuator) against the
# thesis's identified G(s) and its own analytic linearisation, its integration error, the rig
# file's "servo_hydraulic" model, and the opt-in real-time pacer (bsp/host-emu/realtime_pacer).
rths_gtest_group(rths_hydraulics_tests LABEL hydraulics TIMEOUT 300 LINKS rths_host_tools rths_host_emu)

# Speed of each actuator model per tick; built, not run as a test (no timed assertions).
find_package(benchmark REQUIRED)
add_executable(rths_hydraulics_bench servo_hydraulic_benchmark.cpp)
target_link_libraries(rths_hydraulics_bench PRIVATE rths_specimen benchmark::benchmark)
