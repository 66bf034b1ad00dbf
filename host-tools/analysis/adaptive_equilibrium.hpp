#pragma once
#include <vector>

#include "firmware/coefficients/coefficient_image.hpp"
#include "firmware/signal/mode_weighting.hpp"
#include "host-tools/control_math/linear_system.hpp"
// Where the firmware's adaptive amplitude and lead stage (firmware/signal/adaptive_tracking.hpp)
// settles on a linear plant, and the loop it then runs, so that `rths analyze` can analyse an
// adaptive set as the linear loop it converges to (issue 14).
//
// The stage fits x_m(k) = g0 r(k-1) + g1 (r(k-1) - r(k-2)) to the tracking loop T of the image's
// linear part by least squares over the signal it sees, and applies amplitude = 1 / g0,
// lead = -g1 / g0^2 (each clamped to the image's bounds). For a linear T the fit does not depend
// on the correction it feeds (T is between r and x_m either way), so the equilibrium is the
// least-squares fit of T driven by the desired displacement itself: computed here in closed form
// (the 2x2 normal equations), an independent computation of what the firmware's gradient steps
// approach tick by tick.
namespace rths::host {

struct AdaptiveEquilibrium {
  double model_gain = 1, model_difference_gain = 0;  // g0, g1
  double amplitude = 1, lead_ticks = 0;              // applied (clamped to the image's bounds)
  bool at_bound = false;
  // The split stage (kFlagAdaptiveModeBand): the pair fitted in the band at the mode alone
  // (the pair above is then the plain fit's).
  bool mode_band = false;
  double mode_model_gain = 1, mode_model_difference_gain = 0;
  double mode_amplitude = 1, mode_lead_ticks = 0;
};

// The fit for the desired-displacement sequence `desired` (x_d(k+1) given at tick k) through T
// (reference_prefilter.hpp's tracking_transfer: x_d(k+1) in tick k -> x_m(k)), both sides
// weighted as the firmware's stage weights them (mode_weighting.hpp; the default: not at all).
// With `band` enabled (a split set: mode_weighting(..., kModeBandDamping)) the two fits of the
// split stage instead: the plain one, and the one through `band` alone.
AdaptiveEquilibrium adaptive_equilibrium(const StateSpace& tracking, const std::vector<double>& desired,
                                         const TrackingAdaptation& bounds, const ModeWeighting& weighting = {},
                                         const ModeWeighting& band = {});

// The split stage's band-pass for a set (mode_weighting(hz, period, kModeBandDamping)) when the
// set asks for the split (kFlagAdaptiveModeBand), else none: what the firmware's tick configures.
ModeWeighting mode_band_of(const CoefficientImage& image, double mode_hz, double period);

// A sinusoid at `hz` for `ticks` ticks: the signal of a free vibration at the structure's mode,
// for an analysis without a ground-motion record.
std::vector<double> sinusoid(double hz, double sample_rate_hz, std::size_t ticks);

// The image with the stage frozen at (amplitude, lead): r = amplitude x_d + lead (x_d - x_d z^-1)
// merged in front of the controller's desired input as a one-state prefilter, the adaptive flag
// and its parameters cleared (a linear set, which every analysis of this project can take).
CoefficientImage with_frozen_adaptation(const CoefficientImage& image, double amplitude, double lead_ticks);

// The split stage frozen: r = amplitude x_d + lead D x_d + alpha y + beta D y, y = W_b x_d, with
// alpha, beta from the two pairs as the firmware makes them (mode_band_correction): a three-state
// prefilter (x_d of the last tick and W_b's two states).
CoefficientImage with_frozen_mode_band(const CoefficientImage& image, double amplitude, double lead_ticks,
                                       double mode_amplitude, double mode_lead_ticks, const ModeWeighting& band);

// The image with the stage at `e` (either kind), for the linear analyses.
CoefficientImage with_frozen_equilibrium(const CoefficientImage& image, const AdaptiveEquilibrium& e,
                                         const ModeWeighting& band);

}  // namespace rths::host
