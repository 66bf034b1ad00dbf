// The fault scenarios again, with the filter and controller in Q31 (the fixed-point image's
// arithmetic, firmware/signal/tracking_arithmetic.hpp), for both thesis controllers. The
// supervisor, the anti-windup and the DAC path are the same code, but the Q31 controller never
// returns a non-finite command (a NaN input reads as 0) and saturates instead, so every path
// from a fault to the DAC is checked again in this arithmetic: the portable verdict of each
// scenario (scenario_verdict.hpp, the rules of EveryFault) must be a pass.
#include <gtest/gtest.h>

#include <cstdio>
#include <string>
#include <tuple>

#include "tests/safety/fault_scenarios.hpp"
#include "tests/safety/scenario_verdict.hpp"
#include "tests/safety/thesis_setup.hpp"

namespace rths::safety_test {
namespace {

class EveryFaultInQ31 : public ::testing::TestWithParam<std::tuple<int, int>> {};

TEST_P(EveryFaultInQ31, PassesTheScenarioVerdict) {
  const FaultScenario& scenario = kFaultScenarios[std::get<1>(GetParam())];
  static std::unique_ptr<HostSetup> setups[kThesisTestFileCount];
  const int file = std::get<0>(GetParam());
  if (!setups[file]) setups[file] = thesis_setup(kThesisTestFiles[file]);
  HostSetup setup = *setups[file];  // own copy: the scenario may touch the ground motion
  setup.scenario.ground_acceleration = setup.ground.data();
  ASSERT_NE(setup.scenario.coefficients.flags & kFlagFixedPointScaled, 0u);
  Bench<Q31Arithmetic> bench(setup.scenario.rig);
  const ScenarioResult r = run_fault_scenario(setup.scenario, scenario, *bench.tick, bench.emulated_rig, bench.board);
  ASSERT_EQ(r.status, Status::ok);
  const std::uint32_t verdict = scenario_verdict(scenario, r, setup.scenario.rig.limits, kThesisActuatorHalfStroke,
                                                   kThesisActuatorForceCapacity);
  std::printf("[safety q31] %-13s %-32s latency %3u ticks (bound %3u), largest step %.4g, peak |f| %.1f, verdict %s\n",
              kThesisControllerNames[file], scenario.name, r.latency, scenario.detect_within, r.invariants.largest_step,
              r.peak_true_force, verdict == 0 ? "pass" : "FAIL");
  EXPECT_EQ(verdict, 0u) << scenario.name << ": failed rules 0x" << std::hex << verdict << " (first: "
                         << verdict_rule_name(verdict & (~verdict + 1)) << "), first cause " << cause_name(r.first_cause);
  EXPECT_EQ(r.invariants.violations, 0u);
}

INSTANTIATE_TEST_SUITE_P(Safety, EveryFaultInQ31,
                         ::testing::Combine(::testing::Range(0, kThesisTestFileCount),
                                            ::testing::Range(0, kFaultScenarioCount)),
                         [](const ::testing::TestParamInfo<std::tuple<int, int>>& info) {
                           return scenario_case_name(std::get<0>(info.param), std::get<1>(info.param));
                         });

}  // namespace
}  // namespace rths::safety_test
