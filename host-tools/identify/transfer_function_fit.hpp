#pragma once
#include <cmath>
#include <complex>
#include <vector>

#include "host-tools/control_math/polynomial.hpp"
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
inline constexpr int kMostFitPoles = 20;  // as rths identify --orders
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

struct BandError {
  double low_hz, high_hz;
  double relative_error;  // weighted RMS of |G_fit - H| / |H| over this part of the band
};

struct FitResult {
  Polynomial numerator, denominator;  // denominator monic, highest power first
  double relative_error = 0;          // weighted RMS of |G_fit - H| / |H| over the band
  int iterations = 0;
  std::vector<std::complex<double>> poles;
  bool stable = false;                // every pole strictly in the left half-plane
  std::vector<BandError> band_errors; // the band in four log-equal parts
  double validation_error = NAN;      // at the held-out frequencies (select_model_order)
};

// Throws std::invalid_argument for records of unequal length, too short, non-finite, or a band
// outside (0, Nyquist).
FitResult fit_transfer_function(const std::vector<double>& command, const std::vector<double>& displacement,
                                double sample_rate_hz, const FitOptions& options);

// The band where the command has energy: from the lowest to the highest frequency at which the
// command's spectrum |U(f)|^2 is within 30 dB of its peak (searched from 2/duration to 0.45 fs
// on a logarithmic grid), so a 0-10 Hz chirp gives about 0.2-10 Hz and a 0-100 Hz one 0.2-100.
void band_with_energy(const std::vector<double>& command, double sample_rate_hz, double& low_hz, double& high_hz);

// Model order by validation error. The empirical response is split in two interleaved halves
// of the frequency grid: each order from min_poles to max_poles (zeros as in options) is
// fitted on the even points and judged on the odd ones. The chosen order is the smallest one
// whose fit is stable and whose validation error is within 5 % of the best stable fit's; the
// chosen model is then refitted on all points. `candidates` gets every order's fit (unstable
// ones included, flagged). Throws std::runtime_error when no order gives a stable fit.
struct OrderSelection {
  FitResult chosen;
  int chosen_poles = 0;
  std::vector<FitResult> candidates;
  std::vector<int> candidate_poles;
};
OrderSelection select_model_order(const std::vector<double>& command, const std::vector<double>& displacement,
                                  double sample_rate_hz, const FitOptions& options, int min_poles, int max_poles);

}  // namespace rths::host
