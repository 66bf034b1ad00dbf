#pragma once
#include <cstdint>

#include "firmware/core/real.hpp"
// Q31 numbers for the fixed-point build of the controller and the feedback filter.
//
// A signal with exponent e is held as a 32-bit integer q that stands for q * 2^(e - 31), so
// |value| < 2^e. The host tool chooses each signal's e from the design's worst-case gains
// (host-tools/design/fixed_point_scaling.hpp) and carries it in the coefficient image; a
// coefficient row gets its own exponent k >= 0 here at configuration time (the largest
// coefficient of the row sets it). A product of two Q31 numbers is exact in 64 bits, sums of
// products are kept in a 64-bit accumulator (one SMLAL each on a Cortex-M4) and the result is
// rounded once, by a shift of 31 - k, and saturated. The accumulator is unsigned so that a
// partial sum may wrap (defined behaviour); the scaling guarantees that the finished sum fits.
namespace rths::q31 {

inline constexpr std::int32_t kLargest = 2147483647;  // saturation is symmetric: -kLargest..kLargest
inline constexpr int kFractionBits = 31;
// A coefficient row's exponent may be 0..kMaxCoefficientExponent (the rounding shift stays >= 1).
inline constexpr int kMaxCoefficientExponent = 30;
// Signal exponents the image may carry (2^-30 .. 2^30 full scale).
inline constexpr int kMinSignalExponent = -30;
inline constexpr int kMaxSignalExponent = 30;

using Accumulator = std::uint64_t;

inline Accumulator product(std::int32_t coefficient, std::int32_t signal) {
  return static_cast<Accumulator>(static_cast<std::int64_t>(coefficient) * signal);
}

inline std::int32_t saturate(std::int64_t value) {
  if (value > kLargest) return kLargest;
  if (value < -kLargest) return -kLargest;
  return static_cast<std::int32_t>(value);
}

// Rounds the accumulated sum to nearest (ties up) by `shift` bits (1..62) and saturates.
inline std::int32_t round_and_saturate(Accumulator sum, int shift, std::uint32_t& saturations) {
  const std::int64_t rounded = static_cast<std::int64_t>(sum + (Accumulator(1) << (shift - 1))) >> shift;
  const std::int32_t result = saturate(rounded);
  if (result != rounded) ++saturations;
  return result;
}

// A signal's value into its Q31 number, `scale` = 2^(31 - e): rounded, saturated; a NaN is 0
// (the supervisor trips on the non-finite value itself, firmware/safety/).
inline std::int32_t from_real(real value, real scale) {
  const real scaled = value * scale;
  if (!(scaled == scaled)) return 0;
  if (scaled >= real(kLargest)) return kLargest;
  if (scaled <= -real(kLargest)) return -kLargest;
  return static_cast<std::int32_t>(scaled >= real(0) ? scaled + real(0.5) : scaled - real(0.5));
}

// 2^exponent, exact, without libm (configuration time only).
inline double power_of_two(int exponent) {
  double result = 1.0;
  for (; exponent > 0; --exponent) result *= 2.0;
  for (; exponent < 0; ++exponent) result *= 0.5;
  return result;
}

// The smallest row exponent k >= 0 for which every value of the row rounds into Q31 with
// k - 31 as its least significant bit; kMaxCoefficientExponent + 1 when none does (refused).
inline int row_exponent(const double* values, int count) {
  double largest = 0.0;
  for (int i = 0; i < count; ++i) {
    const double magnitude = values[i] < 0 ? -values[i] : values[i];
    if (magnitude > largest) largest = magnitude;
  }
  for (int k = 0; k <= kMaxCoefficientExponent; ++k)
    if (largest * power_of_two(kFractionBits - k) < double(kLargest) - 0.5) return k;
  return kMaxCoefficientExponent + 1;
}

// A coefficient into Q31 with row exponent k.
inline std::int32_t coefficient(double value, int row_exponent_k) {
  const double scaled = value * power_of_two(kFractionBits - row_exponent_k);
  if (scaled >= double(kLargest)) return kLargest;
  if (scaled <= -double(kLargest)) return -kLargest;
  return static_cast<std::int32_t>(scaled >= 0.0 ? scaled + 0.5 : scaled - 0.5);
}

}  // namespace rths::q31
