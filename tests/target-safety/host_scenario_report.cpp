// The safety-scenario report computed on the host from the same generated source as the QEMU
// image (`rths export-target` of the same test file: the same configuration bits and ground
// motion), with the host's build of the firmware and rig, printed exactly as the image prints
// it (tests/target-safety/image/): the reference the target's report is compared with.
// Exit status 0 only if every scenario and the random batch passed here too.
#include <cstdio>

#include "tests/target-safety/image/baked_setup.hpp"
#include "tests/target-safety/image/scenario_report.hpp"

namespace {
rths::safety_test::ScenarioSetup setup;
rths::safety_test::ScenarioBench bench;  // holds a 512 KiB tick, like the image's
double ground[rths::kMaxGroundMotionSamples];
}  // namespace

int main() {
  if (!rths::safety_test::load_baked_setup(setup, ground)) {
    std::fprintf(stderr, "host_scenario_report: the baked ground motion does not fit the buffer\n");
    return 2;
  }
  const bool pass =
      rths::safety_test::run_scenario_report(setup, bench, [](const char* line) { std::printf("%s\n", line); });
  return pass ? 0 : 1;
}
