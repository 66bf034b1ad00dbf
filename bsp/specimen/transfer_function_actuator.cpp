#include "bsp/specimen/transfer_function_actuator.hpp"

#include "bsp/specimen/matrix_exponential.hpp"
#include "firmware/core/value_checks.hpp"

namespace rths {
namespace {

// A power of two near a0^(1/n), found without libm so that every board computes the same one;
// 0 when a0 is not finite. A finite double lies within 2^-1074 .. 2^1024, so the halvings and
// doublings are bounded by kMostBinaryExponentSteps: a value outside that (an infinity that a
// tiny leading coefficient made of a0) can never spin them.
constexpr int kMostBinaryExponentSteps = 1100;

double power_of_two_scale(double a0, int n) {
  if (!is_finite(a0)) return 0.0;
  double mantissa = magnitude(a0);
  if (mantissa == 0.0) return 1.0;
  int exponent = 0;  // mantissa ~ 2^exponent
  for (int step = 0; mantissa >= 2.0; ++step) {
    if (step == kMostBinaryExponentSteps) return 0.0;
    mantissa *= 0.5;
    ++exponent;
  }
  for (int step = 0; mantissa < 1.0; ++step) {
    if (step == kMostBinaryExponentSteps) return 0.0;
    mantissa *= 2.0;
    --exponent;
  }
  const int root = exponent >= 0 ? (exponent + n / 2) / n : -((-exponent + n / 2) / n);
  double scale = 1.0;
  for (int i = 0; i < (root < 0 ? -root : root); ++i) scale = root < 0 ? scale * 0.5 : scale * 2.0;
  return scale;
}

}  // namespace

Status TransferFunctionActuator::configure(const TransferFunction& plant, double period) {
  const int n = plant.denominator_degree;
  const int m = plant.numerator_degree;
  if (n < 1 || n > kMaxPlantOrder || m < 0 || n - m < 3 || !(period > 0)) return Status::bad_dimension;
  const double lead = plant.denominator[0];
  if (!is_finite(lead) || lead == 0.0) return Status::bad_structure;
  for (int i = 0; i <= n; ++i)
    if (!is_finite(plant.denominator[i])) return Status::not_finite;
  for (int i = 0; i <= m; ++i)
    if (!is_finite(plant.numerator[i])) return Status::not_finite;

  // Monic denominator s^n + a[n-1] s^(n-1) + ... + a[0]; numerator b[j] multiplies s^j.
  double a[kMaxPlantOrder], b[kMaxPlantOrder]{};
  for (int j = 0; j < n; ++j) a[j] = plant.denominator[n - j] / lead;
  for (int j = 0; j <= m; ++j) b[j] = plant.numerator[m - j] / lead;
  // Each coefficient is finite, but a tiny leading one can overflow their quotients.
  for (int j = 0; j < n; ++j)
    if (!is_finite(a[j]) || !is_finite(b[j])) return Status::not_finite;
  const double w0 = power_of_two_scale(a[0], n);
  if (w0 == 0.0) return Status::not_finite;

  // Scaled controllable canonical form: z_i = x_i / w0^i (i from 0), times w0^n overall.
  double system[kMaxPlantOrder][kMaxPlantOrder]{};
  for (int i = 0; i + 1 < n; ++i) system[i][i + 1] = w0;
  double w0_power = 1.0;  // w0^(j - (n-1)) built up below
  double inverse_w0_to_n_minus_1 = 1.0;
  for (int i = 0; i < n - 1; ++i) inverse_w0_to_n_minus_1 /= w0;
  w0_power = inverse_w0_to_n_minus_1;
  for (int j = 0; j < n; ++j) {
    system[n - 1][j] = -a[j] * w0_power;
    w0_power *= w0;
  }
  double input[kMaxPlantOrder]{};
  input[n - 1] = w0;  // u / w0^(n-1), with the state scaled by w0^n
  double output_row[kMaxPlantOrder]{};
  double inverse_w0_to_n = inverse_w0_to_n_minus_1 / w0;
  w0_power = inverse_w0_to_n;
  for (int j = 0; j < n; ++j) {
    output_row[j] = b[j] * w0_power;
    w0_power *= w0;
  }

  // Zero-order hold: exp([A B; 0 0] T) = [Phi Gamma; 0 1].
  double augmented[kMaxPlantOrder + 1][kMaxPlantOrder + 1]{};
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) augmented[i][j] = system[i][j] * period;
    augmented[i][n] = input[i] * period;
  }
  double exponential[kMaxPlantOrder + 1][kMaxPlantOrder + 1];
  matrix_exponential(augmented, n + 1, exponential);

  // The discretised plant must be finite too: an enormous a[j] w0^k would make it infinite.
  for (int i = 0; i <= n; ++i)
    for (int j = 0; j <= n; ++j)
      if (!is_finite(exponential[i][j])) return Status::not_finite;
  order_ = n;
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) transition_[i][j] = exponential[i][j];
    input_[i] = exponential[i][n];
  }
  // Derivative rows: C A and C A^2 (the feed-through terms vanish for relative degree >= 3).
  for (int j = 0; j < kMaxPlantOrder; ++j) output_displacement_[j] = j < n ? output_row[j] : 0.0;
  for (int j = 0; j < n; ++j) {
    double sum = 0.0;
    for (int k = 0; k < n; ++k) sum += output_row[k] * system[k][j];
    output_velocity_[j] = sum;
  }
  for (int j = 0; j < n; ++j) {
    double sum = 0.0;
    for (int k = 0; k < n; ++k) sum += output_velocity_[k] * system[k][j];
    output_acceleration_[j] = sum;
  }
  reset();
  return Status::ok;
}

void TransferFunctionActuator::reset() {
  for (int i = 0; i < kMaxPlantOrder; ++i) state_[i] = 0.0;
}

void TransferFunctionActuator::advance(double command) {
  double next[kMaxPlantOrder];
  for (int i = 0; i < order_; ++i) {
    double sum = input_[i] * command;
    for (int j = 0; j < order_; ++j) sum += transition_[i][j] * state_[j];
    next[i] = sum;
  }
  for (int i = 0; i < order_; ++i) state_[i] = next[i];
}

}  // namespace rths
