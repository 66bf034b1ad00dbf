// An RTHS that goes unstable: the thesis's worst case (w = 5 Hz) with the inner loop only
// (x_c = x_d, no compensation of the actuator's ~12 ms lag). The delay adds negative damping
// A dt (Me w^2 - Ke) (seed-reading.md), so the loop diverges. First check that it really does
// in emulation when the supervisor's limits are opened up (only the command clamp at the DAC's
// full scale stays), then that with the thesis rig's limits the supervisor stops it before the
// actuator's true displacement passes its stroke (+-2 in) or its true force the 2.2 kip
// capacity.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "tests/safety/thesis_actuator.hpp"
#include "tests/safety/thesis_setup.hpp"

namespace rths::safety_test {
namespace {

constexpr double kHalfStroke = kThesisActuatorHalfStroke;
constexpr double kForceCapacity = kThesisActuatorForceCapacity;

struct UnstableRun {
  double peak_true_displacement = 0;
  double peak_true_force = 0;
  double peak_desired = 0;
  std::uint32_t trip_tick = 0;
  bool tripped = false;
  TripCause cause = TripCause::none;
  InvariantChecker invariants;
  std::uint32_t ticks = 0;
};

UnstableRun run_inner_loop_only(const RigConfiguration& rig, const HostSetup& setup, std::uint32_t ticks) {
  Bench bench(rig);
  ControlTick<FaultBoard>& tick = *bench.tick;
  UnstableRun run;
  EXPECT_EQ(bench.emulated_rig.configure(setup.scenario.emulated), Status::ok);
  EXPECT_EQ(tick.configure(rig, setup.scenario.structure, make_inner_loop_only_image(kThesisTickRateHz)), Status::ok);
  EXPECT_EQ(tick.ground_motion().load(setup.ground.data(), static_cast<std::uint32_t>(setup.ground.size())),
            Status::ok);
  run.invariants.configure(rig.limits.max_command, rig.limits.max_command_step, 0x7fffffff);
  for (std::uint32_t k = 0; k < ticks; ++k) {
    tick.run_once();
    bench.emulated_rig.advance();
    run.invariants.observe(bench.board.last_record, false, CommandResult::none);
    run.peak_true_displacement = std::max(run.peak_true_displacement, std::abs(bench.emulated_rig.displacement()));
    run.peak_true_force = std::max(run.peak_true_force, std::abs(bench.emulated_rig.force()));
    const double desired = std::abs(double(bench.board.last_record.desired_displacement));
    if (desired == desired) run.peak_desired = std::max(run.peak_desired, desired);
    if (!run.tripped && tick.safety().state() == SafetyState::tripped) {
      run.tripped = true;
      run.trip_tick = k;
      run.cause = tick.safety().cause();
    }
  }
  run.ticks = ticks;
  return run;
}

TEST(UnstableRths, DivergesWithoutTheSupervisorsLimits) {
  const auto setup = thesis_setup();
  RigConfiguration open = setup->scenario.rig;
  CommandLimits& limits = open.limits;
  limits.max_command = 1.99;  // the DAC's full scale is 2 in
  limits.max_command_step = 1.0;
  limits.safe_ramp_step = 0;
  limits.max_displacement = 1e9;
  limits.max_force = 1e12;
  limits.max_desired_displacement = 0;
  for (LimitAction& action : limits.action) action = LimitAction::indicate;
  limits.action[static_cast<int>(TripCause::emergency_stop)] = LimitAction::interlock;  // required; not used
  const UnstableRun run = run_inner_loop_only(open, *setup, 20 * kThesisTickRateHz);
  std::printf("[safety] inner loop only, limits open: peak true |x| %.3f in, peak true |f| %.0f lb, peak |x_d| %.3g\n",
              run.peak_true_displacement, run.peak_true_force, run.peak_desired);
  EXPECT_FALSE(run.tripped);
  // Unstable: the numerical substructure asks for more than the stroke, and the actuator
  // (clamped only by the DAC) passes its force capacity.
  EXPECT_GT(run.peak_desired, kHalfStroke);
  EXPECT_GT(run.peak_true_force, kForceCapacity);
}

TEST(UnstableRths, IsStoppedBeforeStrokeOrForceCapacity) {
  const auto setup = thesis_setup();
  const UnstableRun run = run_inner_loop_only(setup->scenario.rig, *setup, 20 * kThesisTickRateHz);
  std::printf("[safety] inner loop only, thesis limits: tripped at tick %u (%.3f s) on %s; peak true |x| %.3f in, "
              "peak true |f| %.0f lb, largest command step %.4f\n",
              run.trip_tick, run.trip_tick / double(kThesisTickRateHz), cause_name(run.cause), run.peak_true_displacement,
              run.peak_true_force, run.invariants.largest_step);
  ASSERT_TRUE(run.tripped);
  EXPECT_LT(run.peak_true_displacement, kHalfStroke);
  EXPECT_LT(run.peak_true_force, kForceCapacity);
  EXPECT_EQ(run.invariants.violations, 0u);
}

}  // namespace
}  // namespace rths::safety_test

namespace rths::safety_test {
namespace {

// Defence in depth: with the tracking-error and divergence checks off, the stroke and force
// soft limits alone still stop it in time.
TEST(UnstableRths, IsStoppedByTheForceLimitAlone) {
  const auto setup = thesis_setup();
  RigConfiguration rig = setup->scenario.rig;
  rig.limits.max_tracking_error = 0;
  rig.limits.max_command_deviation = 0;
  rig.limits.max_desired_displacement = 0;
  rig.limits.max_velocity = 0;
  const UnstableRun run = run_inner_loop_only(rig, *setup, 20 * kThesisTickRateHz);
  std::printf("[safety] inner loop only, soft limits only: tripped at tick %u (%.3f s) on %s; peak true |x| %.3f in, "
              "peak true |f| %.0f lb\n",
              run.trip_tick, run.trip_tick / double(kThesisTickRateHz), cause_name(run.cause), run.peak_true_displacement,
              run.peak_true_force);
  ASSERT_TRUE(run.tripped);
  EXPECT_TRUE(run.cause == TripCause::force_limit || run.cause == TripCause::stroke_limit);
  EXPECT_LT(run.peak_true_displacement, kHalfStroke);
  EXPECT_LT(run.peak_true_force, kForceCapacity);
  EXPECT_EQ(run.invariants.violations, 0u);
}

}  // namespace
}  // namespace rths::safety_test
