// The supervisor alone: its states and transitions, the refusal rules, the reactions and the
// command path's guarantees, with hand-made inputs whose expected outputs follow from the
// safety concept's rules (docs/safety-concept.md).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "firmware/safety/safety_supervisor.hpp"
#include "firmware/tick/rig_configuration.hpp"  // kThesisTickRateHz

namespace rths {
namespace {

CommandLimits test_limits() {
  CommandLimits limits{};
  limits.max_command = 1.0;
  limits.max_command_step = 0.01;
  limits.max_displacement = 1.5;
  limits.max_force = 1000.0;
  limits.safe_ramp_step = 0.004;
  limits.start_on_configure = false;
  return limits;
}

SafetyInputs quiet_inputs(double requested = 0.0) {
  SafetyInputs in{};
  in.requested_command = real(requested);
  in.adc.displacement_counts = 0;
  in.adc.force_counts = 0;
  return in;
}

real tick(SafetySupervisor& s, const SafetyInputs& in, SafetyCommand command = SafetyCommand::none) {
  if (command != SafetyCommand::none) s.request(command);
  bool altered = false;
  return s.supervise(in, altered);
}

TEST(SafetyStateMachine, BootsIntoSafeAndNeedsArmThenStart) {
  SafetySupervisor s;
  EXPECT_EQ(s.state(), SafetyState::boot);
  EXPECT_TRUE(s.outputs().program_hold);
  s.configure(test_limits(), kThesisTickRateHz);
  EXPECT_EQ(s.state(), SafetyState::safe);
  EXPECT_TRUE(s.outputs().program_hold);
  // The controller's request is ignored until running.
  EXPECT_EQ(tick(s, quiet_inputs(0.5)), real(0));
  tick(s, quiet_inputs(0.5), SafetyCommand::start);
  EXPECT_EQ(s.last_command_result(), CommandResult::refused_wrong_state);
  EXPECT_EQ(s.state(), SafetyState::safe);
  tick(s, quiet_inputs(0.5), SafetyCommand::arm);
  EXPECT_EQ(s.state(), SafetyState::armed);
  EXPECT_FALSE(s.outputs().program_hold);
  const real moved = tick(s, quiet_inputs(0.5), SafetyCommand::start);
  EXPECT_EQ(s.state(), SafetyState::running);
  EXPECT_DOUBLE_EQ(moved, 0.01);  // rate-limited from 0 toward 0.5
}

TEST(SafetyStateMachine, StartOnConfigureGoesStraightToRunning) {
  SafetySupervisor s;
  CommandLimits limits = test_limits();
  limits.start_on_configure = true;
  s.configure(limits, kThesisTickRateHz);
  EXPECT_EQ(s.state(), SafetyState::running);
  EXPECT_FALSE(s.outputs().program_hold);
}

TEST(SafetyStateMachine, ArmIsRefusedWhileACauseIsPresent) {
  SafetySupervisor s;
  s.configure(test_limits(), kThesisTickRateHz);
  SafetyInputs in = quiet_inputs();
  in.interlocks.emergency_stop = true;
  tick(s, in);  // E-stop in safe: latches and trips
  EXPECT_EQ(s.state(), SafetyState::tripped);
  tick(s, in, SafetyCommand::arm);
  EXPECT_EQ(s.last_command_result(), CommandResult::refused_wrong_state);
  tick(s, in, SafetyCommand::reset);
  EXPECT_EQ(s.last_command_result(), CommandResult::refused_cause_active);
  EXPECT_EQ(s.state(), SafetyState::tripped);
  in.interlocks.emergency_stop = false;
  tick(s, in, SafetyCommand::reset);
  EXPECT_EQ(s.last_command_result(), CommandResult::accepted);
  EXPECT_EQ(s.state(), SafetyState::safe);
  tick(s, in, SafetyCommand::arm);
  EXPECT_EQ(s.state(), SafetyState::armed);
}

TEST(SafetyStateMachine, TripLatchesUntilAnAcceptedReset) {
  SafetySupervisor s;
  CommandLimits limits = test_limits();
  limits.start_on_configure = true;
  s.configure(limits, kThesisTickRateHz);
  SafetyInputs in = quiet_inputs(0.3);
  for (int k = 0; k < 50; ++k) tick(s, in);
  EXPECT_DOUBLE_EQ(s.last_command(), 0.3);
  in.interlocks.sc6000_limit = true;
  const real held = tick(s, in);
  EXPECT_EQ(s.state(), SafetyState::tripped);
  EXPECT_EQ(s.cause(), TripCause::sc6000_limit);
  EXPECT_DOUBLE_EQ(held, 0.3);  // interlock reaction: the command stays
  EXPECT_TRUE(s.outputs().program_hold);
  EXPECT_FALSE(s.outputs().hydraulics_off);
  in.interlocks.sc6000_limit = false;
  // Cause gone, but the trip stays latched, whatever the controller asks and whatever
  // command other than reset arrives.
  for (SafetyCommand c : {SafetyCommand::none, SafetyCommand::arm, SafetyCommand::start, SafetyCommand::hold}) {
    in.requested_command = real(-0.9);
    EXPECT_DOUBLE_EQ(tick(s, in, c), 0.3);
    EXPECT_EQ(s.state(), SafetyState::tripped);
  }
  tick(s, in, SafetyCommand::reset);
  EXPECT_EQ(s.state(), SafetyState::safe);
  EXPECT_EQ(s.cause(), TripCause::none);
}

TEST(SafetyStateMachine, HoldAndResumeAreBumpless) {
  SafetySupervisor s;
  CommandLimits limits = test_limits();
  limits.start_on_configure = true;
  s.configure(limits, kThesisTickRateHz);
  for (int k = 0; k < 20; ++k) tick(s, quiet_inputs(0.1));
  tick(s, quiet_inputs(0.1), SafetyCommand::hold);
  EXPECT_EQ(s.state(), SafetyState::hold);
  // The controller's wish moves away while holding; the command does not.
  for (int k = 0; k < 20; ++k) EXPECT_DOUBLE_EQ(tick(s, quiet_inputs(0.8)), 0.1);
  real previous = tick(s, quiet_inputs(0.8), SafetyCommand::start);
  EXPECT_EQ(s.state(), SafetyState::running);
  EXPECT_DOUBLE_EQ(previous, 0.11);
  // Rate-limited transfer to the new request: 0.7 in at 0.01 per tick = 70 ticks.
  int ticks = 1;
  while (s.last_command() < real(0.8) && ticks < 1000) {
    const real c = tick(s, quiet_inputs(0.8));
    EXPECT_LE(std::abs(double(c - previous)), 0.01 + 1e-15);
    previous = c;
    ++ticks;
  }
  EXPECT_EQ(ticks, 70);
}

TEST(SafetyStateMachine, RampToSafeMovesAtTheRampRate) {
  SafetySupervisor s;
  CommandLimits limits = test_limits();
  limits.start_on_configure = true;
  limits.safe_position = -0.2;
  s.configure(limits, kThesisTickRateHz);
  for (int k = 0; k < 100; ++k) tick(s, quiet_inputs(0.6));
  ASSERT_DOUBLE_EQ(s.last_command(), 0.6);
  SafetyInputs in = quiet_inputs(0.6);
  in.measured_displacement = real(1.6);  // beyond the 1.5 soft stroke limit: ramp_to_safe
  real previous = s.last_command();
  int ticks = 0;
  do {
    const real c = tick(s, in);
    EXPECT_NEAR(double(previous - c), std::min(0.004, double(previous) + 0.2), 1e-12);
    previous = c;
    ++ticks;
  } while (previous != real(-0.2) && ticks < 1000);
  EXPECT_EQ(ticks, 200);  // 0.8 in / 0.004 in per tick
  EXPECT_EQ(s.state(), SafetyState::tripped);
  EXPECT_EQ(s.reaction(), LimitAction::ramp_to_safe);
  EXPECT_FALSE(s.outputs().program_hold);  // the SC6000 must follow the ramp
}

TEST(SafetyStateMachine, MostSevereReactionWins) {
  SafetySupervisor s;
  CommandLimits limits = test_limits();
  limits.start_on_configure = true;
  s.configure(limits, kThesisTickRateHz);
  for (int k = 0; k < 30; ++k) tick(s, quiet_inputs(0.3));
  SafetyInputs in = quiet_inputs(0.3);
  in.measured_displacement = real(1.6);
  tick(s, in);
  EXPECT_EQ(s.reaction(), LimitAction::ramp_to_safe);
  in.interlocks.emergency_stop = true;
  const real before = s.last_command();
  const real c = tick(s, in);
  EXPECT_EQ(s.reaction(), LimitAction::hydraulics_off);
  EXPECT_EQ(c, before);  // ramp stopped: the command holds
  EXPECT_TRUE(s.outputs().program_hold);
  EXPECT_TRUE(s.outputs().hydraulics_off);
  EXPECT_EQ(s.cause(), TripCause::stroke_limit);  // the first cause is kept
}

TEST(SafetyStateMachine, IndicateLatchesAWarningAndKeepsRunning) {
  SafetySupervisor s;
  CommandLimits limits = test_limits();
  limits.start_on_configure = true;
  s.configure(limits, kThesisTickRateHz);
  // Requests beyond max_command: clamped (command_magnitude is "indicate" by default).
  for (int k = 0; k < 200; ++k) EXPECT_LE(double(tick(s, quiet_inputs(5.0))), 1.0);
  EXPECT_DOUBLE_EQ(s.last_command(), 1.0);
  EXPECT_EQ(s.state(), SafetyState::running);
  EXPECT_TRUE(s.latched(TripCause::command_magnitude));
  tick(s, quiet_inputs(5.0), SafetyCommand::reset);
  EXPECT_EQ(s.last_command_result(), CommandResult::refused_cause_active);
  // Back inside the limit (and within one rate step of the last command, or command_rate,
  // also latched on the way up, would still be present).
  tick(s, quiet_inputs(0.995), SafetyCommand::reset);
  EXPECT_EQ(s.last_command_result(), CommandResult::accepted);
  EXPECT_FALSE(s.latched(TripCause::command_magnitude));
  EXPECT_EQ(s.state(), SafetyState::running);
}

TEST(SafetyStateMachine, NonFiniteRequestsNeverReachTheOutput) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  for (double bad : {nan, inf, -inf}) {
    SafetySupervisor s;
    CommandLimits limits = test_limits();
    limits.start_on_configure = true;
    s.configure(limits, kThesisTickRateHz);
    for (int k = 0; k < 10; ++k) tick(s, quiet_inputs(0.05));
    const real c = tick(s, quiet_inputs(bad));
    EXPECT_TRUE(std::isfinite(double(c)));
    EXPECT_DOUBLE_EQ(c, 0.05);
    EXPECT_EQ(s.state(), SafetyState::tripped);
    EXPECT_EQ(s.cause(), TripCause::non_finite);
    tick(s, quiet_inputs(bad), SafetyCommand::reset);
    EXPECT_EQ(s.last_command_result(), CommandResult::refused_cause_active);
  }
}

TEST(SafetyStateMachine, TrackingErrorNeedsNConsecutiveTicks) {
  SafetySupervisor s;
  CommandLimits limits = test_limits();
  limits.start_on_configure = true;
  limits.max_tracking_error = 0.05;
  limits.tracking_error_ticks = 10;
  s.configure(limits, kThesisTickRateHz);
  SafetyInputs in = quiet_inputs(0.0);
  in.desired_displacement = real(0.1);  // x_m stays 0: error 0.1 > 0.05
  tick(s, in);                          // first tick: no previous desired yet
  for (int k = 1; k < 10; ++k) {
    tick(s, in);
    ASSERT_EQ(s.state(), SafetyState::running) << k;
  }
  // An interruption restarts the count.
  in.measured_displacement = real(0.1);
  tick(s, in);
  in.measured_displacement = real(0);
  for (int k = 0; k < 9; ++k) tick(s, in);
  EXPECT_EQ(s.state(), SafetyState::running);
  tick(s, in);
  EXPECT_EQ(s.state(), SafetyState::tripped);
  EXPECT_EQ(s.cause(), TripCause::tracking_error);
}

TEST(SafetyStateMachine, VelocityFromTheDisplacementWindow) {
  SafetySupervisor s;
  CommandLimits limits = test_limits();
  limits.start_on_configure = true;
  limits.max_velocity = 10.0;  // in/s
  s.configure(limits, kThesisTickRateHz);
  SafetyInputs in = quiet_inputs();
  for (int k = 0; k < 20; ++k) tick(s, in);
  // 9 in/s for a while: below the limit.
  double x = 0;
  for (int k = 0; k < 30; ++k) {
    x += 9.0 / kThesisTickRateHz;
    in.measured_displacement = real(x);
    tick(s, in);
  }
  EXPECT_EQ(s.state(), SafetyState::running);
  // 11 in/s: above once the window has seen it (at most limits.velocity_window_ticks ticks).
  int ticks = 0;
  while (s.state() == SafetyState::running && ticks < 100) {
    x += 11.0 / kThesisTickRateHz;
    in.measured_displacement = real(x);
    tick(s, in);
    ++ticks;
  }
  EXPECT_EQ(s.cause(), TripCause::velocity_limit);
  EXPECT_LE(ticks, int(limits.velocity_window_ticks));
}

// Reconfiguring is a new test: it clears the latch, but a cause still present trips again on
// the first tick, before the command has moved, and the command continues from where it was.
TEST(SafetyStateMachine, ReconfigureDoesNotEscapeAPresentCause) {
  SafetySupervisor s;
  CommandLimits limits = test_limits();
  limits.start_on_configure = true;
  s.configure(limits, kThesisTickRateHz);
  for (int k = 0; k < 40; ++k) tick(s, quiet_inputs(0.3));
  SafetyInputs in = quiet_inputs(0.8);
  in.interlocks.emergency_stop = true;
  EXPECT_DOUBLE_EQ(tick(s, in), 0.3);
  ASSERT_EQ(s.state(), SafetyState::tripped);
  s.configure(limits, kThesisTickRateHz);
  EXPECT_EQ(s.state(), SafetyState::running);
  EXPECT_DOUBLE_EQ(tick(s, in), 0.3);  // no step, no move: tripped again at once
  EXPECT_EQ(s.state(), SafetyState::tripped);
  EXPECT_EQ(s.cause(), TripCause::emergency_stop);
}

TEST(SafetyStateMachine, ChecksRefuseBadLimits) {
  CommandLimits good = test_limits();
  EXPECT_EQ(SafetySupervisor::check(good), Status::ok);
  CommandLimits bad = good;
  bad.max_command_step = 0;
  EXPECT_EQ(SafetySupervisor::check(bad), Status::bad_limit);
  bad = good;
  bad.safe_ramp_step = 0.02;  // faster than the rate limit
  EXPECT_EQ(SafetySupervisor::check(bad), Status::bad_limit);
  bad = good;
  bad.safe_position = 2.0;  // outside +-max_command
  EXPECT_EQ(SafetySupervisor::check(bad), Status::bad_limit);
  bad = good;
  bad.action[static_cast<int>(TripCause::emergency_stop)] = LimitAction::hold;
  EXPECT_EQ(SafetySupervisor::check(bad), Status::bad_limit);
  bad = good;
  bad.max_force = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(SafetySupervisor::check(bad), Status::bad_limit);
}

// Stuck: the command's net excursion counts, not its path length. A feedback controller's
// command chatters around a noise-free, quantised reading; that moves no actuator.
TEST(SensorMonitor, StuckNeedsTheCommandToMoveAwayNotToChatter) {
  SensorMonitor chatter;
  chatter.configure(16, 16, real(0.002), real(0), 64);
  bool stuck = false;
  for (int k = 0; k < 200; ++k)  // +-0.0015 in every tick: path 0.6 in, excursion 0.0015 in
    stuck = stuck || chatter.update(1000, real(0.015), real((k % 2) ? 0.0015 : 0.0)).stuck;
  EXPECT_FALSE(stuck);
  SensorMonitor moving;
  moving.configure(16, 16, real(0.002), real(0), 64);
  int first = -1;
  for (int k = 0; k < 200 && first < 0; ++k)  // 0.0001 in per tick away: 0.002 in after 20 ticks
    if (moving.update(1000, real(0.015), real(0.0001 * k)).stuck) first = k;
  EXPECT_EQ(first, 20);  // excursion 0.002 reached at k = 20, unchanged for 20 >= 16 ticks
}

// Tracking error seen through the command: |x_c,req - x_d(k+1)| over the limit for the set
// ticks trips while running, and only while running.
TEST(SafetyStateMachine, CommandDeviationTripsTrackingErrorWhileRunning) {
  CommandLimits limits = test_limits();
  limits.max_command_deviation = 0.1;
  limits.tracking_error_ticks = 8;
  SafetySupervisor s;
  s.configure(limits, kThesisTickRateHz);
  tick(s, quiet_inputs(), SafetyCommand::arm);
  tick(s, quiet_inputs(), SafetyCommand::start);
  ASSERT_EQ(s.state(), SafetyState::running);
  SafetyInputs in = quiet_inputs(0.0);
  in.desired_displacement = real(0.15);  // the controller asks for 0 where the substructure wants 0.15
  for (int k = 0; k < 7; ++k) tick(s, in);
  EXPECT_EQ(s.state(), SafetyState::running);
  tick(s, in);
  EXPECT_EQ(s.state(), SafetyState::tripped);
  EXPECT_EQ(s.cause(), TripCause::tracking_error);
  // Tripped, the deviation no longer counts (the controller is not in charge); with the
  // measured displacement at the held command the cause is gone and a reset is accepted.
  tick(s, in, SafetyCommand::reset);
  EXPECT_EQ(s.last_command_result(), CommandResult::accepted);
  EXPECT_EQ(s.state(), SafetyState::safe);
}

// A reset is refused while a tripping cause is present that has not latched yet.
TEST(SafetyStateMachine, ResetRefusedWhileAnUnlatchedTrippingCauseAppears) {
  SafetySupervisor s;
  s.configure(test_limits(), kThesisTickRateHz);
  SafetyInputs in = quiet_inputs();
  in.interlocks.sc6000_limit = true;
  tick(s, in);
  ASSERT_EQ(s.state(), SafetyState::tripped);
  in.interlocks.sc6000_limit = false;
  in.interlocks.tick_overrun = true;  // a new cause on the very tick of the reset
  tick(s, in, SafetyCommand::reset);
  EXPECT_EQ(s.last_command_result(), CommandResult::refused_cause_active);
  EXPECT_EQ(s.state(), SafetyState::tripped);
  EXPECT_EQ(s.cause(), TripCause::sc6000_limit);  // the first cause is kept
  in.interlocks.tick_overrun = false;
  tick(s, in, SafetyCommand::reset);
  EXPECT_EQ(s.last_command_result(), CommandResult::accepted);
}

}  // namespace
}  // namespace rths
