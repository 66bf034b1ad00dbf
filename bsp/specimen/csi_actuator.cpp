#include "bsp/specimen/csi_actuator.hpp"

#include "bsp/specimen/matrix_exponential.hpp"
#include "firmware/core/value_checks.hpp"

namespace rths {
namespace {

constexpr int kAugmented = kCsiMaxStates + 1;

// Radix-2 balancing (Parlett and Reinsch): scale[i] such that M'_ij = M_ij scale[j] / scale[i]
// has comparable row and column norms. Powers of two: the scaling itself is exact.
template <int N>
void balance(double (&m)[N][N], int n, double (&scale)[N]) {
  for (int i = 0; i < n; ++i) scale[i] = 1.0;
  for (bool changed = true; changed;) {
    changed = false;
    for (int i = 0; i < n; ++i) {
      double column = 0, row = 0;
      for (int j = 0; j < n; ++j) {
        if (j == i) continue;
        column += magnitude(m[j][i]);
        row += magnitude(m[i][j]);
      }
      if (column == 0 || row == 0) continue;
      const double sum = column + row;
      double f = 1;
      double g = row / 2;
      while (column < g) {
        f *= 2;
        column *= 4;
      }
      g = row * 2;
      while (column >= g) {
        f /= 2;
        column /= 4;
      }
      if ((column + row) / f < 0.95 * sum) {
        changed = true;
        scale[i] *= f;
        for (int j = 0; j < n; ++j) m[i][j] /= f;
        for (int j = 0; j < n; ++j) m[j][i] *= f;
      }
    }
  }
}

}  // namespace

Status CsiActuator::configure(const CsiActuatorParameters& p, const SpecimenProperties& specimen, double period) {
  if (!is_positive(period) || !is_positive(p.proportional_gain) || !is_positive(p.valve_flow_gain) || !is_positive(p.piston_area) ||
      !is_positive(p.oil_bulk_modulus) || !is_positive(p.chamber_volume) || !is_non_negative(p.leakage_coefficient) ||
      !is_non_negative(p.piston_mass) || !is_non_negative(specimen.mass) || !is_non_negative(specimen.damping) ||
      !is_non_negative(specimen.stiffness) || !is_positive(specimen.mass + p.piston_mass))
    return Status::bad_structure;
  if (!(p.valve_order == 1 && is_positive(p.valve_time_constant)) &&
      !(p.valve_order == 2 && is_positive(p.valve_frequency_hz) && is_positive(p.valve_damping_ratio)))
    return Status::bad_structure;
  const int n = p.valve_order == 1 ? 4 : 5;
  double a[kCsiMaxStates][kCsiMaxStates] = {};
  double b[kCsiMaxStates] = {};
  const double moving_mass = specimen.mass + p.piston_mass;
  const double compliance = 4.0 * p.oil_bulk_modulus / p.chamber_volume;  // p' per unit of net flow
  // x' = v
  a[0][1] = 1.0;
  // v' = (F - c v - k x) / (m + mp)
  a[1][0] = -specimen.stiffness / moving_mass;
  a[1][1] = -specimen.damping / moving_mass;
  a[1][2] = 1.0 / moving_mass;
  // F' = A p' = A (4 beta / V) (kq x_v - kc F / A - A v)
  a[2][1] = -compliance * p.piston_area * p.piston_area;
  a[2][2] = -compliance * p.leakage_coefficient;
  a[2][3] = compliance * p.piston_area * p.valve_flow_gain;
  if (p.valve_order == 1) {
    // x_v' = (Kp (x_c - x) - x_v) / tau
    a[3][0] = -p.proportional_gain / p.valve_time_constant;
    a[3][3] = -1.0 / p.valve_time_constant;
    b[3] = p.proportional_gain / p.valve_time_constant;
  } else {
    // x_v' = w,  w' = wv^2 (Kp (x_c - x) - x_v) - 2 zv wv w
    const double wv = 2.0 * 3.14159265358979323846 * p.valve_frequency_hz;
    a[3][4] = 1.0;
    a[4][0] = -wv * wv * p.proportional_gain;
    a[4][3] = -wv * wv;
    a[4][4] = -2.0 * p.valve_damping_ratio * wv;
    b[4] = wv * wv * p.proportional_gain;
  }
  // Zero-order hold: exp([A B; 0 0] T) = [Phi Gamma; 0 1], balanced first.
  double augmented[kAugmented][kAugmented] = {};
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) augmented[i][j] = a[i][j] * period;
    augmented[i][n] = b[i] * period;
  }
  double scale[kAugmented];
  balance(augmented, n + 1, scale);
  double exponential[kAugmented][kAugmented];
  matrix_exponential(augmented, n + 1, exponential);
  for (int i = 0; i < n + 1; ++i)
    for (int j = 0; j < n + 1; ++j)
      if (exponential[i][j] - exponential[i][j] != 0.0) return Status::not_finite;
  parameters_ = p;
  specimen_ = specimen;
  states_ = n;
  for (int i = 0; i < kCsiMaxStates; ++i) {
    b_[i] = b[i];
    input_[i] = i < n ? exponential[i][n] * scale[i] / scale[n] : 0.0;
    for (int j = 0; j < kCsiMaxStates; ++j) {
      a_[i][j] = a[i][j];
      transition_[i][j] = i < n && j < n ? exponential[i][j] * scale[i] / scale[j] : 0.0;
    }
  }
  reset();
  return Status::ok;
}

void CsiActuator::reset() {
  for (double& x : state_) x = 0.0;
  last_command_ = 0.0;
}

void CsiActuator::advance(double command) {
  double next[kCsiMaxStates];
  for (int i = 0; i < states_; ++i) {
    double sum = input_[i] * command;
    for (int j = 0; j < states_; ++j) sum += transition_[i][j] * state_[j];
    next[i] = sum;
  }
  for (int i = 0; i < states_; ++i) state_[i] = next[i];
  last_command_ = command;
}

double CsiActuator::acceleration() const {
  return (state_[2] - specimen_.damping * state_[1] - specimen_.stiffness * state_[0]) /
         (specimen_.mass + parameters_.piston_mass);
}

double CsiActuator::load_cell_force() const {
  return specimen_.mass * acceleration() + specimen_.damping * state_[1] + specimen_.stiffness * state_[0];
}

void CsiActuator::continuous_model(double (&a)[kCsiMaxStates][kCsiMaxStates], double (&b)[kCsiMaxStates]) const {
  for (int i = 0; i < kCsiMaxStates; ++i) {
    b[i] = b_[i];
    for (int j = 0; j < kCsiMaxStates; ++j) a[i][j] = a_[i][j];
  }
}

}  // namespace rths
