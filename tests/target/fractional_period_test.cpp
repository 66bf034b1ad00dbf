// The tick's fractional reload: the average rate must be exact, each period one of the two
// integers around clock/rate, and no tick more than one count off its ideal instant.
#include "bsp/mps2-an386/fractional_period.hpp"

#include <gtest/gtest.h>

#include <cstdint>

namespace {

using rths::target::FractionalPeriod;

TEST(FractionalPeriod, Mps2TickPattern) {
  FractionalPeriod periods(25000000, 1024);
  EXPECT_EQ(periods.whole(), 24414u);
  std::uint64_t elapsed = 0;  // counts from tick 0 to the start of tick k
  int long_periods = 0;
  for (std::uint64_t k = 1; k <= 1024 * 60; ++k) {
    const std::uint32_t period = periods.next();
    ASSERT_TRUE(period == 24414 || period == 24415) << period;
    long_periods += period == 24415;
    elapsed += period;
    // Ideal start of tick k: k * 25e6 / 1024 counts; compare in 1/1024 of a count.
    const std::int64_t error = std::int64_t(elapsed * 1024) - std::int64_t(k * 25000000);
    ASSERT_GT(error, -1024) << "tick " << k;
    ASSERT_LT(error, 1024) << "tick " << k;
    if (k % 1024 == 0) {
      ASSERT_EQ(elapsed, k / 1024 * 25000000) << "one second must be exactly 25e6 counts";
    }
  }
  EXPECT_EQ(long_periods, 60 * 64);  // 25e6 mod 1024 = 64 long periods a second
}

TEST(FractionalPeriod, ExactDivisionHasNoJitter) {
  FractionalPeriod periods(1024000, 1024);
  for (int k = 0; k < 5000; ++k) ASSERT_EQ(periods.next(), 1000u);
}

TEST(FractionalPeriod, OtherClocksKeepTheirAverage) {
  for (std::uint32_t clock : {12000000u, 16777216u + 7u, 48000000u, 168000000u}) {
    FractionalPeriod periods(clock, 1024);
    std::uint64_t elapsed = 0;
    for (int k = 0; k < 1024 * 3; ++k) elapsed += periods.next();
    EXPECT_EQ(elapsed, 3ull * clock) << clock;
  }
}

}  // namespace
