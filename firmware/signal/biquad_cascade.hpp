#pragma once
#include "firmware/coefficients/coefficient_image.hpp"
#include "firmware/core/real.hpp"
// The feedback filter F(z) of the tick: a cascade of second-order sections in direct form II
// transposed (two states a section; the form with the best round-off for a fixed word length
// short of a lattice, and the usual one for a Q-format port: q31_biquad_cascade.hpp).
// `Scalar` is the arithmetic (tests compare float against double on the host).
namespace rths {

template <class Scalar>
class FloatingPointBiquadCascade {
 public:
  // Takes the coefficients (already validated) and clears the state.
  void configure(const CoefficientImage& image) {
    sections_ = image.filter_sections;
    for (int s = 0; s < sections_; ++s) {
      const BiquadCoefficients& c = image.feedback_filter[s];
      coefficients_[s] = {Scalar(c.b0), Scalar(c.b1), Scalar(c.b2), Scalar(c.a1), Scalar(c.a2)};
      state_[s][0] = state_[s][1] = Scalar(0);
    }
  }

  // Sets the states so that a constant input `value` gives the constant output that the
  // cascade's DC gain implies: switching a filter in with its steady state avoids a jump.
  void preset_steady_state(Scalar value) {
    for (int s = 0; s < sections_; ++s) {
      const Section& c = coefficients_[s];
      const Scalar gain = (c.b0 + c.b1 + c.b2) / (Scalar(1) + c.a1 + c.a2);
      const Scalar output = gain * value;
      // DF-II transposed at rest: y = b0 x + s0, s0 = b1 x - a1 y + s1, s1 = b2 x - a2 y
      state_[s][1] = c.b2 * value - c.a2 * output;
      state_[s][0] = c.b1 * value - c.a1 * output + state_[s][1];
      value = output;
    }
  }

  Scalar step(Scalar input) {
    Scalar signal = input;
    for (int s = 0; s < sections_; ++s) {
      const Section& c = coefficients_[s];
      Scalar* w = state_[s];
      const Scalar output = c.b0 * signal + w[0];
      w[0] = c.b1 * signal - c.a1 * output + w[1];
      w[1] = c.b2 * signal - c.a2 * output;
      signal = output;
    }
    return signal;
  }

 private:
  struct Section {
    Scalar b0, b1, b2, a1, a2;
  };
  Section coefficients_[kMaxFilterSections]{};
  Scalar state_[kMaxFilterSections][2]{};
  int sections_ = 0;
};

// The cascade in the tick's arithmetic type (double, or float in the single-precision build).
using BiquadCascade = FloatingPointBiquadCascade<real>;

}  // namespace rths
