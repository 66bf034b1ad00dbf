#include "host-tools/design/model_based_feedforward.hpp"
#include "host-tools/design/fixed_point_scaling.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "host-tools/design/butterworth_filter.hpp"
#include "host-tools/control_math/linear_system.hpp"

namespace rths::host {

CoefficientImage make_model_based_feedforward_image(const FeedforwardParameters& p, std::uint32_t sample_rate_hz) {
  const Polynomial numerator = trim_leading_zeros(p.model_numerator);
  const Polynomial denominator = trim_leading_zeros(p.model_denominator);
  if (numerator.size() != 1 || numerator[0] == 0.0 || !std::isfinite(numerator[0]))
    throw std::invalid_argument("model.numerator: must be one non-zero constant (an all-pole model)");
  for (double c : denominator)
    if (!std::isfinite(c)) throw std::invalid_argument("model.denominator: has a non-finite coefficient");
  const int n = degree(denominator);
  if (n < 1) throw std::invalid_argument("model.denominator: must have degree at least 1");
  const double period = 1.0 / sample_rate_hz;
  // sum_i (a_i / b0) D^i with D = (1 - z^-1)/T, expanded in powers of z^-1: h_0 ... h_n.
  std::vector<double> taps(n + 1, 0.0);
  Polynomial difference_power{1.0};  // (1 - q)^i in powers of q = z^-1, lowest first
  for (int i = 0; i <= n; ++i) {
    const double coefficient = denominator[n - i] / numerator[0] / std::pow(period, i);
    for (std::size_t j = 0; j < difference_power.size(); ++j) taps[j] += coefficient * difference_power[j];
    Polynomial next(difference_power.size() + 1, 0.0);
    for (std::size_t j = 0; j < difference_power.size(); ++j) {
      next[j] += difference_power[j];
      next[j + 1] -= difference_power[j];
    }
    difference_power = next;
  }
  // FIR as state space: state j = x_d input delayed j+1 ticks.
  StateSpace fir;
  fir.a = Eigen::MatrixXd::Zero(n, n);
  for (int j = 1; j < n; ++j) fir.a(j, j - 1) = 1;
  fir.b = Eigen::MatrixXd::Zero(n, 1);
  fir.b(0, 0) = 1;
  fir.c = Eigen::MatrixXd(1, n);
  for (int j = 0; j < n; ++j) fir.c(0, j) = taps[j + 1];
  fir.d = Eigen::MatrixXd::Constant(1, 1, taps[0]);
  StateSpace total = fir;
  if (p.low_pass_order > 0) {
    ButterworthFilter low_pass;
    try {
      low_pass = design_butterworth(p.low_pass_order, p.low_pass_hz, sample_rate_hz);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(std::string("low_pass: ") + e.what());
    }
    total = series(fir, low_pass.discrete);
  }
  if (total.states() > kMaxControllerOrder)
    throw std::invalid_argument("model.denominator: model order plus low-pass order exceeds the image's " +
                                std::to_string(kMaxControllerOrder) + " states");
  CoefficientImage image = make_inner_loop_only_image(sample_rate_hz);
  image.strategy = static_cast<std::uint16_t>(TrackingStrategy::model_based_feedforward);
  image.controller_order = static_cast<std::uint16_t>(total.states());
  for (int i = 0; i < total.states(); ++i) {
    for (int j = 0; j < total.states(); ++j) image.a[i][j] = total.a(i, j);
    image.b[i][0] = total.b(i, 0);
    image.b[i][1] = 0;
    image.c[i] = total.c(0, i);
  }
  image.d[0] = total.d(0, 0);
  image.d[1] = 0;
  try {
    scale_for_fixed_point(image);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string("model: the feed-forward of this model has no Q31 scaling (") + e.what() +
                                "); check the model's coefficients and their scale");
  }
  seal_coefficient_image(image);
  return image;
}

}  // namespace rths::host
