#pragma once
#include <cmath>
#include <vector>

#include "firmware/coefficients/coefficient_image.hpp"
#include "host-tools/control_math/linear_system.hpp"
// How little lag any reference path can have once |x_m/x_d| is bounded above
// the band (issue 14's goal |x_m/x_d| <= 1.5 above 50 Hz, "noise not
// amplified").
//
// x_m/x_d = T R, with T the feedback's tracking (discrete_tracking: x_m(k)
// against x_d(k), so T = 1 is the floor of the tick) and R anything causal and
// stable before it: a prefilter, the adaptive stage at any fixed point. For the
// band's accuracy T R must be 1 there, so |R| = 1/|T| up to `band_hz`; above
// `cap_from_hz`, |T R| <= cap, so |R| <= cap/|T|, taken at its largest (the
// most lead a magnitude can buy), but never above `max_gain` (T falls to zero
// at Nyquist, where cap/|T| would ask an infinite gain; and a reference path
// that amplifies x_d tenfold above the band amplifies whatever rides on it);
// between them a raised-cosine blend. The minimum-phase R with that magnitude
// (control_math/minimum_phase.hpp) lags least of all R with it; the lag it
// still has beyond what T R = 1 needs, -arg(T) - arg(R), over w, is a lower
// bound on the lag beyond the floor of every reference path that meets both.
// Negative: lead to spare.
namespace rths::host {

struct ReferencePathLag {
  double hz = 0;
  double least_lag_ms = 0;         // beyond the floor; negative = lead to spare
  double reference_path_gain = 0;  // |R| there (1/|T| in the band)
};

struct ReferencePathBound {
  double band_hz = 0, cap_from_hz = 0, cap = 0, max_gain = 0;
  double gain_ceiling_from_hz = NAN;       // the lowest frequency where max_gain holds |R| (NAN: nowhere)
  std::vector<ReferencePathLag> at;        // empty when T is not finite somewhere on the grid
};

// For the image's feedback on `plant_zoh` at the image's rate. Throws
// std::invalid_argument when band_hz >= cap_from_hz or cap_from_hz reaches
// Nyquist.
ReferencePathBound least_reference_path_lag(const StateSpace& plant_zoh, const CoefficientImage& image, double period,
                                            double band_hz, double cap_from_hz, double cap, double max_gain,
                                            const std::vector<double>& at_hz);

}  // namespace rths::host
