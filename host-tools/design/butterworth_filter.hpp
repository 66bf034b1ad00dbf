#pragma once
#include <vector>

#include "firmware/coefficients/coefficient_image.hpp"
#include "host-tools/control_math/linear_system.hpp"
// The unity-gain Butterworth low-pass of the feedback path, F(s), and its discrete form F(z)
// as biquads for the coefficient image.
//
// Analog prototype: poles p_k = wc exp(j pi (2k + n + 1) / 2n), k = 0..n-1. Each conjugate
// pair is one section wc^2 / (s^2 + 2 sin(theta) wc s + wc^2); an odd order adds wc/(s + wc).
// Discretised section by section with the bilinear transform pre-warped at the cut-off
// (k = wc / tan(wc T/2)), which keeps the -3 dB point exactly at the cut-off and the DC gain
// exactly one. For order 2 this gives the closed form (K = tan(pi fc / fs)):
//   b0 = K^2 / (1 + sqrt2 K + K^2), b1 = 2 b0, b2 = b0,
//   a1 = 2 (K^2 - 1) / (1 + sqrt2 K + K^2), a2 = (1 - sqrt2 K + K^2) / (1 + sqrt2 K + K^2).
namespace rths::host {

struct ButterworthFilter {
  int order = 0;  // 0: no filter (F = 1)
  double cutoff_hz = 0;
  std::vector<BiquadCoefficients> sections;  // discrete, for the image
  StateSpace continuous;                      // F(s)
  StateSpace discrete;                        // F(z) as the tick runs it (DF-II transposed cascade)
};

// Throws std::invalid_argument naming the problem (order outside 0..2*kMaxFilterSections,
// cut-off not in (0, Nyquist)).
ButterworthFilter design_butterworth(int order, double cutoff_hz, double sample_rate_hz);

// The state-space form of a biquad cascade exactly as firmware/signal/biquad_cascade.hpp runs it.
StateSpace biquad_cascade_system(const BiquadCoefficients* sections, int count);

}  // namespace rths::host
