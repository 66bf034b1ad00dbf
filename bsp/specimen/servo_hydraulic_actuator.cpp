#include "bsp/specimen/servo_hydraulic_actuator.hpp"

#include <cmath>

#include "bsp/specimen/orifice_flow.hpp"
#include "firmware/core/value_checks.hpp"

namespace rths {
namespace {

// 2 pi to double precision, written out: no libm constant or function is used in the model.
constexpr double kTwoPi = 6.283185307179586;

}  // namespace

Status ServoHydraulicActuator::configure(const ServoHydraulicParameters& p, const SpecimenProperties& specimen,
                                         double period) {
  const bool valid =
      is_positive(p.proportional_gain) && is_non_negative(p.integral_gain) && is_non_negative(p.derivative_gain) &&
      is_positive(p.inner_loop_units_per_volt) && is_positive(p.valve_full_scale_volts) &&
      is_positive(p.valve_natural_frequency_hz) && is_positive(p.valve_damping_ratio) && is_positive(p.valve_rated_flow) &&
      is_positive(p.valve_rated_pressure_drop) && is_finite(p.supply_pressure) && is_finite(p.return_pressure) &&
      p.supply_pressure > p.return_pressure && is_positive(p.bulk_modulus) && is_positive(p.piston_area) &&
      is_positive(p.stroke) && is_positive(p.dead_volume) && is_non_negative(p.leakage_coefficient) &&
      is_positive(p.piston_mass) && is_non_negative(p.friction) && p.substeps >= 1 &&
      p.substeps <= kMaxServoHydraulicSubsteps && is_non_negative(specimen.mass) && is_non_negative(specimen.damping) &&
      is_non_negative(specimen.stiffness) && is_positive(period);
  if (!valid) return Status::bad_limit;

  proportional_gain_ = p.proportional_gain;
  integral_gain_ = p.integral_gain;
  derivative_gain_ = p.derivative_gain;
  volts_per_unit_ = 1.0 / p.inner_loop_units_per_volt;
  inverse_full_scale_ = 1.0 / p.valve_full_scale_volts;
  const double omega = kTwoPi * p.valve_natural_frequency_hz;
  valve_omega_squared_ = omega * omega;
  valve_two_zeta_omega_ = 2.0 * p.valve_damping_ratio * omega;
  // Rated flow passes at full opening with the rated drop shared by the two lands in series.
  orifice_coefficient_ = p.valve_rated_flow / std::sqrt(0.5 * p.valve_rated_pressure_drop);
  laminar_transition_ = kLaminarTransitionFraction * (p.supply_pressure - p.return_pressure);
  root_of_laminar_transition_ = std::sqrt(laminar_transition_);
  supply_ = p.supply_pressure;
  return_ = p.return_pressure;
  bulk_modulus_ = p.bulk_modulus;
  area_ = p.piston_area;
  half_stroke_ = 0.5 * p.stroke;
  dead_volume_ = p.dead_volume;
  leakage_ = p.leakage_coefficient;
  specimen_ = specimen;
  moving_mass_ = p.piston_mass + specimen.mass;
  inverse_moving_mass_ = 1.0 / moving_mass_;
  total_damping_ = p.friction + specimen.damping;
  stiffness_ = specimen.stiffness;
  substeps_ = p.substeps;
  substep_ = period / double(p.substeps);
  reset();
  return Status::ok;
}

void ServoHydraulicActuator::reset() {
  for (double& value : state_) value = 0.0;
  // A real valve's null leakage settles both chambers at the mean of supply and return.
  state_[kPressure1] = 0.5 * (supply_ + return_);
  state_[kPressure2] = state_[kPressure1];
}

void ServoHydraulicActuator::derivative(const State& state, double command, State& rate) const {
  const double displacement = state[kDisplacement];
  const double velocity = state[kVelocity];
  const double pressure_1 = state[kPressure1];
  const double pressure_2 = state[kPressure2];
  const double spool = state[kSpool];

  // SC6000: PID on the error in volts, derivative on the measurement.
  const double error_volts = (command - displacement) * volts_per_unit_;
  const double drive = proportional_gain_ * error_volts + integral_gain_ * state[kErrorIntegral] -
                       derivative_gain_ * velocity * volts_per_unit_;
  double valve_input = drive * inverse_full_scale_;
  if (valve_input > 1.0) valve_input = 1.0;
  if (valve_input < -1.0) valve_input = -1.0;

  // Four-way spool: opening one way connects chamber 1 to supply and chamber 2 to return.
  double flow_1, flow_2;  // into each chamber
  const double t = laminar_transition_, rt = root_of_laminar_transition_;
  if (spool >= 0.0) {
    flow_1 = orifice_coefficient_ * spool * signed_orifice_root(supply_ - pressure_1, t, rt);
    flow_2 = -orifice_coefficient_ * spool * signed_orifice_root(pressure_2 - return_, t, rt);
  } else {
    flow_1 = orifice_coefficient_ * spool * signed_orifice_root(pressure_1 - return_, t, rt);
    flow_2 = -orifice_coefficient_ * spool * signed_orifice_root(supply_ - pressure_2, t, rt);
  }
  const double leakage = leakage_ * (pressure_1 - pressure_2);
  double volume_1 = dead_volume_ + area_ * (half_stroke_ + displacement);
  double volume_2 = dead_volume_ + area_ * (half_stroke_ - displacement);
  if (volume_1 < dead_volume_) volume_1 = dead_volume_;  // past the end of stroke: no end stop modelled
  if (volume_2 < dead_volume_) volume_2 = dead_volume_;

  rate[kDisplacement] = velocity;
  rate[kVelocity] = (area_ * (pressure_1 - pressure_2) - total_damping_ * velocity - stiffness_ * displacement) *
                    inverse_moving_mass_;
  rate[kPressure1] = bulk_modulus_ / volume_1 * (flow_1 - area_ * velocity - leakage);
  rate[kPressure2] = bulk_modulus_ / volume_2 * (flow_2 + area_ * velocity + leakage);
  rate[kSpool] = state[kSpoolRate];
  rate[kSpoolRate] = valve_omega_squared_ * (valve_input - spool) - valve_two_zeta_omega_ * state[kSpoolRate];
  rate[kErrorIntegral] = error_volts;
}

void ServoHydraulicActuator::advance(double command) {
  const double h = substep_;
  const double half_h = 0.5 * h;
  const double sixth_h = h / 6.0;
  State k1, k2, k3, k4, trial;
  for (int step = 0; step < substeps_; ++step) {
    derivative(state_, command, k1);
    for (int i = 0; i < kStates; ++i) trial[i] = state_[i] + half_h * k1[i];
    derivative(trial, command, k2);
    for (int i = 0; i < kStates; ++i) trial[i] = state_[i] + half_h * k2[i];
    derivative(trial, command, k3);
    for (int i = 0; i < kStates; ++i) trial[i] = state_[i] + h * k3[i];
    derivative(trial, command, k4);
    for (int i = 0; i < kStates; ++i)
      state_[i] = state_[i] + sixth_h * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
  }
}

double ServoHydraulicActuator::acceleration() const {
  return (area_ * (state_[kPressure1] - state_[kPressure2]) - total_damping_ * state_[kVelocity] -
          stiffness_ * state_[kDisplacement]) *
         inverse_moving_mass_;
}

double ServoHydraulicActuator::load_cell_force() const {
  return specimen_.mass * acceleration() + specimen_.damping * state_[kVelocity] +
         specimen_.stiffness * state_[kDisplacement];
}

}  // namespace rths
