#include "host-tools/analysis/adaptive_equilibrium.hpp"

#include <algorithm>
#include <cmath>

#include "firmware/signal/adaptive_tracking.hpp"
#include "host-tools/design/reference_prefilter.hpp"

namespace rths::host {
namespace {

// y(k) of a single-input discrete system for u(k), from rest.
std::vector<double> respond(const StateSpace& s, const std::vector<double>& input) {
  std::vector<double> out(input.size(), 0.0);
  Eigen::VectorXd state = Eigen::VectorXd::Zero(s.states());
  for (std::size_t k = 0; k < input.size(); ++k) {
    out[k] = s.c.row(0).dot(state) + s.d(0, 0) * input[k];
    state = s.a * state + s.b.col(0) * input[k];
  }
  return out;
}

std::vector<double> weighted(const ModeWeighting& weighting, const std::vector<double>& signal) {
  ModeWeightingFilter<double> filter;
  filter.configure(weighting);
  std::vector<double> out(signal.size());
  if (!signal.empty()) filter.start_at(signal.front());
  for (std::size_t k = 0; k < signal.size(); ++k) out[k] = filter.step(signal[k]);
  return out;
}

// The sums of the normal equations of x_m(k) = g0 u(k-1) + g1 (u(k-1) - u(k-2)), each term
// times `weight` (a power of two: the scaling is exact).
struct NormalEquations {
  double s00 = 0, s01 = 0, s11 = 0, t0 = 0, t1 = 0;
  void add(const std::vector<double>& input, const std::vector<double>& output, double weight) {
    for (std::size_t k = 2; k < input.size(); ++k) {
      const double gain_regressor = input[k - 1];
      const double difference_regressor = input[k - 1] - input[k - 2];
      s00 += weight * gain_regressor * gain_regressor;
      s01 += weight * gain_regressor * difference_regressor;
      s11 += weight * difference_regressor * difference_regressor;
      t0 += weight * gain_regressor * output[k];
      t1 += weight * difference_regressor * output[k];
    }
  }
};

// The normal equations solved and the inverse clamped as the firmware clamps it: false when the
// signal gives no excitation (the stage then stays at (1, 0)).
bool solve_pair(const NormalEquations& normal, const TrackingAdaptation& bounds, double& gain, double& difference_gain,
                double& amplitude, double& lead_ticks, bool& at_bound) {
  const double s00 = normal.s00, s01 = normal.s01, s11 = normal.s11, t0 = normal.t0, t1 = normal.t1;
  const double determinant = s00 * s11 - s01 * s01;
  if (!(determinant > 1e-12 * s00 * s11)) return false;  // the outputs keep their (1, 0)
  gain = (t0 * s11 - t1 * s01) / determinant;
  difference_gain = (s00 * t1 - s01 * t0) / determinant;
  const double amplitude_bound = bounds.amplitude_bound_percent / 100.0;
  const double lead_bound = bounds.lead_bound_sixteenths / 16.0;
  const double clamped_gain = std::clamp(gain, 1 / (1 + amplitude_bound), 1 / (1 - amplitude_bound));
  amplitude = std::clamp(1 / clamped_gain, 1 - amplitude_bound, 1 + amplitude_bound);
  const double lead = -difference_gain * amplitude * amplitude;
  lead_ticks = std::clamp(lead, -lead_bound, lead_bound);
  at_bound = at_bound || clamped_gain != gain || lead != lead_ticks;
  return true;
}

// A frozen stage's prefilter merged in front of the controller, the stage's flags and parameters
// cleared: the linear set every analysis takes.
CoefficientImage as_linear_set(const CoefficientImage& image, const StateSpace& prefilter) {
  CoefficientImage linear = image;
  linear.flags &= ~(kFlagAdaptiveTracking | kFlagAdaptiveModeBand);
  linear.adaptation = TrackingAdaptation{};
  return with_reference_prefilter(linear, prefilter);
}

}  // namespace

AdaptiveEquilibrium adaptive_equilibrium(const StateSpace& tracking, const std::vector<double>& desired,
                                         const TrackingAdaptation& bounds, const ModeWeighting& weighting,
                                         const ModeWeighting& band) {
  AdaptiveEquilibrium e;
  const std::vector<double> measured = respond(tracking, desired);
  if (band.enabled) {
    // The split stage: the plain fit for the quasi-static pair, the band's alone for the mode pair.
    e.mode_band = true;
    NormalEquations plain, in_band;
    plain.add(desired, measured, 1);
    in_band.add(weighted(band, desired), weighted(band, measured), 1);
    solve_pair(plain, bounds, e.model_gain, e.model_difference_gain, e.amplitude, e.lead_ticks, e.at_bound);
    solve_pair(in_band, bounds, e.mode_model_gain, e.mode_model_difference_gain, e.mode_amplitude, e.mode_lead_ticks,
               e.at_bound);
    return e;
  }
  // The stage's cost: the plain model error plus 2^kModeWeightExponent times the same model's
  // error with both sides through the stage's weighting W (a linear model filtered on both sides
  // is the same model).
  NormalEquations normal;
  if (weighting.enabled)
    normal.add(weighted(weighting, desired), weighted(weighting, measured),
               double(1u << AdaptiveTracking::kModeWeightExponent));
  normal.add(desired, measured, 1);
  solve_pair(normal, bounds, e.model_gain, e.model_difference_gain, e.amplitude, e.lead_ticks, e.at_bound);
  return e;
}

ModeWeighting mode_band_of(const CoefficientImage& image, double mode_hz, double period) {
  if ((image.flags & kFlagAdaptiveTracking) == 0 || (image.flags & kFlagAdaptiveModeBand) == 0) return {};
  return mode_weighting(mode_hz, period, kModeBandDamping);
}

std::vector<double> sinusoid(double hz, double sample_rate_hz, std::size_t ticks) {
  std::vector<double> x(ticks);
  for (std::size_t k = 0; k < ticks; ++k) x[k] = std::sin(2 * M_PI * hz * double(k) / sample_rate_hz);
  return x;
}

CoefficientImage with_frozen_mode_band(const CoefficientImage& image, double amplitude, double lead_ticks,
                                       double mode_amplitude, double mode_lead_ticks, const ModeWeighting& band) {
  const ModeBandCorrection m = mode_band_correction(band);
  const double amplitude_difference = mode_amplitude - amplitude, lead_difference = mode_lead_ticks - lead_ticks;
  const double alpha = m.alpha_per_amplitude * amplitude_difference + m.alpha_per_lead * lead_difference;
  const double beta = m.beta_per_amplitude * amplitude_difference + m.beta_per_lead * lead_difference;
  // States [x_d(k), W_b's in-phase and quadrature states]; input x_d(k+1). W_b's output this tick
  // is rs i + rc q (of the states before the step), the last tick's is q.
  const double cosine = band.rotation_cosine, sine = band.rotation_sine, input_gain = band.input_gain;
  StateSpace prefilter;
  prefilter.a = Eigen::MatrixXd::Zero(3, 3);
  prefilter.a(1, 0) = -input_gain;
  prefilter.a(1, 1) = cosine;
  prefilter.a(1, 2) = -sine;
  prefilter.a(2, 1) = sine;
  prefilter.a(2, 2) = cosine;
  prefilter.b = Eigen::MatrixXd::Zero(3, 1);
  prefilter.b(0, 0) = 1;
  prefilter.b(1, 0) = input_gain;
  prefilter.c = Eigen::MatrixXd::Zero(1, 3);
  prefilter.c(0, 0) = -lead_ticks;
  prefilter.c(0, 1) = (alpha + beta) * sine;
  prefilter.c(0, 2) = (alpha + beta) * cosine - beta;
  prefilter.d = Eigen::MatrixXd::Constant(1, 1, amplitude + lead_ticks);
  return as_linear_set(image, prefilter);
}

CoefficientImage with_frozen_equilibrium(const CoefficientImage& image, const AdaptiveEquilibrium& e,
                                         const ModeWeighting& band) {
  if (e.mode_band)
    return with_frozen_mode_band(image, e.amplitude, e.lead_ticks, e.mode_amplitude, e.mode_lead_ticks, band);
  return with_frozen_adaptation(image, e.amplitude, e.lead_ticks);
}

CoefficientImage with_frozen_adaptation(const CoefficientImage& image, double amplitude, double lead_ticks) {
  StateSpace prefilter;  // state: x_d of the last tick
  prefilter.a = Eigen::MatrixXd::Zero(1, 1);
  prefilter.b = Eigen::MatrixXd::Ones(1, 1);
  prefilter.c = Eigen::MatrixXd::Constant(1, 1, -lead_ticks);
  prefilter.d = Eigen::MatrixXd::Constant(1, 1, amplitude + lead_ticks);
  return as_linear_set(image, prefilter);
}

}  // namespace rths::host
