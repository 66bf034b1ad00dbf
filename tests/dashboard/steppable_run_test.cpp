#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "host-tools/config/test_file.hpp"
#include "host-tools/run/rths_test_run.hpp"

// The dashboard steps the same run as `rths run`: in pieces it must give the same history, and
// the operator's controls act through the safety supervisor as its state machine says.
namespace {

using rths::SafetyCommand;
using rths::SafetyState;
using rths::TripCause;
using rths::host::SteppableTestRun;
using rths::host::TestSetup;

TestSetup thesis_test(std::uint32_t ticks) {
  TestSetup setup = rths::host::read_test_file(std::string(RTHS_SOURCE_DIR) + "/examples/tests/thesis-worst-case-5hz.json");
  setup.ticks = ticks;
  return setup;
}

}  // namespace

TEST(SteppableRun, InPiecesGivesTheHistoryOfOnePieceBitForBit) {
  const TestSetup setup = thesis_test(5 * 1024);
  const rths::host::TestOutcome whole = rths::host::run_test(setup);
  SteppableTestRun run(setup);
  // Pieces of uneven, prime lengths, as a paced dashboard makes them.
  for (std::uint32_t piece = 1; !run.finished(); piece = piece * 7 % 1021 + 1) run.step(piece);
  EXPECT_EQ(run.ticks_run(), setup.ticks);
  const rths::host::TestOutcome stepped = run.finish();
  ASSERT_EQ(stepped.emulation.history.size(), whole.emulation.history.size());
  EXPECT_EQ(stepped.emulation.summary.checksum, whole.emulation.summary.checksum);
  EXPECT_EQ(stepped.metrics.normalised_rms_rths_error, whole.metrics.normalised_rms_rths_error);
  EXPECT_EQ(stepped.verdict.stable, whole.verdict.stable);
}

TEST(SteppableRun, StepStopsAtTheEndAndReportsWhatRan) {
  const TestSetup setup = thesis_test(1000);
  SteppableTestRun run(setup);
  EXPECT_EQ(run.step(600), 600u);
  EXPECT_EQ(run.step(600), 400u);
  EXPECT_TRUE(run.finished());
  EXPECT_EQ(run.step(600), 0u);
  EXPECT_EQ(run.history().size(), 1000u);
}

TEST(SteppableRun, EmergencyStopTripsInTheNextTickAndHoldsTheCommand) {
  const TestSetup setup = thesis_test(8 * 1024);
  SteppableTestRun run(setup);
  run.step(3 * 1024);  // into El Centro's strong motion: the command is moving
  ASSERT_EQ(run.safety().state(), SafetyState::running);
  const std::size_t pressed_at = run.ticks_run();
  run.set_emergency_stop(true);
  run.step(1);
  EXPECT_EQ(run.safety().state(), SafetyState::tripped);
  EXPECT_EQ(run.safety().cause(), TripCause::emergency_stop);
  // The rig's action for the E-stop (examples/rigs/thesis-rig.json): hydraulics_off, which
  // holds the command where it was and asks for program hold and hydraulics off.
  EXPECT_TRUE(run.interlock_outputs().hydraulics_off);
  EXPECT_TRUE(run.interlock_outputs().program_hold);
  run.step(500);
  const auto& history = run.history();
  const double before = double(history[pressed_at - 1].command);
  EXPECT_NE(before, double(history[pressed_at - 100].command));  // it was moving
  for (std::size_t k = pressed_at; k < history.size(); ++k) {
    ASSERT_EQ(double(history[k].command), before) << "tick " << k;
    ASSERT_EQ(history[k].safety_state, SafetyState::tripped) << "tick " << k;
  }
}

TEST(SteppableRun, ResetIsRefusedWhileTheEmergencyStopIsOpenAndTheRunEndsTwoSecondsAfterTheTrip) {
  const TestSetup setup = thesis_test(30 * 1024);
  SteppableTestRun run(setup);
  run.step(100);  // before the strong motion: the substructure stays inside its bound when held
  run.set_emergency_stop(true);
  run.step(10);
  run.request_safety(SafetyCommand::reset);
  run.step(1);
  EXPECT_EQ(run.safety().last_command_result(), rths::CommandResult::refused_cause_active);
  EXPECT_EQ(run.safety().state(), SafetyState::tripped);
  const std::uint32_t trip_tick = 100;
  while (!run.finished()) run.step(1024);
  EXPECT_EQ(run.ticks_run(), trip_tick + 2 * 1024 + 1);
}

// An E-stop in El Centro's strong motion: with the command held, the thesis structure's
// numerical part (1 % of the stiffness) drifts against the held specimen's force past 20x the
// reference peak within half a second. The run still ends 2 s after the trip, as the docs say,
// with the command held for all of it; it used to be cut short by the divergence abort (at tick
// 4740, 439 ticks after a trip at 4301: the dashboard's browser test saw too few held ticks).
TEST(SteppableRun, AnEmergencyStopInStrongMotionKeepsTheTwoSecondsAfterTheTrip) {
  const TestSetup setup = thesis_test(120 * 1024);
  SteppableTestRun run(setup);
  const std::uint32_t pressed_at = 4301;
  run.step(pressed_at);
  run.set_emergency_stop(true);
  while (!run.finished()) run.step(64);
  const auto& history = run.history();
  ASSERT_EQ(history[pressed_at].safety_state, SafetyState::tripped);
  ASSERT_NE(history[pressed_at - 1].safety_state, SafetyState::tripped);
  EXPECT_EQ(run.ticks_run(), pressed_at + 2 * 1024 + 1);
  const double held = double(history[pressed_at - 1].command);
  for (std::size_t k = pressed_at; k < history.size(); ++k) ASSERT_EQ(double(history[k].command), held) << "tick " << k;
  // The drift the abort would have stopped on is there: far beyond 20x the reference peak.
  double reference_peak = 0, drift_peak = 0;
  for (double x : run.reference()) reference_peak = std::max(reference_peak, std::fabs(x));  // as the abort's bound
  for (std::size_t k = 0; k < history.size(); ++k) drift_peak = std::max(drift_peak, std::fabs(run.rths_displacement(k)));
  EXPECT_GT(drift_peak, 20 * reference_peak);
  const rths::host::TestOutcome outcome = run.finish();
  EXPECT_FALSE(outcome.emulation.aborted);
  EXPECT_FALSE(outcome.verdict.stable);
  // The verdict names the cause and the tick it latched at: 4301 / 1024 Hz = 4.200 s.
  EXPECT_EQ(outcome.verdict.reason, "the safety supervisor tripped (emergency_stop at t = 4.200 s)");
  EXPECT_EQ(outcome.emulation.trip_cause, rths::TripCause::emergency_stop);
}

TEST(SteppableRun, HoldHoldsTheCommandAndStartResumesRunning) {
  const TestSetup setup = thesis_test(6 * 1024);
  SteppableTestRun run(setup);
  run.step(2 * 1024);
  run.request_safety(SafetyCommand::hold);
  run.step(1);
  EXPECT_EQ(run.safety().state(), SafetyState::hold);
  EXPECT_EQ(run.safety().last_command_result(), rths::CommandResult::accepted);
  const double held = double(run.history().back().command);
  run.step(20);
  EXPECT_EQ(double(run.history().back().command), held);
  run.request_safety(SafetyCommand::start);
  run.step(1);
  EXPECT_EQ(run.safety().state(), SafetyState::running);
}
