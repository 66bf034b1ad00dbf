// Fault injection on the full tick driving the emulated thesis rig (w = 5 Hz, El Centro x 0.1,
// the limits of examples/rigs/thesis-rig.json), once with each controller of kThesisTestFiles
// (the lab's H-infinity design and the linear inverse compensation): for every input
// and every limit, the trip is detected within the stated ticks, the reaction is reached
// within the stated ticks, the command never steps by more than the rate limit, the latch
// holds, reset is refused while the cause persists and accepted once it has cleared.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <tuple>

#include "tests/safety/fault_scenarios.hpp"
#include "tests/safety/scenario_verdict.hpp"
#include "tests/safety/thesis_setup.hpp"

namespace rths::safety_test {
namespace {

// One setup per test file, read once.
const HostSetup& shared_setup(int file) {
  static std::unique_ptr<HostSetup> setups[kThesisTestFileCount];
  if (!setups[file]) setups[file] = thesis_setup(kThesisTestFiles[file]);
  return *setups[file];
}

std::string controller_name(const ::testing::TestParamInfo<int>& info) { return kThesisControllerNames[info.param]; }

// The names of the verdict's failed rules.
std::string failed_rules(std::uint32_t verdict) {
  std::string names;
  for (int i = 0; i < kVerdictRuleCount; ++i)
    if (verdict & (1u << i)) names += (names.empty() ? "" : ", ") + std::string(verdict_rule_name(1u << i));
  return names.empty() ? "none" : names;
}

// (test file, scenario)
class EveryFault : public ::testing::TestWithParam<std::tuple<int, int>> {};

TEST_P(EveryFault, IsDetectedReactedToAndLatched) {
  const FaultScenario& scenario = kFaultScenarios[std::get<1>(GetParam())];
  HostSetup setup = shared_setup(std::get<0>(GetParam()));  // own copy: the scenario may touch the ground motion
  setup.scenario.ground_acceleration = setup.ground.data();
  const rths::CommandLimits& limits = setup.scenario.rig.limits;
  Bench bench(setup.scenario.rig);
  const ScenarioResult r =
      run_fault_scenario(setup.scenario, scenario, *bench.tick, bench.emulated_rig, bench.board);
  ASSERT_EQ(r.status, Status::ok);
  ASSERT_TRUE(r.detected) << scenario.name << ": not detected";
  std::printf("[safety] %-13s %-32s cause %-26s latency %3u ticks (bound %3u), reaction %-14s safe state after %3u ticks "
              "(bound %3u), largest step %.4g, peak |x| %.4f, peak |f| %.1f\n",
              kThesisControllerNames[std::get<0>(GetParam())], scenario.name, cause_name(scenario.expected), r.latency, scenario.detect_within,
              action_name(r.reaction), r.safe_state_after, r.safe_state_bound, r.invariants.largest_step,
              r.peak_true_displacement, r.peak_true_force);
  // What still holds at the reset after the fault was removed may be the numerical
  // substructure's state (the thesis structure's numerical part is very soft, Kn = 0.01 Ke, and a
  // false force reading drives it far away): then the reset is refused, which the verdict allows.
  const std::uint32_t persisting = r.active_at_reset & r.latched_at_reset;
  if (scenario.clears && persisting != 0)
    std::printf("[safety] %-32s reset refused after clearing: the substructure has diverged meanwhile\n",
                scenario.name);
  // The rules of a scenario are scenario_verdict's (the same the target image judges by).
  const std::uint32_t verdict =
      scenario_verdict(scenario, r, limits, kThesisActuatorHalfStroke, kThesisActuatorForceCapacity);
  EXPECT_EQ(verdict, 0u) << scenario.name << ": failed " << failed_rules(verdict) << "; first cause "
                         << cause_name(r.first_cause) << ", state at detection " << state_name(r.state_at_detection)
                         << ", latency " << r.latency << " (bound " << scenario.detect_within << "), safe state after "
                         << r.safe_state_after << " (bound " << r.safe_state_bound << "), active " << std::hex
                         << r.active_at_reset << ", latched " << r.latched_at_reset << std::dec << ", invariant violations "
                         << r.invariants.violations;
  // Beyond the verdict: the largest command step within the rate limit (to round-off) and the
  // true displacement within 0.2 in of the soft stroke limit.
  EXPECT_LE(r.invariants.largest_step, limits.max_command_step * (1 + 1e-12));
  EXPECT_LT(r.peak_true_displacement, limits.max_displacement + 0.2);
  // Every fault path writes the supervisor's command rounded; with the DAC noise-shaped
  // (thesis-mode-band-5hz.json's rig) the shaping did run before the fault, and not after it.
  EXPECT_EQ(r.fault_ticks_off_the_command, 0u) << scenario.name;
  if (setup.scenario.rig.dac_noise_shaping)
    EXPECT_GT(r.running_ticks_shaped, 0u) << scenario.name;
  else
    EXPECT_EQ(r.running_ticks_shaped, 0u) << scenario.name;
}

INSTANTIATE_TEST_SUITE_P(Safety, EveryFault,
                         ::testing::Combine(::testing::Range(0, kThesisTestFileCount),
                                            ::testing::Range(0, kFaultScenarioCount)),
                         [](const ::testing::TestParamInfo<std::tuple<int, int>>& info) {
                           return scenario_case_name(std::get<0>(info.param), std::get<1>(info.param));
                         });

// The limits must not get in the way of a good test: the thesis's worst case (the whole record,
// plus free vibration) runs to the end with no trip and no warning.
class NominalTest : public ::testing::TestWithParam<int> {};

TEST_P(NominalTest, RunsWithoutTripOrWarning) {
  HostSetup setup = shared_setup(GetParam());
  setup.scenario.ground_acceleration = setup.ground.data();
  Bench bench(setup.scenario.rig);
  ControlTick<FaultBoard>& tick = *bench.tick;
  ASSERT_EQ(bench.start(setup.scenario), Status::ok);
  InvariantChecker invariants;
  invariants.configure(setup.scenario.rig.limits.max_command, setup.scenario.rig.limits.max_command_step, 0x7fffffff);
  const std::uint32_t ticks = setup.test.ticks + 2 * kThesisTickRateHz;
  for (std::uint32_t k = 0; k < ticks; ++k) {
    tick.run_once();
    bench.emulated_rig.advance();
    invariants.observe(bench.board.last_record, false, CommandResult::none);
  }
  EXPECT_EQ(tick.safety().state(), SafetyState::running) << cause_name(tick.safety().cause());
  EXPECT_EQ(tick.safety().latched_causes(), 0u);
  EXPECT_EQ(invariants.violations, 0u);
  std::printf("[safety] %s nominal run: %u ticks, peak command %.4f in, largest step %.5f in\n",
              kThesisControllerNames[GetParam()], ticks, invariants.largest_command, invariants.largest_step);
}

INSTANTIATE_TEST_SUITE_P(Safety, NominalTest, ::testing::Range(0, kThesisTestFileCount), controller_name);

// The tick at which the nominal run's command magnitude peaks, within the first `ticks`.
std::uint32_t tick_of_peak_command(const HostSetup& setup, std::uint32_t ticks) {
  Bench bench(setup.scenario.rig);
  ControlTick<FaultBoard>& tick = *bench.tick;
  EXPECT_EQ(bench.emulated_rig.configure(setup.scenario.emulated), Status::ok);
  EXPECT_EQ(tick.configure(setup.scenario.rig, setup.scenario.structure, setup.scenario.coefficients), Status::ok);
  EXPECT_EQ(tick.ground_motion().load(setup.scenario.ground_acceleration, setup.scenario.ground_samples), Status::ok);
  std::uint32_t peak_tick = 0;
  double peak = 0;
  for (std::uint32_t k = 0; k < ticks; ++k) {
    tick.run_once();
    bench.emulated_rig.advance();
    const double magnitude = std::abs(double(bench.board.last_record.command));
    if (magnitude > peak) {
      peak = magnitude;
      peak_tick = k;
    }
  }
  return peak_tick;
}

// Every configurable reaction, on one cause (the stroke soft limit, injected as an LVDT offset).
class EveryReaction : public ::testing::TestWithParam<std::tuple<int, LimitAction>> {};

TEST_P(EveryReaction, DoesWhatItSays) {
  const LimitAction action = std::get<1>(GetParam());
  HostSetup setup = shared_setup(std::get<0>(GetParam()));
  setup.scenario.ground_acceleration = setup.ground.data();
  rths::CommandLimits& limits = setup.scenario.rig.limits;
  limits.action[static_cast<int>(TripCause::stroke_limit)] = action;
  // The offset also trips the tracking error after its 32 ticks; switch that off here so that
  // the reaction seen is the stroke limit's alone.
  limits.max_tracking_error = 0;
  limits.max_command_deviation = 0;  // the same cause, seen through the command
  // The reading jumps by 1.9 in: the velocity and noise checks would trip on the jump itself.
  limits.max_velocity = 0;
  limits.max_displacement_noise = 0;
  Bench bench(setup.scenario.rig);
  const FaultScenario scenario{"stroke", Injection::displacement_offset, TripCause::stroke_limit, 0, true};
  // Inject where the command is largest in the first 10 s, so that the ramp has a way to go.
  ScenarioTiming timing;
  timing.warmup_ticks = tick_of_peak_command(setup, 10 * kThesisTickRateHz);
  const ScenarioResult r =
      run_fault_scenario(setup.scenario, scenario, *bench.tick, bench.emulated_rig, bench.board, timing);
  std::printf("[safety] %s reaction %-14s injected at tick %u: safe state after %u ticks (bound %u)\n",
              kThesisControllerNames[std::get<0>(GetParam())], action_name(action), timing.warmup_ticks, r.safe_state_after, r.safe_state_bound);
  ASSERT_EQ(r.status, Status::ok);
  ASSERT_TRUE(r.detected);
  EXPECT_EQ(r.latency, 0u);
  EXPECT_EQ(r.invariants.violations, 0u);
  if (action == LimitAction::indicate) {
    EXPECT_EQ(r.state_at_detection, SafetyState::running);
    EXPECT_EQ(r.reset_while_active, CommandResult::refused_cause_active);
    if (has_displacement_feedback(setup.scenario.coefficients)) {
      // Only a warning, and the controller closes its loop on the false reading: the actuator
      // really moves by the 1.9 in offset. The force soft limit must then stop it (ramp to
      // safe) before the actuator's capacity.
      std::printf("[safety] reaction indicate with displacement feedback: force limit latched %d, peak true |f| %.0f lb\n",
                  int((r.latched_at_reset & cause_bit(TripCause::force_limit)) != 0), r.peak_true_force);
      EXPECT_EQ(r.first_cause, TripCause::none);  // not tripped at detection: only the warning
      EXPECT_NE(r.latched_at_reset & cause_bit(TripCause::force_limit), 0u);
      EXPECT_NE(r.state_after_reset, SafetyState::running);
      EXPECT_LT(r.peak_true_force, kThesisActuatorForceCapacity);
      EXPECT_LT(r.peak_true_displacement, kThesisActuatorHalfStroke);
    } else {
      EXPECT_EQ(r.reset_after_clear, CommandResult::accepted);
      EXPECT_EQ(r.state_after_reset, SafetyState::running);
    }
    return;
  }
  EXPECT_EQ(r.state_at_detection, SafetyState::tripped);
  EXPECT_EQ(r.reaction, action);
  EXPECT_EQ(r.program_hold_at_detection, action >= LimitAction::interlock);
  EXPECT_EQ(r.hydraulics_off_at_detection, action == LimitAction::hydraulics_off);
  EXPECT_TRUE(r.safe_state_reached);
  EXPECT_LE(r.safe_state_after, r.safe_state_bound);
  if (action == LimitAction::ramp_to_safe) {
    EXPECT_GE(r.safe_state_bound, 10u);  // there was a way to go: >= 0.02 in at 0.002 in per tick
  }
  EXPECT_TRUE(r.latch_held);
  // Held away from zero for 0.6 s, the soft numerical substructure (Kn = 0.01 Ke) is pushed by
  // the specimen's constant force beyond the divergence bound; then only that may persist.
  const std::uint32_t persisting = r.active_at_reset & r.latched_at_reset;
  EXPECT_EQ(persisting & ~(cause_bit(TripCause::divergence) | cause_bit(TripCause::non_finite)), 0u);
  EXPECT_EQ(r.reset_after_clear, persisting == 0 ? CommandResult::accepted : CommandResult::refused_cause_active);
  if (persisting == 0) {
    EXPECT_TRUE(r.state_after_resume == SafetyState::running || r.state_after_resume == SafetyState::tripped);
  }
  std::printf("[safety] reaction %-14s reset after clearing: %s\n", action_name(action),
              command_result_name(r.reset_after_clear));
}

INSTANTIATE_TEST_SUITE_P(Safety, EveryReaction,
                         ::testing::Combine(::testing::Range(0, kThesisTestFileCount),
                                            ::testing::Values(LimitAction::indicate, LimitAction::hold,
                                                              LimitAction::ramp_to_safe, LimitAction::interlock,
                                                              LimitAction::hydraulics_off)),
                         [](const ::testing::TestParamInfo<std::tuple<int, LimitAction>>& info) {
                           return std::string(kThesisControllerNames[std::get<0>(info.param)]) + "_" +
                                  action_name(std::get<1>(info.param));
                         });

// The command limits themselves ("indicate" by default: the command is clamped and rate
// limited, a warning latches, the test goes on).
class CommandLimiting : public ::testing::TestWithParam<int> {};

TEST_P(CommandLimiting, MagnitudeIsClampedAndIndicated) {
  HostSetup setup = shared_setup(GetParam());
  setup.scenario.ground_acceleration = setup.ground.data();
  // The nominal run's command peaks at about 0.035 in (rths run). An RTHS whose actuator cannot
  // follow drives its numerical part away (the substructure is soft) and then trips on
  // tracking error and divergence; here only the clamp and its warning are looked at.
  setup.scenario.rig.limits.max_command = 0.017;
  setup.scenario.rig.limits.max_tracking_error = 0;
  setup.scenario.rig.limits.max_command_deviation = 0;
  setup.scenario.rig.limits.max_desired_displacement = 0;
  // ... and the command oscillating at the rate limit, the other form of divergence
  // (rate_limit_oscillation.hpp), is only indicated.
  setup.scenario.rig.limits.action[static_cast<int>(TripCause::divergence)] = LimitAction::indicate;
  Bench bench(setup.scenario.rig);
  ControlTick<FaultBoard>& tick = *bench.tick;
  ASSERT_EQ(bench.start(setup.scenario), Status::ok);
  InvariantChecker invariants;
  invariants.configure(setup.scenario.rig.limits.max_command, setup.scenario.rig.limits.max_command_step, 0x7fffffff);
  double peak = 0;
  for (int k = 0; k < 4096; ++k) {
    tick.run_once();
    bench.emulated_rig.advance();
    invariants.observe(bench.board.last_record, false, CommandResult::none);
    peak = std::max(peak, std::abs(double(bench.board.last_record.command)));
  }
  EXPECT_EQ(invariants.violations, 0u);
  EXPECT_DOUBLE_EQ(peak, 0.017);  // the limit was reached and never passed
  EXPECT_EQ(tick.safety().state(), SafetyState::running) << cause_name(tick.safety().cause());
  EXPECT_TRUE(tick.safety().latched(TripCause::command_magnitude));
}

TEST_P(CommandLimiting, RateIsLimitedAndIndicated) {
  HostSetup setup = shared_setup(GetParam());
  setup.scenario.ground_acceleration = setup.ground.data();
  // 0.0004 in per tick = 0.41 in/s, below the test's peak rate (~1 in/s). A feedback
  // controller's command also carries the LVDT noise it amplifies (H-infinity: per-tick steps
  // of 0.001 in RMS, up to 0.0043 in in the nominal run); a limit that far below clips the
  // noise and destabilises the loop (the force limit trips), so for it the limit sits at 70% of
  // its largest nominal step: still reached, not destabilising.
  const double step = has_displacement_feedback(setup.scenario.coefficients) ? 0.003 : 0.0004;
  setup.scenario.rig.limits.max_command_step = step;
  setup.scenario.rig.limits.safe_ramp_step = 0;
  setup.scenario.rig.limits.max_tracking_error = 0;  // as above: only the limiter is looked at
  setup.scenario.rig.limits.max_command_deviation = 0;
  setup.scenario.rig.limits.max_desired_displacement = 0;
  // A limit below the test's own rate clips the feed-forward's command on both swings: the
  // command oscillates at the rate limit, which the supervisor would end as divergence.
  setup.scenario.rig.limits.action[static_cast<int>(TripCause::divergence)] = LimitAction::indicate;
  Bench bench(setup.scenario.rig);
  ControlTick<FaultBoard>& tick = *bench.tick;
  ASSERT_EQ(bench.start(setup.scenario), Status::ok);
  InvariantChecker invariants;
  invariants.configure(setup.scenario.rig.limits.max_command, step, 0x7fffffff);
  for (int k = 0; k < 4096; ++k) {
    tick.run_once();
    bench.emulated_rig.advance();
    invariants.observe(bench.board.last_record, false, CommandResult::none);
  }
  EXPECT_EQ(invariants.violations, 0u);
  EXPECT_NEAR(invariants.largest_step, step, 1e-12);  // the limit was reached
  EXPECT_EQ(tick.safety().state(), SafetyState::running) << cause_name(tick.safety().cause());
  EXPECT_TRUE(tick.safety().latched(TripCause::command_rate));
}

// running -> hold -> running on the full tick: no step beyond the rate limit, and the
// transfer really needed the limiter (the controller's command had moved away meanwhile).
class BumplessTransfer : public ::testing::TestWithParam<int> {};

TEST_P(BumplessTransfer, HoldThenResumeOnTheRig) {
  HostSetup setup = shared_setup(GetParam());
  setup.scenario.ground_acceleration = setup.ground.data();
  setup.scenario.rig.limits.max_tracking_error = 0;  // the hold itself makes a tracking error
  setup.scenario.rig.limits.max_command_deviation = 0;  // and the resumed request a deviation
  // A tight rate limit (2 in/s), so that the controller's command after 0.3 s of hold is
  // certainly more than one step away from the held command.
  // (H-infinity: 0.004 in/tick, for the reason given in RateIsLimitedAndIndicated.)
  const double rate = has_displacement_feedback(setup.scenario.coefficients) ? 0.004 : 0.002;
  setup.scenario.rig.limits.max_command_step = rate;
  setup.scenario.rig.limits.safe_ramp_step = 0;
  Bench bench(setup.scenario.rig);
  ControlTick<FaultBoard>& tick = *bench.tick;
  ASSERT_EQ(bench.start(setup.scenario), Status::ok);
  InvariantChecker invariants;
  invariants.configure(setup.scenario.rig.limits.max_command, rate, 0x7fffffff);
  const auto run = [&](int ticks, SafetyCommand first) {
    for (int k = 0; k < ticks; ++k) {
      if (k == 0 && first != SafetyCommand::none) tick.request_safety(first);
      tick.run_once();
      bench.emulated_rig.advance();
      invariants.observe(bench.board.last_record, false, CommandResult::none);
    }
  };
  run(2200, SafetyCommand::none);
  run(300, SafetyCommand::hold);
  EXPECT_EQ(tick.safety().state(), SafetyState::hold);
  const double held = double(bench.board.last_record.command);
  const double desired_at_resume = double(bench.board.last_record.desired_displacement);
  run(1, SafetyCommand::start);
  EXPECT_EQ(tick.safety().state(), SafetyState::running);
  run(1000, SafetyCommand::none);
  EXPECT_EQ(invariants.violations, 0u);
  EXPECT_LE(invariants.largest_step, rate * (1 + 1e-12));
  EXPECT_GT(std::abs(desired_at_resume - held), 2 * rate);  // a plain switch would have stepped
  std::printf("[safety] %s hold -> running: held %.5f, desired at resume %.5f, largest step %.5f (limit %.3f)\n",
              kThesisControllerNames[GetParam()], held, desired_at_resume, invariants.largest_step, rate);
}

INSTANTIATE_TEST_SUITE_P(Safety, CommandLimiting, ::testing::Range(0, kThesisTestFileCount), controller_name);
INSTANTIATE_TEST_SUITE_P(Safety, BumplessTransfer, ::testing::Range(0, kThesisTestFileCount), controller_name);

}  // namespace
}  // namespace rths::safety_test

