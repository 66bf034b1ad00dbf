#include "host-tools/analysis/rig_plant.hpp"

#include <cmath>
#include <stdexcept>

namespace rths::host {

PlantPolynomials linearised_servo_hydraulic(const ServoHydraulicParameters& p, const SpecimenProperties& specimen) {
  const double valve_rad_per_s = 2 * M_PI * p.valve_natural_frequency_hz;
  const Polynomial valve_denominator{1, 2 * p.valve_damping_ratio * valve_rad_per_s, valve_rad_per_s * valve_rad_per_s};
  // At null the orifices see half the supply-to-return drop each: Q = K x sqrt(ps - p0).
  const double mean_pressure = 0.5 * (p.supply_pressure + p.return_pressure);
  const double orifice = p.valve_rated_flow / std::sqrt(0.5 * p.valve_rated_pressure_drop);
  const double flow_gain = orifice * std::sqrt(p.supply_pressure - mean_pressure);
  const double chamber_volume = p.dead_volume + p.piston_area * 0.5 * p.stroke;
  const Polynomial mechanics{p.piston_mass + specimen.mass, p.friction + specimen.damping, specimen.stiffness};
  const Polynomial compressibility{chamber_volume / (2 * p.bulk_modulus), p.leakage_coefficient};
  const Polynomial actuator_denominator =
      add(multiply(mechanics, compressibility), Polynomial{p.piston_area * p.piston_area, 0});
  // Open loop from the spool command (volts / full scale) to X: N / D.
  const double volts_to_spool = 1.0 / (p.inner_loop_units_per_volt * p.valve_full_scale_volts);
  const double open_loop_gain = valve_rad_per_s * valve_rad_per_s * p.piston_area * flow_gain * volts_to_spool;
  const Polynomial open_loop_denominator = multiply(valve_denominator, actuator_denominator);
  // X / Xc = N (P s + I) / (s D + N (D_gain s^2 + P s + I)), times s only when I or D is there
  // (else the common s would put a cancelling pole and zero at the origin).
  PlantPolynomials plant;
  if (p.integral_gain == 0 && p.derivative_gain == 0) {
    plant.numerator = {open_loop_gain * p.proportional_gain};
    plant.denominator = add(open_loop_denominator, plant.numerator);
  } else {
    const Polynomial error_gain{p.proportional_gain, p.integral_gain};
    const Polynomial feedback_gain{p.derivative_gain, p.proportional_gain, p.integral_gain};
    plant.numerator = scale(error_gain, open_loop_gain);
    plant.denominator = add(multiply(open_loop_denominator, Polynomial{1, 0}), scale(feedback_gain, open_loop_gain));
  }
  plant.numerator = trim_leading_zeros(plant.numerator);
  plant.denominator = trim_leading_zeros(plant.denominator);
  const double leading = plant.denominator[0];
  plant.numerator = scale(plant.numerator, 1 / leading);
  plant.denominator = scale(plant.denominator, 1 / leading);
  return plant;
}

PlantPolynomials rig_plant(const Rig& rig, const std::string& rig_file) {
  const EmulatedRigConfiguration& e = rig.emulated;
  switch (e.actuator_model) {
    case ActuatorModel::transfer_function: {
      PlantPolynomials plant;
      plant.numerator.assign(e.actuator.numerator, e.actuator.numerator + e.actuator.numerator_degree + 1);
      plant.denominator.assign(e.actuator.denominator, e.actuator.denominator + e.actuator.denominator_degree + 1);
      return plant;
    }
    case ActuatorModel::servo_hydraulic:
      return linearised_servo_hydraulic(e.servo_hydraulic, e.specimen);
    case ActuatorModel::csi:
      break;
  }
  throw std::runtime_error(rig_file + ": actuator model 'csi' is not linearised for the analysis; give the plant's "
                           "\"numerator\" and \"denominator\" (e.g. from `rths identify` on a chirp run)");
}

}  // namespace rths::host
