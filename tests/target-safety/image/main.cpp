// The safety-scenario image: every fault scenario of tests/safety/ (kFaultScenarios) and a
// seeded batch of random fault sequences, run on the full tick against the emulated rig on the
// Cortex-M4F itself, judged by the image (scenario_verdict) and printed over semihosting. The
// image exits with success only if every scenario and every random case passed.
//
// The ticks run back to back from main (no timer): the scenarios are a property of the tick's
// logic, and the host runs them the same way (tests/target-safety/ compares the two reports).
#include <cstdint>

#include "tests/target-safety/image/baked_setup.hpp"
#include "tests/target-safety/image/scenario_report.hpp"
#include "bsp/mps2-an386/semihosting.hpp"
#include "bsp/mps2-an386/text_line.hpp"
#include "bsp/mps2-an386/tick_timer.hpp"

namespace {

rths::safety_test::ScenarioSetup setup;
rths::safety_test::ScenarioBench bench;  // the tick's 512 KiB ground-motion buffer: in .bss
double ground[rths::kMaxGroundMotionSamples];
rths::target::FreeRunningClock clock;

void print_line(const char* text) {
  rths::target::console_write(text);
  rths::target::console_write("\n");
}

}  // namespace

// The vector table (startup.cpp) names the tick interrupt; this image never starts the timer.
extern "C" void systick_handler() {}

int main() {
  if (!rths::safety_test::load_baked_setup(setup, ground)) {
    print_line("safety-scenarios: the baked ground motion does not fit the buffer");
    return 1;
  }
  clock.start();
  const bool pass = rths::safety_test::run_scenario_report(setup, bench, print_line);
  // 25 MHz counts of virtual time; under -icount shift=0 one count is 40 instructions. The
  // 32-bit counter wraps after 171 s of virtual time, far beyond this run.
  const std::uint32_t counts = clock.elapsed();
  rths::target::TextLine line;
  print_line(line.text("target: run_counts=").unsigned_decimal(counts).c_str());
  return pass ? 0 : 1;
}
