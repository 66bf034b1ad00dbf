// rths-step-benchmark.elf: the cost of one NumericalSubstructure::step() on the Cortex-M4F
// (issue 3, Benchmarks), for N = 1, 3, 10 DOF, linear and nonlinear, Chen-Ricles and Newmark.
// QEMU emulates no cycle counter; under -icount shift=0 one instruction is 1 ns of virtual
// time, so the 25 MHz free-running timer counts instructions in steps of 40. A loop of known
// length is timed first so the conversion is measured, not assumed (docs/target.md).
#include <cmath>
#include <cstdint>

#include "bsp/mps2-an386/semihosting.hpp"
#include "tests/bench-substructure/benchmark_building.hpp"
#include "bsp/mps2-an386/text_line.hpp"
#include "bsp/mps2-an386/tick_timer.hpp"

namespace {

// 256 steps: a quarter second at 1024 Hz, long enough that the +-1 count of the timer is
// +-0.16 instructions per step, and the ground motion below yields the springs within it.
constexpr int kSteps = 256;
constexpr std::uint32_t kCalibrationIterations = 100000;  // two instructions each

rths::NumericalSubstructure model;
rths::StructureConfiguration configuration;
rths::target::FreeRunningClock timer_clock;
rths::real ground[kSteps + 1];

void print(rths::target::TextLine& line) { rths::target::console_write(line.text("\n").c_str()); }

// Instructions per step of one case, or a negative value if the configuration was refused.
double measure(int stories, bool nonlinear, rths::Integrator integrator, double instructions_per_count) {
  rths::bench::configure_benchmark_building(configuration, stories, nonlinear, integrator);
  if (model.configure(configuration) != rths::Status::ok) return -1.0;
  const rths::real measured_force[rths::kMaxActuators] = {};  // a fixed force input: zero
  rths::real next_displacement[rths::kMaxActuators];
  const std::uint32_t before = timer_clock.elapsed();
  for (int k = 0; k < kSteps; ++k) model.step(measured_force, ground[k], ground[k + 1], next_displacement);
  const std::uint32_t counts = timer_clock.elapsed() - before;
  // Keep the result observable so the steps cannot be dropped.
  asm volatile("" : : "r"(&next_displacement[0]) : "memory");
  return counts * instructions_per_count / kSteps;
}

}  // namespace

// The vector table (startup.cpp) names the tick's handler; this image never starts SysTick.
extern "C" void systick_handler() {}

int main() {
  using rths::target::TextLine;
  // The host benchmark's ground acceleration: a 2 Hz sine of 6 m/s^2, sampled at 1024 Hz.
  for (int k = 0; k <= kSteps; ++k) ground[k] = rths::real(6.0 * std::sin(2 * 3.14159265358979 * 2.0 * k / 1024.0));

  timer_clock.start();
  std::uint32_t iterations = kCalibrationIterations;
  const std::uint32_t before = timer_clock.elapsed();
  asm volatile("1: subs %0, %0, #1\n\tbne 1b" : "+r"(iterations) : : "cc");
  const std::uint32_t calibration_counts = timer_clock.elapsed() - before;
  if (calibration_counts == 0) {
    TextLine l;
    print(l.text("step-benchmark: the timer did not advance during calibration"));
    return 1;
  }
  const double instructions_per_count = 2.0 * kCalibrationIterations / calibration_counts;
  { TextLine l; print(l.text("step-benchmark: calibration_instructions=").unsigned_decimal(2 * kCalibrationIterations).text(" calibration_counts=").unsigned_decimal(calibration_counts)); }

  const int sizes[] = {1, 3, 10};
  const rths::Integrator integrators[] = {rths::Integrator::chen_ricles, rths::Integrator::newmark_average};
  for (rths::Integrator integrator : integrators) {
    for (int nonlinear = 0; nonlinear < 2; ++nonlinear) {
      for (int stories : sizes) {
        const double instructions = measure(stories, nonlinear != 0, integrator, instructions_per_count);
        const char* integrator_name = integrator == rths::Integrator::chen_ricles ? "chen_ricles" : "newmark";
        TextLine l;
        l.text("step N=").unsigned_decimal(stories).text(nonlinear ? " nonlinear " : " linear ").text(integrator_name);
        if (instructions < 0) {
          print(l.text(" configuration refused"));
          return 1;
        }
        print(l.text(" instructions_per_step ").fixed(instructions, 1).text(" not_converged_steps ").unsigned_decimal(model.not_converged_steps()));
      }
    }
  }
  { TextLine l; print(l.text("step-benchmark done")); }
  return 0;
}
