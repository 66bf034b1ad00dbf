#pragma once
#include <vector>

#include "host-tools/design/polynomial.hpp"
// Fitting a continuous transfer function b(s)/a(s) (n poles, m zeros) to a sampled
// command/displacement record, as the thesis identified G(s) from a 0-10 Hz chirp.
//
// The record must start and end at rest (e.g. a chirp faded out and followed by a second or two
// of zero command): then the DFTs of the finite records satisfy Y = G_zoh U exactly, with no
// leakage from a truncated transient.
// 1. Empirical frequency response at F frequencies in the excited band: Y(w)/U(w) from direct
//    DFT sums of the records, corrected for the zero-order hold of the command
//    (H_d = G(jw) sinc(wT/2) e^(-jwT/2) for a staircase input), weighted by |U(w)|^2.
// 2. Levy's linearised least squares a(jw) H - b(jw) ~ 0 with a monic a, then Sanathanan-
//    Koerner iterations (weights 1/|a_prev(jw)|^2) until the coefficients settle; the
//    frequency axis is scaled by the band's upper edge for conditioning.
namespace rths::host {

inline constexpr double kMostSampleRateHz = 1e6;
inline constexpr int kMostFitPoles = 12;
// A fit whose weighted relative error over the band is this or more explains less than half of
// the measured response: `rths identify` refuses it rather than print a model.
inline constexpr double kMostUsefulFitError = 0.5;

struct FitOptions {
  int poles = 4;
  int zeros = 0;
  double band_low_hz = 0.2;
  double band_high_hz = 10.0;
  int frequencies = 200;
  int iterations = 30;
};

struct FitResult {
  Polynomial numerator, denominator;  // denominator monic, highest power first
  double relative_error = 0;          // weighted RMS of |G_fit - H| / |H| over the band
  int iterations = 0;
};

// Throws std::invalid_argument for records of unequal length, too short, non-finite, or a band
// outside (0, Nyquist).
FitResult fit_transfer_function(const std::vector<double>& command, const std::vector<double>& displacement,
                                double sample_rate_hz, const FitOptions& options);

}  // namespace rths::host
