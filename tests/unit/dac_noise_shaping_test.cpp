#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "firmware/io/dac_noise_shaping.hpp"
#include "firmware/io/dac_scaling.hpp"
// First-order noise shaping of the DAC's rounding (firmware/io/dac_noise_shaping.hpp): what the
// counts written carry of the exact command, checked against the properties that define error
// feedback, not against its own arithmetic.
namespace dac_noise_shaping_test {

constexpr double kPi = 3.14159265358979323846;

struct Converter {
  Converter() {
    scaling.configure({0.2, 0.0}, 16);  // the thesis rig's: 0.2 in/V over +-10 V, 6.1e-5 in a count
    shaping.configure(true, scaling.to_counts(-1.8), scaling.to_counts(1.8));
  }
  double count_in_units() const { return scaling.to_units(1) - scaling.to_units(0); }
  rths::DacChannelScaling scaling;
  rths::DacNoiseShaping shaping;
};

// A command that moves much slower than a count a tick, 0.15-0.45 of a count: plain rounding
// writes 0 on every tick, a third of a count short on average.
double slow_command(int k, double count) { return count * (0.3 + 0.15 * std::sin(2 * kPi * 2.1 * k / 1024.0)); }

TEST(DacNoiseShaping, TheRunningSumOfTheWrittenCountsStaysWithinHalfACountOfTheCommands) {
  Converter dac;
  double shaped_sum = 0, plain_sum = 0, largest_shaped = 0, largest_plain = 0;
  for (int k = 0; k < 8192; ++k) {
    const double command = slow_command(k, dac.count_in_units());
    const double exact = dac.scaling.exact_counts(command);
    shaped_sum += dac.shaping.to_counts(dac.scaling, command, true) - exact;
    plain_sum += dac.scaling.to_counts(command) - exact;
    largest_shaped = std::max(largest_shaped, std::abs(shaped_sum));
    largest_plain = std::max(largest_plain, std::abs(plain_sum));
  }
  // e(k) - e(k-1) telescopes: the sum is the last carried error, within half a count.
  EXPECT_LE(largest_shaped, 0.5 + 1e-9);
  // Plain rounding's error does not average out on such a command: 0.3 of a count a tick.
  EXPECT_GT(largest_plain, 0.25 * 8192);
}

// Power of the written counts' error below `band_hz`, over its power in all, from a DFT.
double share_below(const std::vector<double>& error, double band_hz, double rate_hz) {
  const std::size_t n = error.size();
  double below = 0, all = 0;
  for (std::size_t bin = 1; bin < n / 2; ++bin) {
    double re = 0, im = 0;
    for (std::size_t k = 0; k < n; ++k) {
      re += error[k] * std::cos(2 * kPi * double(bin * k) / double(n));
      im -= error[k] * std::sin(2 * kPi * double(bin * k) / double(n));
    }
    const double power = re * re + im * im;
    all += power;
    if (double(bin) * rate_hz / double(n) < band_hz) below += power;
  }
  return below / all;
}

TEST(DacNoiseShaping, MovesTheRoundingOutOfTheStructuresBandAndDoublesItsTotalAsOneMinusZInverseDoes) {
  Converter dac;
  const int ticks = 2048;
  std::vector<double> shaped(ticks), plain(ticks);
  double shaped_power = 0, plain_power = 0;
  for (int k = 0; k < ticks; ++k) {
    // A broadband command of some tens of counts (incommensurate tones), as at high w.
    const double c = dac.count_in_units();
    const double command = c * (17.3 * std::sin(2 * kPi * 26.17 * k / 1024.0) + 5.1 * std::sin(2 * kPi * 3.71 * k / 1024.0 + 1) +
                                2.9 * std::sin(2 * kPi * 61.3 * k / 1024.0 + 2));
    const double exact = dac.scaling.exact_counts(command);
    shaped[k] = dac.shaping.to_counts(dac.scaling, command, true) - exact;
    plain[k] = dac.scaling.to_counts(command) - exact;
    shaped_power += shaped[k] * shaped[k] / ticks;
    plain_power += plain[k] * plain[k] / ticks;
  }
  // White rounding: variance 1/12 of a count squared; through 1 - z^-1 twice that.
  EXPECT_NEAR(plain_power, 1.0 / 12, 0.1 / 12);
  EXPECT_NEAR(shaped_power / plain_power, 2.0, 0.2);
  // Below 40 Hz at 1024 Hz, |1 - z^-1|^2 = 4 sin^2(pi f / f_tick) averages 0.020 against 2 over
  // the whole band: about 0.08 % of the shaped power, 7.8 % of white rounding's.
  const double shaped_share = share_below(shaped, 40, 1024), plain_share = share_below(plain, 40, 1024);
  EXPECT_LT(shaped_share, 0.005);
  EXPECT_GT(plain_share, 0.04);
}

TEST(DacNoiseShaping, WritesThePlainRoundingWhenOffOrWhenTheCommandIsNotTheLoops) {
  Converter dac;
  rths::DacNoiseShaping off;
  off.configure(false, dac.scaling.to_counts(-1.8), dac.scaling.to_counts(1.8));
  for (int k = 0; k < 500; ++k) {
    const double command = slow_command(k, dac.count_in_units());
    EXPECT_EQ(off.to_counts(dac.scaling, command, true), dac.scaling.to_counts(command));
  }
  EXPECT_EQ(off.carried_counts(), 0.0);

  // A supervised tick (carry false) writes the command rounded and drops what was carried.
  const double c = dac.count_in_units();
  dac.shaping.to_counts(dac.scaling, 0.4 * c, true);
  EXPECT_NEAR(dac.shaping.carried_counts(), 0.4, 1e-9);
  EXPECT_EQ(dac.shaping.to_counts(dac.scaling, 0.4 * c, false), 0);
  EXPECT_EQ(dac.shaping.carried_counts(), 0.0);
  // Carried on again from zero: 0.4 rounds to 0, then 0.4 + 0.4 to 1.
  EXPECT_EQ(dac.shaping.to_counts(dac.scaling, 0.4 * c, true), 0);
  EXPECT_EQ(dac.shaping.to_counts(dac.scaling, 0.4 * c, true), 1);
}

TEST(DacNoiseShaping, NeverWritesBeyondTheCommandLimitsCountsAndCarriesNothingFromSaturationOrNan) {
  Converter dac;
  const std::int32_t highest = dac.scaling.to_counts(1.8), lowest = dac.scaling.to_counts(-1.8);
  const double c = dac.count_in_units();
  // Just under the limit, with a carried error that would round one count past it.
  dac.shaping.to_counts(dac.scaling, 0.45 * c, true);
  const double near_limit = dac.scaling.to_units(highest) + 0.2 * c;
  EXPECT_EQ(dac.shaping.to_counts(dac.scaling, near_limit, true), highest);
  EXPECT_EQ(dac.shaping.carried_counts(), 0.0);
  for (int k = 0; k < 200; ++k) {
    const double command = 1.8 * std::sin(2 * kPi * 5.0 * k / 1024.0) + 0.37 * c;
    const std::int32_t counts = dac.shaping.to_counts(dac.scaling, command, true);
    EXPECT_LE(counts, highest);
    EXPECT_GE(counts, lowest);
  }
  // The converter's end and NaN: the plain rounding (saturated, mid-scale), nothing carried.
  EXPECT_EQ(dac.shaping.to_counts(dac.scaling, 5.0, true), dac.scaling.to_counts(5.0));
  EXPECT_EQ(dac.shaping.carried_counts(), 0.0);
  EXPECT_EQ(dac.shaping.to_counts(dac.scaling, std::numeric_limits<double>::quiet_NaN(), true), 0);
  EXPECT_EQ(dac.shaping.carried_counts(), 0.0);
}

}  // namespace dac_noise_shaping_test
