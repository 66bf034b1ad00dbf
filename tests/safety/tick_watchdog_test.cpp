// The board's tick watchdog (firmware/tick/tick_watchdog.hpp): its arithmetic on the two clocks
// the boards use (25 MHz counts with a fractional period, nanoseconds), and the host board's
// feed into the supervisor: an injected long tick and an injected timer stall trip the run
// with their own cause, and the DAC holds the last command from that tick on (the "hold"
// reaction of both causes), in lockstep virtual time and under real-time pacing.
#include "firmware/tick/tick_watchdog.hpp"

#include <gtest/gtest.h>

#include "bsp/host-emu/lockstep_emulation.hpp"
#include "bsp/host-emu/realtime_pacer.hpp"
#include "host-tools/run/rths_test_run.hpp"
#include "tests/safety/thesis_setup.hpp"

namespace rths {
namespace {

constexpr std::uint64_t kBoardClockHz = 25000000;  // the MPS2's timers: 24414.0625 counts a period

// The watchdog's start-of-tick reading after ticks that started `starts` (clock counts) and
// each lasted `duration`.
TickWatchdog after(std::initializer_list<std::uint64_t> starts, std::uint64_t duration, std::uint64_t clock_hz = kBoardClockHz) {
  TickWatchdog watchdog;
  watchdog.configure(clock_hz, 1024);
  for (std::uint64_t start : starts) {
    watchdog.tick_started(start);
    watchdog.tick_finished(start + duration);
  }
  return watchdog;
}

TEST(TickWatchdog, OnTimeTicksWithTheFractionalPeriodAndOneCountOfJitterAreHealthy) {
  TickWatchdog watchdog;
  watchdog.configure(kBoardClockHz, 1024);
  // Tick k at floor(k * 25e6 / 1024) counts, +-1 count of jitter, each lasting 90 % of a period.
  for (std::uint64_t k = 0; k < 5000; ++k) {
    const std::uint64_t start = k * kBoardClockHz / 1024 + (k % 3 == 0 ? 1 : 0) - (k % 5 == 0 && k > 0 ? 1 : 0);
    watchdog.tick_started(start);
    EXPECT_FALSE(watchdog.overrun()) << k;
    EXPECT_EQ(watchdog.missed_ticks(), 0) << k;
    watchdog.tick_finished(start + 21972);
  }
  EXPECT_EQ(watchdog.overruns(), 0u);
  EXPECT_EQ(watchdog.missed_total(), 0u);
}

TEST(TickWatchdog, ATickLongerThanOnePeriodIsAnOverrunAtTheNextStart) {
  // 24414.0625 counts a period: 24414 is inside it, 24415 is longer.
  EXPECT_FALSE(after({0, 24414}, 24414).overrun());
  EXPECT_TRUE(after({0, 24415}, 24415).overrun());
  // The overrun delays the next start by the excess, which is not a missed period.
  const TickWatchdog late = after({0, 30000}, 30000);
  EXPECT_TRUE(late.overrun());
  EXPECT_EQ(late.missed_ticks(), 0);
  // A tick still running (no tick_finished) when the next one starts two periods later.
  TickWatchdog watchdog;
  watchdog.configure(kBoardClockHz, 1024);
  watchdog.tick_started(0);
  watchdog.tick_started(48828);
  EXPECT_TRUE(watchdog.overrun());
  EXPECT_EQ(watchdog.missed_ticks(), 1);
}

TEST(TickWatchdog, MissedPeriodsAreCountedToTheNearestWholePeriod) {
  // Starts 1.49, 1.51, 2, 4 and 70 000 periods apart (each tick short).
  const std::uint64_t period = 24414;
  EXPECT_EQ(after({0, period * 149 / 100}, 100).missed_ticks(), 0);
  EXPECT_EQ(after({0, period * 151 / 100}, 100).missed_ticks(), 1);
  EXPECT_EQ(after({0, 2 * 24414 + 1}, 100).missed_ticks(), 1);
  EXPECT_EQ(after({0, 4 * kBoardClockHz / 1024}, 100).missed_ticks(), 3);
  EXPECT_FALSE(after({0, 4 * kBoardClockHz / 1024}, 100).overrun());
  EXPECT_EQ(after({0, 70000ull * 1000000000 / 1024}, 100, 1000000000).missed_ticks(), 0xFFFF);  // saturates
}

TEST(TickWatchdog, TheFirstTickHasNothingToCompareWith) {
  const TickWatchdog first = after({123456789}, 999999999);
  EXPECT_FALSE(first.overrun());
  EXPECT_EQ(first.missed_ticks(), 0);
}

// --- the host board: injected faults reach the supervisor -------------------------------------

EmulationInputs thesis_inputs(const host::TestSetup& setup, std::uint32_t ticks) {
  EmulationInputs inputs = host::emulation_inputs(setup);
  inputs.ticks = ticks;
  inputs.keep_history = true;
  return inputs;
}

// The run tripped at `trip_tick` with `cause`, and from that tick on the DAC held the command
// written by the tick before (the hold reaction); before it, the run was the fault-free one.
void expect_trip_and_hold(const EmulationResult& faulty, const EmulationResult& clean, std::uint32_t trip_tick,
                          TripCause cause) {
  ASSERT_EQ(faulty.status, Status::ok);
  ASSERT_EQ(faulty.history.size(), clean.history.size());
  EXPECT_EQ(faulty.trip_cause, cause) << cause_name(faulty.trip_cause);
  EXPECT_EQ(faulty.summary.final_safety_state, SafetyState::tripped);
  for (std::uint32_t k = 0; k < trip_tick; ++k) {
    ASSERT_EQ(faulty.history[k].dac_counts, clean.history[k].dac_counts) << k;
    ASSERT_EQ(faulty.history[k].safety_state, SafetyState::running) << k;
  }
  const std::int32_t held = faulty.history[trip_tick - 1].dac_counts;
  bool clean_moved = false;
  for (std::size_t k = trip_tick; k < faulty.history.size(); ++k) {
    ASSERT_EQ(faulty.history[k].safety_state, SafetyState::tripped) << k;
    ASSERT_EQ(faulty.history[k].dac_counts, held) << k;
    clean_moved = clean_moved || clean.history[k].dac_counts != held;
  }
  EXPECT_TRUE(clean_moved) << "the fault-free run must keep moving, or the hold proves nothing";
}

class HostWatchdog : public ::testing::Test {
 protected:
  void SetUp() override {
    setup_ = host::read_test_file(safety_test::source_path("examples/tests/thesis-worst-case-5hz.json"));
    clean_ = run_lockstep_emulation(thesis_inputs(setup_, kTicks));
    ASSERT_EQ(clean_.status, Status::ok);
    ASSERT_EQ(clean_.trip_cause, TripCause::none);
    EXPECT_EQ(clean_.watchdog_overruns, 0u);
    EXPECT_EQ(clean_.watchdog_missed_ticks, 0u);
  }
  static constexpr std::uint32_t kTicks = 3000;
  host::TestSetup setup_;
  EmulationResult clean_;
};

TEST_F(HostWatchdog, LockstepLongTickTripsTickOverrunAtTheNextTick) {
  EmulationInputs inputs = thesis_inputs(setup_, kTicks);
  inputs.timing_faults.long_tick = 2000;
  inputs.timing_faults.long_tick_percent = 120;
  const EmulationResult faulty = run_lockstep_emulation(inputs);
  EXPECT_EQ(faulty.watchdog_overruns, 1u);
  EXPECT_EQ(faulty.watchdog_missed_ticks, 0u);
  expect_trip_and_hold(faulty, clean_, 2001, TripCause::tick_overrun);
}

TEST_F(HostWatchdog, LockstepJustInsideThePeriodIsNoOverrun) {
  EmulationInputs inputs = thesis_inputs(setup_, kTicks);
  inputs.timing_faults.long_tick = 2000;
  inputs.timing_faults.long_tick_percent = 99;
  const EmulationResult run = run_lockstep_emulation(inputs);
  EXPECT_EQ(run.trip_cause, TripCause::none);
  EXPECT_EQ(run.watchdog_overruns, 0u);
  EXPECT_EQ(run.summary.checksum, clean_.summary.checksum);
}

TEST_F(HostWatchdog, LockstepStalledTimerTripsMissedTicks) {
  EmulationInputs inputs = thesis_inputs(setup_, kTicks);
  inputs.timing_faults.stalled_tick = 2500;
  inputs.timing_faults.stall_periods = 3;
  const EmulationResult faulty = run_lockstep_emulation(inputs);
  EXPECT_EQ(faulty.watchdog_overruns, 0u);
  EXPECT_EQ(faulty.watchdog_missed_ticks, 3u);
  expect_trip_and_hold(faulty, clean_, 2500, TripCause::missed_ticks);
}

TEST_F(HostWatchdog, LockstepStallWithinTheRigsAllowanceOnlyCounts) {
  EmulationInputs inputs = thesis_inputs(setup_, kTicks);
  inputs.rig.limits.max_missed_ticks = 3;
  inputs.timing_faults.stalled_tick = 2500;
  inputs.timing_faults.stall_periods = 3;
  const EmulationResult run = run_lockstep_emulation(inputs);
  EXPECT_EQ(run.watchdog_missed_ticks, 3u);
  EXPECT_EQ(run.trip_cause, TripCause::none);
  EXPECT_EQ(run.summary.checksum, clean_.summary.checksum);
}

// Paced: the faults are real sleeps, so the machine's own delays may add overruns or missed
// ticks before the injected one (a shared VM). The check is therefore that the run tripped on
// a watchdog cause no later than the injected fault, and held the DAC from its trip on.
EmulationResult paced_run(const host::TestSetup& setup, const TimingFaults& faults, std::uint32_t ticks) {
  RealtimePacingSettings settings;
  settings.tick_rate_hz = setup.rate_hz();
  settings.fifo_priority = 0;
  settings.lock_memory = false;
  RealtimePacer pacer(settings);
  EXPECT_TRUE(pacer.start().started);
  EmulationInputs inputs = thesis_inputs(setup, ticks);
  inputs.pacer = &pacer;
  inputs.timing_faults = faults;
  EmulationResult result = run_lockstep_emulation(inputs);
  pacer.stop();
  std::printf("%s", pacer.describe().c_str());
  return result;
}

void expect_paced_watchdog_trip(const EmulationResult& run, std::uint32_t fault_tick) {
  ASSERT_EQ(run.status, Status::ok);
  EXPECT_TRUE(run.trip_cause == TripCause::tick_overrun || run.trip_cause == TripCause::missed_ticks)
      << cause_name(run.trip_cause);
  std::uint32_t trip = 0;
  while (trip < run.history.size() && run.history[trip].safety_state != SafetyState::tripped) ++trip;
  ASSERT_GT(trip, 0u);
  EXPECT_LE(trip, fault_tick + 1);
  for (std::size_t k = trip; k < run.history.size(); ++k)
    ASSERT_EQ(run.history[k].dac_counts, run.history[trip - 1].dac_counts) << k;
}

TEST_F(HostWatchdog, PacedLongTickTrips) {
  TimingFaults faults;
  faults.long_tick = 300;
  faults.long_tick_percent = 300;
  const EmulationResult run = paced_run(setup_, faults, 400);
  EXPECT_GE(run.watchdog_overruns, 1u);
  expect_paced_watchdog_trip(run, 300);
}

TEST_F(HostWatchdog, PacedStalledTimerTrips) {
  TimingFaults faults;
  faults.stalled_tick = 300;
  faults.stall_periods = 4;
  const EmulationResult run = paced_run(setup_, faults, 400);
  EXPECT_GE(run.watchdog_missed_ticks, 3u);
  expect_paced_watchdog_trip(run, 300);
}

}  // namespace
}  // namespace rths
