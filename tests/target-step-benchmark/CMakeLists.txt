# Target step benchmark (label "target"): instructions per NumericalSubstructure::step() on the
# QEMU Cortex-M4F image rths-step-benchmark.elf (tests/target-step-benchmark/image/), issue 3's
# Benchmarks. The image is built by tests/target's target_image_build (it builds every image
# of <host build>/mps2-an386), so these tests require its fixture. Nothing is asserted about
# speed beyond orderings that follow from the work done (springs add work, 10 DOF > 1 DOF).
set(RTHS_STEP_BENCHMARK_IMAGE ${CMAKE_BINARY_DIR}/mps2-an386/bsp/mps2-an386/step-benchmark/rths-step-benchmark.elf)
set(RTHS_STEP_BENCHMARK_RUN_DIR ${CMAKE_CURRENT_BINARY_DIR}/run)
add_test(NAME target_step_benchmark_qemu_run
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_step_benchmark.sh ${RTHS_STEP_BENCHMARK_IMAGE}
                 ${CMAKE_CURRENT_SOURCE_DIR}/check_step_benchmark.sh ${RTHS_STEP_BENCHMARK_RUN_DIR})
set_tests_properties(target_step_benchmark_qemu_run PROPERTIES LABELS target FIXTURES_REQUIRED rths_target_image
                     FIXTURES_SETUP rths_target_step_benchmark_run TIMEOUT 150)
add_test(NAME target_step_benchmark_checks_can_fail
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/checker_self_test.sh ${CMAKE_CURRENT_SOURCE_DIR}/check_step_benchmark.sh
                 ${RTHS_STEP_BENCHMARK_RUN_DIR} ${CMAKE_CURRENT_BINARY_DIR}/checker-self-test)
set_tests_properties(target_step_benchmark_checks_can_fail PROPERTIES LABELS target
                     FIXTURES_REQUIRED rths_target_step_benchmark_run)
