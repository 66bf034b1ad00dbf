#pragma once
// Checks on plain numbers that every board can run: no <cmath>, no library call, the same
// answer on the host and on the Cortex-M and A53 targets (contraction is off everywhere).
//
// A value is finite exactly when value - value is 0: for NaN and for +-Inf the difference is
// NaN, which compares unequal to everything. One definition here, used by the firmware's
// structure checks and the board's physical models alike, so a range check means the same in
// every file (and no file carries a private copy that could drift).
namespace rths {

constexpr bool is_finite(double value) { return value - value == 0.0; }
constexpr bool is_positive(double value) { return is_finite(value) && value > 0.0; }
constexpr bool is_non_negative(double value) { return is_finite(value) && value >= 0.0; }
constexpr double magnitude(double value) { return value < 0 ? -value : value; }

static_assert(is_finite(1.0) && !is_positive(0.0) && is_non_negative(0.0) && magnitude(-2.0) == 2.0,
              "value checks");

}  // namespace rths
