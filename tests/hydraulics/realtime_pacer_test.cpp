// The opt-in real-time pacer: its integer schedule, that pacing leaves a run's results
// unchanged, and that overruns are counted. Nothing here asserts on timing (the CI machines are
// shared 2-core VMs); the measured jitter is printed for the report.
#include "host-tools/run/rths_test_run.hpp"
#include "bsp/host-emu/realtime_pacer.hpp"

#include <gtest/gtest.h>
#include <pthread.h>
#include <sched.h>
#include <sys/resource.h>
#include <time.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>

#include "bsp/host-emu/lockstep_emulation.hpp"
#include "host-tools/config/rig_file.hpp"
#include "host-tools/config/test_file.hpp"

namespace rths {
namespace {

TEST(RealtimePacer, ScheduleIsExactIntegerNanosecondsWithoutDrift) {
  // 1e9 / 1024 = 976562.5: steps alternate 976562 and 976563 ns, whole seconds land exactly.
  EXPECT_EQ(RealtimePacer::schedule_offset_ns(0, 1024), 0);
  EXPECT_EQ(RealtimePacer::schedule_offset_ns(1, 1024), 976562);
  EXPECT_EQ(RealtimePacer::schedule_offset_ns(2, 1024), 1953125);
  EXPECT_EQ(RealtimePacer::schedule_offset_ns(3, 1024), 2929687);
  EXPECT_EQ(RealtimePacer::schedule_offset_ns(1024, 1024), 1000000000);
  // A 30-day run: k * 1e9 overflows nothing, and the schedule is still floor(k * 1e9 / 1024).
  const std::uint64_t month = 1024ull * 86400 * 30;
  EXPECT_EQ(RealtimePacer::schedule_offset_ns(month + 1, 1024), 86400ll * 30 * 1000000000 + 976562);
  for (std::uint64_t k = 0; k < 5000; ++k) {
    const std::int64_t step =
        RealtimePacer::schedule_offset_ns(k + 1, 1024) - RealtimePacer::schedule_offset_ns(k, 1024);
    EXPECT_TRUE(step == 976562 || step == 976563) << k;
  }
}

TEST(RealtimePacer, RefusesAnImpossiblePriorityEvenWhenDegradedPacingIsAllowed) {
  RealtimePacingSettings settings;
  settings.tick_rate_hz = kThesisTickRateHz;
  settings.fifo_priority = 500;
  settings.allow_degraded = true;
  RealtimePacer pacer(settings);
  const PacerStartReport report = pacer.start();
  EXPECT_FALSE(report.started);
  EXPECT_NE(report.problems.find("priority 500"), std::string::npos) << report.problems;
}

// In a child process without the right to real-time scheduling (RLIMIT_RTPRIO 0, and not root),
// start() must refuse, say why, and leave the thread's policy as it was. Exit code 0: all held.
int refused_start_in_unprivileged_child() {
  const rlimit no_realtime{0, 0};
  setrlimit(RLIMIT_RTPRIO, &no_realtime);
  if (geteuid() == 0 && (setgid(65534) != 0 || setuid(65534) != 0)) return 10;
  RealtimePacingSettings settings;  // SCHED_FIFO 80, mlockall, degraded pacing not allowed
  settings.tick_rate_hz = kThesisTickRateHz;
  RealtimePacer pacer(settings);
  const PacerStartReport report = pacer.start();
  if (report.started) return 11;
  if (report.realtime_scheduling) return 12;
  if (report.problems.find("SCHED_FIFO priority 80 refused") == std::string::npos) return 13;
  int policy = -1;
  sched_param parameter{};
  pthread_getschedparam(pthread_self(), &policy, &parameter);
  if (policy == SCHED_FIFO) return 14;
  std::fprintf(stderr, "refused as it should: %s\n", report.problems.c_str());
  return 0;
}

TEST(RealtimePacer, WithoutTheRightToSchedFifoStartRefusesAndSaysWhy) {
  EXPECT_EXIT(std::exit(refused_start_in_unprivileged_child()), ::testing::ExitedWithCode(0),
              "refused as it should: SCHED_FIFO priority 80 refused");
}

EmulationInputs short_run_inputs(const host::TestSetup& setup, std::uint32_t ticks) {
  EmulationInputs inputs = host::emulation_inputs(setup);
  inputs.ticks = ticks;
  return inputs;
}

void sleep_through_three_periods(std::uint64_t tick, void* context) {
  if (tick != *static_cast<std::uint64_t*>(context)) return;
  const timespec pause{0, 3000000};  // 3 ms: tick `tick` cannot start on time
  nanosleep(&pause, nullptr);
}

// The thesis's worst case at 5 Hz on the physical actuator model, 0.5 s (512 ticks), paced and
// unpaced. SCHED_FIFO and mlockall are asked for; where they are refused (unprivileged CI) the
// test runs degraded and says so. The board's tick watchdog sees the late ticks
// (tests/safety/tick_watchdog_test.cpp shows them trip the run); here its two causes only
// indicate, so that the history must stay identical however late the shared machine is, and
// the injected stall must leave its warning latched.
TEST(RealtimePacer, PacedRunGivesTheIdenticalHistoryAndCountsAnInjectedOverrun) {
  host::TestSetup setup = host::read_test_file(RTHS_SOURCE_DIR "/examples/tests/thesis-worst-case-5hz.json");
  setup.rig = host::read_rig_file(RTHS_SOURCE_DIR "/examples/rigs/thesis-rig-physical.json");
  setup.rig.firmware.limits.action[int(TripCause::tick_overrun)] = LimitAction::indicate;
  setup.rig.firmware.limits.action[int(TripCause::missed_ticks)] = LimitAction::indicate;
  const std::uint32_t ticks = 512;

  const EmulationResult unpaced = run_lockstep_emulation(short_run_inputs(setup, ticks));
  ASSERT_EQ(unpaced.status, Status::ok);

  std::uint64_t slow_tick = 300;
  RealtimePacingSettings settings;
  settings.tick_rate_hz = setup.rate_hz();  // the rig's
  settings.allow_degraded = true;
  settings.before_wait = sleep_through_three_periods;
  settings.before_wait_context = &slow_tick;
  RealtimePacer pacer(settings);
  const PacerStartReport report = pacer.start();
  ASSERT_TRUE(report.started) << report.problems;
  EmulationInputs paced_inputs = short_run_inputs(setup, ticks);
  paced_inputs.pacer = &pacer;
  const EmulationResult paced = run_lockstep_emulation(paced_inputs);
  pacer.stop();
  std::printf("%s", pacer.describe().c_str());

  ASSERT_EQ(paced.status, Status::ok);
  EXPECT_EQ(paced.summary.ticks, ticks);
  EXPECT_EQ(paced.summary.checksum, unpaced.summary.checksum);
  EXPECT_EQ(paced.summary.peak_measured_force, unpaced.summary.peak_measured_force);
  EXPECT_GT(unpaced.summary.peak_measured_displacement, 0.0);  // the run did move the actuator
  const PacingStatistics& statistics = pacer.statistics();
  EXPECT_EQ(statistics.ticks, ticks);
  // The 3 ms pause puts tick 300 about two periods late: at least that one is an overrun.
  EXPECT_GE(statistics.overruns, 1u);
  EXPECT_GE(statistics.max_lateness_ns, 1000000);
  std::uint64_t counted = 0;
  for (std::uint64_t count : statistics.histogram) counted += count;
  EXPECT_EQ(counted, ticks);
  // The 3 ms stall before tick 300 is at least two missed periods: latched, not tripped.
  EXPECT_NE(paced.latched_causes & cause_bit(TripCause::missed_ticks), 0u);
  EXPECT_GE(paced.watchdog_missed_ticks, 2u);
  EXPECT_EQ(paced.trip_cause, TripCause::none);
}

void count_waits(std::uint64_t, void* context) { ++*static_cast<std::uint64_t*>(context); }

// `rths run --realtime` on a rig with sensor noise: only the test itself is paced. The
// noise-free companion (TestRunOptions::noise_free_companion) runs in lockstep, so the pacer
// waits for the test's ticks alone, its statistics are the test's, and the companion's result
// is exactly the unpaced one whatever the machine's wake-up latency (a late wake-up used to be
// able to trip the companion on missed_ticks).
TEST(RealtimePacer, OnlyTheTestIsPacedNotItsNoiseFreeCompanion) {
  host::TestSetup setup = host::read_test_file(RTHS_SOURCE_DIR "/examples/tests/thesis-worst-case-5hz.json");
  setup.rig = host::read_rig_file(RTHS_SOURCE_DIR "/examples/rigs/thesis-rig-physical.json");
  ASSERT_GT(setup.rig.emulated.sensors.displacement_noise_rms, 0.0);  // so there is a companion
  setup.rig.firmware.limits.action[int(TripCause::tick_overrun)] = LimitAction::indicate;
  setup.rig.firmware.limits.action[int(TripCause::missed_ticks)] = LimitAction::indicate;
  setup.ticks = 256;
  host::TestRunOptions options;
  options.noise_free_companion = true;
  const host::TestOutcome unpaced = host::run_test(setup, options);
  ASSERT_TRUE(unpaced.has_noise_free);

  std::uint64_t waits = 0;
  RealtimePacingSettings settings;
  settings.tick_rate_hz = setup.rate_hz();
  settings.allow_degraded = true;
  settings.before_wait = count_waits;
  settings.before_wait_context = &waits;
  RealtimePacer pacer(settings);
  ASSERT_TRUE(pacer.start().started);
  options.pacer = &pacer;
  const host::TestOutcome paced = host::run_test(setup, options);
  pacer.stop();

  EXPECT_EQ(waits, 256u) << "the pacer waited for the companion's ticks too";
  EXPECT_EQ(pacer.statistics().ticks, 256u);
  ASSERT_TRUE(paced.has_noise_free);
  EXPECT_EQ(paced.noise_free_metrics.normalised_rms_rths_error, unpaced.noise_free_metrics.normalised_rms_rths_error);
  EXPECT_EQ(paced.noise_free_stable, unpaced.noise_free_stable);
  EXPECT_EQ(paced.emulation.summary.checksum, unpaced.emulation.summary.checksum);
}

TEST(RealtimePacer, WithoutASlowTickOverrunsAreOnlyWhatTheMachineCaused) {
  // The overrun counter must not count on-time ticks: 200 empty ticks, then one 3 ms stall.
  // On an idle machine the first part gives 0 overruns; a shared VM may add a few, so the check
  // is that the stall adds the overruns it must.
  RealtimePacingSettings settings;
  settings.tick_rate_hz = kThesisTickRateHz;
  settings.fifo_priority = 0;
  settings.lock_memory = false;
  std::uint64_t slow_tick = 150;
  settings.before_wait = sleep_through_three_periods;
  settings.before_wait_context = &slow_tick;
  RealtimePacer pacer(settings);
  ASSERT_TRUE(pacer.start().started);
  pacer.begin_schedule();
  for (std::uint64_t k = 0; k < 150; ++k) pacer.wait_for_tick(k);
  const std::uint64_t before = pacer.statistics().overruns;
  for (std::uint64_t k = 150; k < 200; ++k) pacer.wait_for_tick(k);
  std::printf("%s", pacer.describe().c_str());
  // The stall ends about 3.07 periods after tick 149's start: ticks 150, 151 and 152 are all
  // due before it ends, so they are three overruns whatever else the machine does.
  EXPECT_GE(pacer.statistics().overruns, before + 3);
  EXPECT_LE(pacer.statistics().overruns, pacer.statistics().ticks);
}

}  // namespace
}  // namespace rths
