#pragma once
#include <cstdint>
#include <cstring>

#include "firmware/coefficients/coefficient_image.hpp"
#include "firmware/core/real.hpp"
#include "firmware/signal/q31_format.hpp"
// The tracking controller in Q31 (the fixed-point build, firmware/signal/tracking_arithmetic.hpp):
// the same system and interface as FloatingPointStateSpaceController, with the state held as
// Q31 numbers in the exponents the host tool computed (CoefficientImage::state_exponent and
// friends, q31_format.hpp). The inputs and the output cross to `real` at the controller's
// boundary, so the rest of the tick does not change.
//
// Scaled coordinates: state i is q_i * 2^(e_i - 31). Row i of the update then needs
//   a'_ij = a_ij 2^(e_j - e_i),  b'_ij = b_ij 2^(u_j - e_i)
// (u_j: the input exponents), stored in Q31 with the row's exponent k_i; the next state is the
// 64-bit sum of the row's products shifted right by 31 - k_i. The output row likewise with e_y,
// except that its sum is not rounded to 32 bits (output()).
namespace rths {

class Q31StateSpaceController {
 public:
  // Takes an image that check_coefficient_image() accepted (it checks that every row here is
  // representable) and clears the state.
  void configure(const CoefficientImage& image) {
    order_ = image.controller_order;
    saturations_ = 0;
    last_inputs_ = {0, 0, 0, 0};  // 0 converts to 0 at any scale
    for (int j = 0; j < kControllerInputs; ++j)
      input_scale_[j] = real(q31::power_of_two(q31::kFractionBits - image.input_exponent[j]));
    double row[kRowLength];
    for (int i = 0; i < order_; ++i) {
      scaled_row(image, i, row);
      const int k = q31::row_exponent(row, order_ + kControllerInputs);
      state_shift_[i] = q31::kFractionBits - k;
      for (int j = 0; j < order_; ++j) a_[i][j] = q31::coefficient(row[j], k);
      for (int j = 0; j < kControllerInputs; ++j) b_[i][j] = q31::coefficient(row[order_ + j], k);
      state_scale_[i] = real(q31::power_of_two(q31::kFractionBits - image.state_exponent[i]));
      state_unit_[i] = real(q31::power_of_two(image.state_exponent[i] - q31::kFractionBits));
      state_[i] = 0;
    }
    scaled_row(image, order_, row);
    const int k = q31::row_exponent(row, order_ + kControllerInputs);
    for (int j = 0; j < order_; ++j) c_[j] = q31::coefficient(row[j], k);
    for (int j = 0; j < kControllerInputs; ++j) d_[j] = q31::coefficient(row[order_ + j], k);
    output_unit_ = real(q31::power_of_two(image.output_exponent + k - 2 * q31::kFractionBits));
  }

  // Row i of the system in scaled coordinates (i < order: state i's update [a'_i. b'_i.];
  // i = order: the output [c' d']), order + 2 values. check_coefficient_image() tests that
  // every such row is representable; configure() stores them.
  static constexpr int kRowLength = kMaxControllerOrder + kControllerInputs;
  static void scaled_row(const CoefficientImage& image, int i, double* row) {
    const int n = image.controller_order;
    const bool output_row = i == n;
    const int e = output_row ? image.output_exponent : image.state_exponent[i];
    for (int j = 0; j < n; ++j)
      row[j] = (output_row ? image.c[j] : image.a[i][j]) * q31::power_of_two(image.state_exponent[j] - e);
    for (int j = 0; j < kControllerInputs; ++j)
      row[n + j] = (output_row ? image.d[j] : image.b[i][j]) * q31::power_of_two(image.input_exponent[j] - e);
  }

  void reset() {
    for (int i = 0; i < order_; ++i) state_[i] = 0;
  }

  // Sets the state from values in the signal's units (bumpless transfer).
  void preset_state(const real* state) {
    for (int i = 0; i < order_; ++i) state_[i] = q31::from_real(state[i], state_scale_[i]);
  }

  real output(real desired_displacement, real filtered_measured_displacement) const {
    const QuantisedInputs& u = quantise(desired_displacement, filtered_measured_displacement);
    const std::int32_t u0 = u.desired, u1 = u.filtered;
    q31::Accumulator sum = q31::product(d_[0], u0) + q31::product(d_[1], u1);
    for (int i = 0; i < order_; ++i) sum += q31::product(c_[i], state_[i]);
    // The output leaves the controller as `real` straight from the accumulator, not rounded
    // to 32 bits first: its worst-case (l1) scale is far above its typical size (H-infinity:
    // 2^13 in for +-4 in inputs, at Nyquist), and a Q31 rounding at that scale would be the
    // largest error of the controller. The bound keeps |sum| < 2^62, so it cannot overflow.
    return real(static_cast<std::int64_t>(sum)) * output_unit_;
  }

  void commit(real desired_displacement, real filtered_measured_displacement) {
    const QuantisedInputs& u = quantise(desired_displacement, filtered_measured_displacement);
    const std::int32_t u0 = u.desired, u1 = u.filtered;
    std::int32_t next[kMaxControllerOrder];
    for (int i = 0; i < order_; ++i) {
      q31::Accumulator sum = q31::product(b_[i][0], u0) + q31::product(b_[i][1], u1);
      for (int j = 0; j < order_; ++j) sum += q31::product(a_[i][j], state_[j]);
      next[i] = q31::round_and_saturate(sum, state_shift_[i], saturations_);
    }
    for (int i = 0; i < order_; ++i) state_[i] = next[i];
  }

  int order() const { return order_; }
  real state(int i) const { return real(state_[i]) * state_unit_[i]; }
  // Results clipped since configure(): zero whenever the inputs stay inside the range the
  // host tool scaled for (host-tools/design/fixed_point_scaling.hpp); telemetry, not control.
  std::uint32_t saturations() const { return saturations_; }

 private:
  // The inputs in Q31. The tick passes commit() the inputs it gave output() unless the
  // supervisor altered the command (anti-windup), so the last conversion is kept and reused
  // when the values are bit-for-bit the same: it saves two of the four soft-float conversions
  // a tick on the M4F.
  struct QuantisedInputs {
    real desired_value, filtered_value;
    std::int32_t desired, filtered;
  };
  const QuantisedInputs& quantise(real desired, real filtered) const {
    if (!same_bits(desired, last_inputs_.desired_value) || !same_bits(filtered, last_inputs_.filtered_value)) {
      last_inputs_ = {desired, filtered, q31::from_real(desired, input_scale_[0]), q31::from_real(filtered, input_scale_[1])};
    }
    return last_inputs_;
  }
  static bool same_bits(real a, real b) { return std::memcmp(&a, &b, sizeof(real)) == 0; }

  std::int32_t a_[kMaxControllerOrder][kMaxControllerOrder]{};
  std::int32_t b_[kMaxControllerOrder][kControllerInputs]{};
  std::int32_t c_[kMaxControllerOrder]{};
  std::int32_t d_[kControllerInputs]{};
  int state_shift_[kMaxControllerOrder]{};
  real input_scale_[kControllerInputs]{};  // 2^(31 - u_j)
  real state_scale_[kMaxControllerOrder]{};
  real state_unit_[kMaxControllerOrder]{};  // 2^(e_i - 31)
  real output_unit_ = 0;  // 2^(e_y + k_y - 62): one unit of the output row's accumulator
  std::int32_t state_[kMaxControllerOrder]{};
  int order_ = 0;
  std::uint32_t saturations_ = 0;
  mutable QuantisedInputs last_inputs_{0, 0, 0, 0};
};

}  // namespace rths