namespace rths::safety_test {
namespace {

// The portable verdict flags each broken promise (so that a target run judged by it can fail).
TEST(ScenarioVerdict, FlagsEachBrokenRule) {
  HostSetup setup = shared_setup(0);
  setup.scenario.ground_acceleration = setup.ground.data();
  Bench bench(setup.scenario.rig);
  const FaultScenario& scenario = kFaultScenarios[0];
  const ScenarioResult good = run_fault_scenario(setup.scenario, scenario, *bench.tick, bench.emulated_rig, bench.board);
  const rths::CommandLimits& limits = setup.scenario.rig.limits;
  ASSERT_EQ(scenario_verdict(scenario, good, limits, kThesisActuatorHalfStroke, kThesisActuatorForceCapacity), 0u);
  ScenarioResult bad = good;
  bad.latency = scenario.detect_within + 1;
  EXPECT_EQ(scenario_verdict(scenario, bad, limits, kThesisActuatorHalfStroke, kThesisActuatorForceCapacity), std::uint32_t(kTooLate));
  bad = good;
  bad.latch_held = false;
  EXPECT_EQ(scenario_verdict(scenario, bad, limits, kThesisActuatorHalfStroke, kThesisActuatorForceCapacity), std::uint32_t(kLatchNotHeld));
  bad = good;
  bad.reset_while_active = CommandResult::accepted;
  EXPECT_EQ(scenario_verdict(scenario, bad, limits, kThesisActuatorHalfStroke, kThesisActuatorForceCapacity), std::uint32_t(kResetAcceptedWhileActive));
  bad = good;
  bad.hydraulics_off_at_detection = false;
  EXPECT_EQ(scenario_verdict(scenario, bad, limits, kThesisActuatorHalfStroke, kThesisActuatorForceCapacity), std::uint32_t(kInterlockOutputsWrong));
  bad = good;
  bad.invariants.violations = 1;
  EXPECT_EQ(scenario_verdict(scenario, bad, limits, kThesisActuatorHalfStroke, kThesisActuatorForceCapacity), std::uint32_t(kInvariantViolated));
  bad = good;
  bad.peak_true_force = 2300.0;
  EXPECT_EQ(scenario_verdict(scenario, bad, limits, kThesisActuatorHalfStroke, kThesisActuatorForceCapacity), std::uint32_t(kActuatorPastItsLimits));
  bad = good;
  bad.detected = false;
  EXPECT_EQ(scenario_verdict(scenario, bad, limits, kThesisActuatorHalfStroke, kThesisActuatorForceCapacity), std::uint32_t(kNotDetected));
}

}  // namespace
}  // namespace rths::safety_test
