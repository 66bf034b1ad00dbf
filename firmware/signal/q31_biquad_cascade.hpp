#pragma once
#include <cstdint>

#include "firmware/coefficients/coefficient_image.hpp"
#include "firmware/core/real.hpp"
#include "firmware/signal/q31_format.hpp"
// The feedback filter in Q31 (the fixed-point build): the same direct form II transposed
// cascade as FloatingPointBiquadCascade. Every signal and state of the cascade shares the
// image's filter_exponent, which the host tool chose so that none of them can overflow for a
// measurement inside the input range (host-tools/design/fixed_point_scaling.hpp). Each
// section's coefficients share one exponent k (|a1| < 2 for a stable section, so k <= 1 for
// the usual filters); a state update is one 64-bit sum rounded once.
namespace rths {

class Q31BiquadCascade {
 public:
  void configure(const CoefficientImage& image) {
    sections_ = image.filter_sections;
    saturations_ = 0;
    input_scale_ = real(q31::power_of_two(q31::kFractionBits - image.filter_exponent));
    output_unit_ = real(q31::power_of_two(image.filter_exponent - q31::kFractionBits));
    for (int s = 0; s < sections_; ++s) {
      const BiquadCoefficients& c = image.feedback_filter[s];
      const double row[5] = {c.b0, c.b1, c.b2, c.a1, c.a2};
      const int k = q31::row_exponent(row, 5);
      Section& q = sections_q_[s];
      q.shift = q31::kFractionBits - k;
      q.b0 = q31::coefficient(c.b0, k);
      q.b1 = q31::coefficient(c.b1, k);
      q.b2 = q31::coefficient(c.b2, k);
      q.a1 = q31::coefficient(c.a1, k);
      q.a2 = q31::coefficient(c.a2, k);
      coefficients_[s] = c;
      state_[s][0] = state_[s][1] = 0;
    }
  }

  // As FloatingPointBiquadCascade::preset_steady_state, computed in `real` and then rounded
  // into the states.
  void preset_steady_state(real value) {
    for (int s = 0; s < sections_; ++s) {
      const BiquadCoefficients& c = coefficients_[s];
      const real gain = real((c.b0 + c.b1 + c.b2) / (1.0 + c.a1 + c.a2));
      const real output = gain * value;
      const real state1 = real(c.b2) * value - real(c.a2) * output;
      const real state0 = real(c.b1) * value - real(c.a1) * output + state1;
      state_[s][1] = q31::from_real(state1, input_scale_);
      state_[s][0] = q31::from_real(state0, input_scale_);
      value = output;
    }
  }

  real step(real input) {
    if (sections_ == 0) return input;  // F = 1 exactly
    std::int32_t signal = q31::from_real(input, input_scale_);
    for (int s = 0; s < sections_; ++s) {
      const Section& q = sections_q_[s];
      std::int32_t* w = state_[s];
      // A state enters the sum at the products' scale: w * 2^shift (|w| < 2^31, shift <= 31).
      const q31::Accumulator w0 = static_cast<q31::Accumulator>(static_cast<std::int64_t>(w[0])) << q.shift;
      const q31::Accumulator w1 = static_cast<q31::Accumulator>(static_cast<std::int64_t>(w[1])) << q.shift;
      const std::int32_t output = q31::round_and_saturate(q31::product(q.b0, signal) + w0, q.shift, saturations_);
      w[0] = q31::round_and_saturate(q31::product(q.b1, signal) - q31::product(q.a1, output) + w1, q.shift, saturations_);
      w[1] = q31::round_and_saturate(q31::product(q.b2, signal) - q31::product(q.a2, output), q.shift, saturations_);
      signal = output;
    }
    return real(signal) * output_unit_;
  }

  std::uint32_t saturations() const { return saturations_; }

 private:
  struct Section {
    std::int32_t b0, b1, b2, a1, a2;
    int shift;
  };
  Section sections_q_[kMaxFilterSections]{};
  BiquadCoefficients coefficients_[kMaxFilterSections]{};  // for the steady-state preset
  std::int32_t state_[kMaxFilterSections][2]{};
  real input_scale_ = 0;  // 2^(31 - filter_exponent)
  real output_unit_ = 0;
  int sections_ = 0;
  std::uint32_t saturations_ = 0;
};

}  // namespace rths
