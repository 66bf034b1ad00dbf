#include "host-tools/design/fixed_point_scaling.hpp"

#include <Eigen/Dense>
#include <cmath>
#include <stdexcept>
#include <string>

#include "firmware/signal/q31_format.hpp"

namespace rths::host {
namespace {

// Impulse responses are summed until they have decayed below this fraction of their peak
// (and then their remaining tail is below 1e-12 of the sum for any stable set that passed
// check_coefficient_image) or for at most kMaxTicks ticks.
constexpr double kDecayed = 1e-15;
constexpr int kMaxTicks = 1 << 22;
constexpr int kMinTicks = 64;

// The smallest e with bound <= 2^e, from the bound of `signal` (a name for the error).
int exponent_for(double bound, const std::string& signal) {
  if (!std::isfinite(bound)) throw std::invalid_argument(signal + ": worst-case bound is not finite (unstable set?)");
  if (bound <= 0) return q31::kMinSignalExponent;
  int e = q31::kMinSignalExponent;
  while (std::ldexp(1.0, e) < bound) {
    if (++e > q31::kMaxSignalExponent)
      throw std::invalid_argument(signal + ": worst-case bound " + std::to_string(bound) + " exceeds the Q31 range 2^" +
                                  std::to_string(q31::kMaxSignalExponent));
  }
  return e;
}

// l1 norms of the cascade's impulse response to its output and the largest over every
// section's two states and output, for a unit input (direct form II transposed, as the tick).
void filter_l1(const CoefficientImage& image, double& output_l1, double& largest_signal_l1) {
  const int sections = image.filter_sections;
  output_l1 = 1.0;
  largest_signal_l1 = 1.0;  // the input itself
  if (sections == 0) return;
  double state[kMaxFilterSections][2] = {};
  double sums[kMaxFilterSections][3] = {};
  double peak = 0;
  bool decayed = false;
  for (int k = 0; k < kMaxTicks; ++k) {
    double signal = k == 0 ? 1.0 : 0.0;
    double largest_now = 0;
    for (int s = 0; s < sections; ++s) {
      const BiquadCoefficients& c = image.feedback_filter[s];
      double* w = state[s];
      const double output = c.b0 * signal + w[0];
      w[0] = c.b1 * signal - c.a1 * output + w[1];
      w[1] = c.b2 * signal - c.a2 * output;
      sums[s][0] += std::fabs(output);
      sums[s][1] += std::fabs(w[0]);
      sums[s][2] += std::fabs(w[1]);
      largest_now = std::fmax(largest_now, std::fmax(std::fabs(output), std::fmax(std::fabs(w[0]), std::fabs(w[1]))));
      signal = output;
    }
    peak = std::fmax(peak, largest_now);
    if (k > kMinTicks && largest_now <= kDecayed * peak) {
      decayed = true;
      break;
    }
  }
  // A bound from a response cut off before it decayed is no bound (a pole near the unit circle).
  if (!decayed) throw std::invalid_argument("fixed-point scaling: the feedback filter's impulse response has not decayed in " +
                                            std::to_string(kMaxTicks) + " ticks");
  output_l1 = sums[sections - 1][0];
  for (int s = 0; s < sections; ++s)
    for (double sum : sums[s]) largest_signal_l1 = std::fmax(largest_signal_l1, sum);
}

}  // namespace

FixedPointBounds fixed_point_bounds(const CoefficientImage& image, double displacement_range) {
  FixedPointBounds bounds;
  double largest_filter_l1 = 1.0;
  filter_l1(image, bounds.filter_l1_gain, largest_filter_l1);
  const double input_full_scale[kControllerInputs] = {std::ldexp(1.0, image.input_exponent[0]),
                                                      std::ldexp(1.0, image.input_exponent[1])};
  bounds.filter_signal_bound = largest_filter_l1 * std::ldexp(1.0, exponent_for(displacement_range, "displacement range"));

  const int n = image.controller_order;
  Eigen::MatrixXd a(n, n), b(n, kControllerInputs);
  Eigen::RowVectorXd c(n);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) a(i, j) = image.a[i][j];
    for (int j = 0; j < kControllerInputs; ++j) b(i, j) = image.b[i][j];
    c(i) = image.c[i];
  }
  // Impulse responses of every state and of the output, one input at a time.
  Eigen::VectorXd state_bounds = Eigen::VectorXd::Zero(n);
  bounds.output_bound = 0;
  for (int j = 0; j < kControllerInputs; ++j) {
    Eigen::VectorXd state_l1 = Eigen::VectorXd::Zero(n);
    double output_l1 = std::fabs(image.d[j]);
    Eigen::VectorXd x = b.col(j);  // the state one tick after the impulse
    double peak = 0;
    bool decayed = n == 0;
    double previous_size = 0, ratio = 0, previous_ratio = 0;
    for (int k = 1; k < kMaxTicks && n > 0; ++k) {
      state_l1 += x.cwiseAbs();
      output_l1 += std::fabs(c.dot(x));
      const double size = x.cwiseAbs().maxCoeff();
      peak = std::fmax(peak, size);
      if (k > kMinTicks && size <= kDecayed * peak) {
        decayed = true;
        break;
      }
      previous_ratio = ratio;
      ratio = previous_size > 0 ? size / previous_size : 0;
      previous_size = size;
      x = a * x;
    }
    // A leaky integrator (integral action, integrator_leak_s up to 1800 s) decays over hundreds
    // of millions of ticks. Long before kMaxTicks every other mode has died out and the response
    // is that one real mode: x(k+1) = ratio x(k) in every element, so the rest of the sum is the
    // geometric tail |x| ratio / (1 - ratio), exactly. Taken only when the ratio is steady to
    // 1e-9 over the last ticks and below 1; otherwise (a slow complex pair, or no decay) no bound.
    if (!decayed && ratio > 0 && ratio < 1 && std::fabs(ratio - previous_ratio) <= 1e-9 * ratio) {
      const double tail = 1.0 / (1.0 - ratio);  // x is already one tick on: sum_{j>=0} ratio^j
      state_l1 += x.cwiseAbs() * tail;
      output_l1 += std::fabs(c.dot(x)) * tail;
      decayed = true;
    }
    if (!decayed)
      throw std::invalid_argument("fixed-point scaling: the controller's impulse response has not decayed in " +
                                  std::to_string(kMaxTicks) + " ticks");
    state_bounds += state_l1 * input_full_scale[j];
    bounds.output_bound += output_l1 * input_full_scale[j];
  }
  bounds.state_bounds.assign(state_bounds.data(), state_bounds.data() + n);
  return bounds;
}

