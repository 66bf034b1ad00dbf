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

}  // namespace

AdaptiveEquilibrium adaptive_equilibrium(const StateSpace& tracking, const std::vector<double>& desired,
                                         const TrackingAdaptation& bounds, const ModeWeighting& weighting) {
  AdaptiveEquilibrium e;
  const std::vector<double> measured = respond(tracking, desired);
  // Both sides through the stage's weighting W (a linear model filtered on both sides is the
  // same model).
  const std::vector<double> weighted_desired = weighted(weighting, desired);
  const std::vector<double> weighted_measured = weighted(weighting, measured);
  // Normal equations of W x_m(k) = g0 W u(k-1) + g1 (W u(k-1) - W u(k-2)) (W = 1 without weighting).
  double s00 = 0, s01 = 0, s11 = 0, t0 = 0, t1 = 0;
  for (std::size_t k = 2; k < desired.size(); ++k) {
    const double gain_regressor = weighted_desired[k - 1];
    const double difference_regressor = weighted_desired[k - 1] - weighted_desired[k - 2];
    s00 += gain_regressor * gain_regressor;
    s01 += gain_regressor * difference_regressor;
    s11 += difference_regressor * difference_regressor;
    t0 += gain_regressor * weighted_measured[k];
    t1 += difference_regressor * weighted_measured[k];
  }
  // The stage's cost: the plain model error plus 2^kModeWeightExponent times the weighted one
  // (the weighted one alone is above; without weighting there is no weighted part).
  if (weighting.enabled) {
    const double weight = double(1u << AdaptiveTracking::kModeWeightExponent);
    s00 *= weight, s01 *= weight, s11 *= weight, t0 *= weight, t1 *= weight;
    for (std::size_t k = 2; k < desired.size(); ++k) {
      const double gain_regressor = desired[k - 1];
      const double difference_regressor = desired[k - 1] - desired[k - 2];
      s00 += gain_regressor * gain_regressor;
      s01 += gain_regressor * difference_regressor;
      s11 += difference_regressor * difference_regressor;
      t0 += gain_regressor * measured[k];
      t1 += difference_regressor * measured[k];
    }
  }
  const double determinant = s00 * s11 - s01 * s01;
  if (!(determinant > 1e-12 * s00 * s11)) return e;  // no excitation: the stage stays at (1, 0)
  e.model_gain = (t0 * s11 - t1 * s01) / determinant;
  e.model_difference_gain = (s00 * t1 - s01 * t0) / determinant;
  const double amplitude_bound = bounds.amplitude_bound_percent / 100.0;
  const double lead_bound = bounds.lead_bound_sixteenths / 16.0;
  const double gain = std::clamp(e.model_gain, 1 / (1 + amplitude_bound), 1 / (1 - amplitude_bound));
  e.amplitude = std::clamp(1 / gain, 1 - amplitude_bound, 1 + amplitude_bound);
  const double lead = -e.model_difference_gain * e.amplitude * e.amplitude;
  e.lead_ticks = std::clamp(lead, -lead_bound, lead_bound);
  e.at_bound = gain != e.model_gain || lead != e.lead_ticks;
  return e;
}

std::vector<double> sinusoid(double hz, double sample_rate_hz, std::size_t ticks) {
  std::vector<double> x(ticks);
  for (std::size_t k = 0; k < ticks; ++k) x[k] = std::sin(2 * M_PI * hz * double(k) / sample_rate_hz);
  return x;
}

CoefficientImage with_frozen_adaptation(const CoefficientImage& image, double amplitude, double lead_ticks) {
  StateSpace prefilter;  // state: x_d of the last tick
  prefilter.a = Eigen::MatrixXd::Zero(1, 1);
  prefilter.b = Eigen::MatrixXd::Ones(1, 1);
  prefilter.c = Eigen::MatrixXd::Constant(1, 1, -lead_ticks);
  prefilter.d = Eigen::MatrixXd::Constant(1, 1, amplitude + lead_ticks);
  CoefficientImage linear = image;
  linear.flags &= ~kFlagAdaptiveTracking;
  linear.adaptation = TrackingAdaptation{};
  return with_reference_prefilter(linear, prefilter);
}

}  // namespace rths::host
