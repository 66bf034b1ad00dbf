// The Q31 primitives (firmware/signal/q31_format.hpp), against exact integer arithmetic.
#include <gtest/gtest.h>

#include <cmath>

#include "firmware/signal/q31_format.hpp"

namespace rths::q31 {
namespace {

TEST(Q31Format, RoundsToNearestAndSaturatesSymmetrically) {
  std::uint32_t saturations = 0;
  EXPECT_EQ(round_and_saturate(Accumulator(5), 1, saturations), 3);             // 2.5 -> 3 (ties up)
  EXPECT_EQ(round_and_saturate(Accumulator(std::int64_t(-5)), 1, saturations), -2);  // -2.5 -> -2
  EXPECT_EQ(round_and_saturate(Accumulator(std::int64_t(-7)), 1, saturations), -3);  // -3.5 -> -3
  EXPECT_EQ(saturations, 0u);
  EXPECT_EQ(round_and_saturate(Accumulator(std::int64_t(1) << 40), 8, saturations), kLargest);
  EXPECT_EQ(round_and_saturate(Accumulator(-(std::int64_t(1) << 40)), 8, saturations), -kLargest);
  EXPECT_EQ(saturations, 2u);
}

TEST(Q31Format, PartialSumsMayWrapWhenTheFinishedSumFits) {
  // Four products near 2^62 overflow a signed 64-bit partial sum; the unsigned accumulator
  // wraps and the next four take it back: the result is the exact sum.
  Accumulator sum = 0;
  for (int i = 0; i < 4; ++i) sum += product(kLargest, kLargest);
  for (int i = 0; i < 4; ++i) sum += product(kLargest, -kLargest + 1);
  const std::int64_t exact = 4 * std::int64_t(kLargest);  // 4 (L*L - L*(L-1)) = 4 L
  std::uint32_t saturations = 0;
  EXPECT_EQ(round_and_saturate(sum, 2, saturations), exact / 4);
  EXPECT_EQ(saturations, 0u);
}

TEST(Q31Format, ConvertsValuesWithRoundingSaturationAndNaN) {
  const real scale = real(power_of_two(31 - 2));  // exponent 2: |value| < 4
  EXPECT_EQ(from_real(1.0, scale), 1 << 29);
  EXPECT_EQ(from_real(-1.0, scale), -(1 << 29));
  EXPECT_EQ(from_real(1.0 + 0.6 / (1 << 29), scale), (1 << 29) + 1);
  EXPECT_EQ(from_real(5.0, scale), kLargest);
  EXPECT_EQ(from_real(-5.0, scale), -kLargest);
  EXPECT_EQ(from_real(INFINITY, scale), kLargest);
  EXPECT_EQ(from_real(NAN, scale), 0);
}

TEST(Q31Format, RowExponentIsTheSmallestThatHoldsTheLargestCoefficient) {
  const double half[] = {0.5, -0.25};
  const double one[] = {0.1, -1.0};  // 1.0 itself needs k = 1
  const double nearly_two[] = {1.9999};
  const double huge[] = {3e9};
  EXPECT_EQ(row_exponent(half, 2), 0);
  EXPECT_EQ(row_exponent(one, 2), 1);
  EXPECT_EQ(row_exponent(nearly_two, 1), 1);
  EXPECT_EQ(row_exponent(huge, 1), kMaxCoefficientExponent + 1);
  EXPECT_EQ(coefficient(-1.0, 1), -(1 << 30));
  EXPECT_EQ(coefficient(0.5, 0), 1 << 30);
  EXPECT_EQ(power_of_two(-3), 0.125);
  EXPECT_EQ(power_of_two(10), 1024.0);
}

}  // namespace
}  // namespace rths::q31