void scale_for_fixed_point(CoefficientImage& image, double displacement_range) {
  if (!(displacement_range > 0)) throw std::invalid_argument("fixed-point scaling: the displacement range must be positive");
  double filter_gain = 1.0, largest_filter_l1 = 1.0;
  filter_l1(image, filter_gain, largest_filter_l1);
  const int range_exponent = exponent_for(displacement_range, "displacement range");
  image.input_exponent[0] = static_cast<std::int8_t>(range_exponent);
  image.input_exponent[1] = static_cast<std::int8_t>(exponent_for(filter_gain * displacement_range, "filtered displacement"));
  image.filter_exponent = static_cast<std::int8_t>(
      exponent_for(largest_filter_l1 * std::ldexp(1.0, range_exponent), "feedback filter signals"));
  const FixedPointBounds bounds = fixed_point_bounds(image, displacement_range);
  for (int i = 0; i < image.controller_order; ++i) {
    // A state that no input reaches keeps the input's scale (its row must stay representable).
    const double bound = bounds.state_bounds[i] > 0 ? bounds.state_bounds[i] : displacement_range;
    image.state_exponent[i] = static_cast<std::int8_t>(exponent_for(bound, "controller state " + std::to_string(i)));
  }
  image.output_exponent = static_cast<std::int8_t>(exponent_for(bounds.output_bound, "controller output"));
  image.flags |= kFlagFixedPointScaled;
}

}  // namespace rths::host
