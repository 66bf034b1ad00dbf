// The command held in a limit cycle at the rate limit (firmware/safety/rate_limit_oscillation.hpp)
// and what the controller's state follows on a rate-limited tick (SafetySupervisor::
// anti_windup_command()): hand-made clip patterns whose outcome follows from the detector's rule
// (score +3 per clipped tick, -1 otherwise, capped at twice the window; found at the cap with two
// side changes since the score was last zero), then the supervisor with hand-made requests.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>

#include "firmware/safety/rate_limit_oscillation.hpp"
#include "firmware/safety/safety_supervisor.hpp"
#include "firmware/tick/rig_configuration.hpp"  // kThesisTickRateHz

namespace rate_limit_oscillation_test {

using rths::RateLimitOscillation;

constexpr std::uint32_t kWindow = 128;  // 1/8 s at 1024 Hz

// The first tick (1-based) on which the pattern side(k) is found, 0 if never within `ticks`.
template <class Pattern>
int first_found(RateLimitOscillation& detector, Pattern side, int ticks) {
  for (int k = 1; k <= ticks; ++k)
    if (detector.update(side(k))) return k;
  return 0;
}

TEST(RateLimitOscillation, FindsATriangleWaveAtTheLimitOnceItHasChangedSideTwice) {
  RateLimitOscillation detector;
  detector.configure(kWindow);
  // Every tick clipped, the side changing every 17 ticks (a 30 Hz triangle at 1024 Hz): the
  // second side change is at tick 35, the score at its cap of 256 from tick 86.
  const int found = first_found(detector, [](int k) { return ((k - 1) / 17) % 2 == 0 ? 1 : -1; }, 1000);
  EXPECT_EQ(found, 86);
  // ... and when the sides change later than the score fills, at the second change.
  detector.reset();
  EXPECT_EQ(first_found(detector, [](int k) { return ((k - 1) / 60) % 2 == 0 ? 1 : -1; }, 1000), 121);
}

TEST(RateLimitOscillation, FindsAFastLoopModeThatClipsNearlyHalfTheTicks) {
  RateLimitOscillation detector;
  detector.configure(kWindow);
  // Two ticks clipped above, two within, two below, two within...: half the ticks clip, the
  // score gains 4 per 4 ticks net, so it reaches 256 after about 256 ticks.
  const auto side = [](int k) {
    const int phase = (k - 1) % 8;
    return phase < 2 ? 1 : (phase >= 4 && phase < 6 ? -1 : 0);
  };
  const int found = first_found(detector, side, 1000);
  EXPECT_GT(found, 230);
  EXPECT_LT(found, 270);
}

TEST(RateLimitOscillation, NeverFindsAOneSidedRampHoweverLong) {
  // The take-up after hold -> running, or a large step: every tick clipped, on one side.
  RateLimitOscillation detector;
  detector.configure(kWindow);
  EXPECT_EQ(first_found(detector, [](int) { return 1; }, 100000), 0);
}

TEST(RateLimitOscillation, NeverFindsSporadicClipsOnEitherSide) {
  // A quarter of the ticks is the balance point: one clipped tick in five, sides alternating,
  // and a seeded 10 % at random, never.
  RateLimitOscillation detector;
  detector.configure(kWindow);
  EXPECT_EQ(first_found(detector, [](int k) { return k % 5 == 0 ? ((k / 5) % 2 ? 1 : -1) : 0; }, 100000), 0);
  std::uint32_t state = 12345;
  const auto random_side = [&state](int) {
    state = state * 1664525u + 1013904223u;
    const std::uint32_t draw = state >> 8;
    return draw % 10 == 0 ? (draw & 0x100 ? 1 : -1) : 0;
  };
  detector.reset();
  EXPECT_EQ(first_found(detector, random_side, 100000), 0);
}

TEST(RateLimitOscillation, LetsGoOneTickAfterTheClippingStops) {
  RateLimitOscillation detector;
  detector.configure(kWindow);
  ASSERT_GT(first_found(detector, [](int k) { return ((k - 1) / 17) % 2 == 0 ? 1 : -1; }, 1000), 0);
  EXPECT_FALSE(detector.update(0));
  // ... and twice a window of quiet clears it: the side changes start again from none.
  for (int k = 0; k < 256; ++k) detector.update(0);
  EXPECT_FALSE(detector.update(1));
  EXPECT_EQ(first_found(detector, [](int) { return -1; }, 1000), 0);
}

// The supervisor, running, with the rate limit 0.01 and the command limit 1.0.
rths::SafetySupervisor running_supervisor() {
  rths::CommandLimits limits{};
  limits.max_command = 1.0;
  limits.max_command_step = 0.01;
  limits.max_displacement = 1.5;
  limits.max_force = 1000.0;
  limits.start_on_configure = true;
  rths::SafetySupervisor s;
  s.configure(limits, rths::kThesisTickRateHz);
  return s;
}

rths::real tick(rths::SafetySupervisor& s, double requested) {
  rths::SafetyInputs in{};
  in.requested_command = rths::real(requested);
  bool altered = false;
  return s.supervise(in, altered);
}

TEST(RateLimitOscillation, TheSupervisorHoldsOnACommandOscillatingAtTheRateLimitAndNotOnARamp) {
  rths::SafetySupervisor ramp = running_supervisor();
  for (int k = 0; k < 90; ++k) tick(ramp, 0.9);  // 90 ticks at the limit, one side
  for (int k = 0; k < 300; ++k) tick(ramp, k % 2 ? 0.9 : 0.895);  // then at rest there, within the limit
  EXPECT_EQ(ramp.state(), rths::SafetyState::running);
  EXPECT_FALSE(ramp.latched(rths::TripCause::divergence));
  EXPECT_TRUE(ramp.latched(rths::TripCause::command_rate));

  rths::SafetySupervisor cycle = running_supervisor();
  int held_at = 0;
  for (int k = 1; k <= 400 && held_at == 0; ++k) {
    tick(cycle, ((k - 1) / 17) % 2 == 0 ? 0.5 : -0.5);  // far beyond the limit, alternating
    if (cycle.state() != rths::SafetyState::running) held_at = k;
  }
  EXPECT_EQ(held_at, 86);
  EXPECT_EQ(cycle.state(), rths::SafetyState::tripped);
  EXPECT_TRUE(cycle.latched(rths::TripCause::divergence));
}

TEST(RateLimitOscillation, TheControllerStateFollowsTheRequestClampedInMagnitudeButNotInRate) {
  rths::SafetySupervisor s = running_supervisor();
  EXPECT_DOUBLE_EQ(double(tick(s, 0.5)), 0.01);  // written: one step
  EXPECT_DOUBLE_EQ(double(s.anti_windup_command()), 0.5);  // the state: the request itself
  EXPECT_DOUBLE_EQ(double(tick(s, 3.0)), 0.02);
  EXPECT_DOUBLE_EQ(double(s.anti_windup_command()), 1.0);  // clamped to max_command
  s.request(rths::SafetyCommand::hold);
  EXPECT_DOUBLE_EQ(double(tick(s, 0.7)), 0.02);
  EXPECT_EQ(s.state(), rths::SafetyState::hold);
  EXPECT_DOUBLE_EQ(double(s.anti_windup_command()), 0.02);  // not running: the command written
  rths::SafetySupervisor other = running_supervisor();
  tick(other, 0.005);
  EXPECT_DOUBLE_EQ(double(tick(other, std::nan(""))), 0.005);
  EXPECT_DOUBLE_EQ(double(other.anti_windup_command()), 0.005);  // not finite: the command written
}

}  // namespace rate_limit_oscillation_test
