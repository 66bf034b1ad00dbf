// The loop when sensor noise reaches the command rate limit (session 14): the rate limiter's clip
// is not back-calculated into a feedback controller's state (SafetySupervisor::
// anti_windup_command()), and a command oscillating at the limit ends the test as divergence
// (firmware/safety/rate_limit_oscillation.hpp). On the thesis rig (0.006 in/tick), G, the test
// matrix's scaling. Measured: with the clip back-calculated, LVDT noise of 3e-4 in RMS tripped
// the robust design at 2, 5 and 10 Hz (a 30 Hz limit cycle at the rate limit); now it runs, its
// error within 5 % of the noise-free run's, after hundreds of clipped ticks.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "firmware/safety/safety_causes.hpp"
#include "tests/accuracy/accuracy_setup.hpp"

namespace rate_limit_noise_test {

using namespace rths::host;
using rths::accuracy::thesis_setup;

constexpr double kRateLimit = 0.006;  // in/tick, the thesis rig's 6.144 in/s at 1024 Hz

int clipped_ticks(const TestOutcome& run) {
  int clipped = 0;
  const auto& history = run.emulation.history;
  for (std::size_t k = 1; k < history.size(); ++k)
    if (std::abs(double(history[k].command) - double(history[k - 1].command)) >= kRateLimit * (1 - 1e-6)) ++clipped;
  return clipped;
}

TestSetup with_lvdt_noise(TestSetup setup, double rms) {
  setup.rig.emulated.sensors.displacement_noise_rms = rms;
  return setup;
}

TEST(RateLimitNoise, ThreeTimesTheRigsLvdtNoiseClipsTheCommandAndTheTestStillRuns) {
  for (const char* design : {"thesis-hinf-robust.json", "thesis-hinf-robust-mode-band.json"}) {
    for (double hz : {2.0, 10.0}) {
      const TestOutcome run = run_test(with_lvdt_noise(thesis_setup(design, hz, true), 3e-4));
      // The split stage's noise gate holds it at (1, 0) at this noise, so both runs are the
      // feedback's, and the feedback's own noise-free run is the one to compare with.
      const TestOutcome quiet = run_test(thesis_setup("thesis-hinf-robust.json", hz, false));
      const int clipped = clipped_ticks(run);
      std::printf("%s, %.0f Hz, LVDT noise 3e-4 in: %s, NRMS %.4f (the feedback noise-free %.4f), %d ticks at the rate limit\n",
                  design, hz, verdict_word(run.verdict), run.metrics.normalised_rms_rths_error,
                  quiet.metrics.normalised_rms_rths_error, clipped);
      EXPECT_GT(clipped, 50) << design << ", " << hz << " Hz: the noise must reach the limit for this to test it";
      ASSERT_TRUE(run.verdict.stable) << design << ", " << hz << " Hz: " << run.verdict.reason;
      EXPECT_EQ(run.emulation.trip_cause, rths::TripCause::none) << rths::cause_name(run.emulation.trip_cause);
      EXPECT_NEAR(run.metrics.normalised_rms_rths_error, quiet.metrics.normalised_rms_rths_error,
                  0.05 * quiet.metrics.normalised_rms_rths_error)
          << design << ", " << hz << " Hz";
    }
  }
}

TEST(RateLimitNoise, NoiseThatKeepsTheCommandAtTheRateLimitEndsTheTestAsDivergence) {
  // 1e-3 in: the command's noise alone is beyond the limit on most ticks, on both sides.
  const TestOutcome run = run_test(with_lvdt_noise(thesis_setup("thesis-hinf-robust.json", 5.0, true), 1e-3));
  std::printf("thesis-hinf-robust.json, 5 Hz, LVDT noise 1e-3 in: %s, tripped on %s after %zu ticks\n",
              verdict_word(run.verdict), rths::cause_name(run.emulation.trip_cause), run.emulation.history.size());
  EXPECT_FALSE(run.verdict.stable);
  EXPECT_EQ(run.emulation.trip_cause, rths::TripCause::divergence);
  // The verdict (rths run's summary, a sweep's "reason") names the cause and when it latched: the
  // first tick whose recorded state is tripped.
  std::size_t first = 0;
  while (first < run.emulation.history.size() && run.emulation.history[first].safety_state != rths::SafetyState::tripped) ++first;
  ASSERT_LT(first, run.emulation.history.size());
  char expected[120];
  std::snprintf(expected, sizeof expected, "the safety supervisor tripped (divergence at t = %.3f s)", double(first) / 1024.0);
  EXPECT_EQ(run.verdict.reason, expected);
}

}  // namespace rate_limit_noise_test
