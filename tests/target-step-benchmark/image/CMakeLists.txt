# rths-step-benchmark.elf: instructions per NumericalSubstructure::step() on the Cortex-M4F
# under QEMU -icount (issue 3, Benchmarks). Included from bsp/mps2-an386/CMakeLists.txt, whose startup,
# semihosting console, linker script and sealing (rths_finish_image) it reuses. No RTHS test is
# baked in: the buildings are configured in the image (tests/bench-substructure/benchmark_building.hpp, shared with the host benchmark).
# tests/target-step-benchmark/ runs it.
add_executable(rths_step_benchmark
  main.cpp
  ${PROJECT_SOURCE_DIR}/bsp/mps2-an386/startup.cpp
  ${PROJECT_SOURCE_DIR}/bsp/mps2-an386/semihosting.cpp
  ${PROJECT_SOURCE_DIR}/bsp/mps2-an386/decimal_format.cpp)
target_include_directories(rths_step_benchmark PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(rths_step_benchmark PRIVATE rths_firmware rths_drivers)
rths_finish_image(rths_step_benchmark rths-step-benchmark)
