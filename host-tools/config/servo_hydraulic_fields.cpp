#include "host-tools/config/servo_hydraulic_fields.hpp"

#include <string>

namespace rths::host {

void parse_servo_hydraulic(const JsonFields& fields, ServoHydraulicParameters& parameters) {
  fields.only({"model", "proportional_gain", "integral_gain", "derivative_gain", "inner_loop_units_per_volt",
               "valve_full_scale_volts", "valve_natural_frequency_hz", "valve_damping_ratio", "valve_rated_flow",
               "valve_rated_pressure_drop", "supply_pressure", "return_pressure", "bulk_modulus", "piston_area",
               "stroke", "dead_volume", "leakage_coefficient", "piston_mass", "friction", "substeps"});
  parameters = thesis_servo_hydraulic_parameters();
  auto positive = [&](const char* key, double& value) {
    if (fields.has(key)) value = fields.positive(key);
  };
  auto non_negative = [&](const char* key, double& value) {
    if (fields.has(key)) value = fields.non_negative(key);
  };
  positive("proportional_gain", parameters.proportional_gain);
  non_negative("integral_gain", parameters.integral_gain);
  non_negative("derivative_gain", parameters.derivative_gain);
  positive("inner_loop_units_per_volt", parameters.inner_loop_units_per_volt);
  positive("valve_full_scale_volts", parameters.valve_full_scale_volts);
  positive("valve_natural_frequency_hz", parameters.valve_natural_frequency_hz);
  positive("valve_damping_ratio", parameters.valve_damping_ratio);
  positive("valve_rated_flow", parameters.valve_rated_flow);
  positive("valve_rated_pressure_drop", parameters.valve_rated_pressure_drop);
  positive("supply_pressure", parameters.supply_pressure);
  parameters.return_pressure = fields.number_or("return_pressure", parameters.return_pressure);
  if (!(parameters.return_pressure < parameters.supply_pressure))
    fields.fail(fields.field_path(fields.has("return_pressure") ? "return_pressure" : "supply_pressure"),
                "the supply pressure (supply_pressure) must be above the return pressure (return_pressure): supply " +
                    std::to_string(parameters.supply_pressure) + ", return " +
                    std::to_string(parameters.return_pressure));
  positive("bulk_modulus", parameters.bulk_modulus);
  positive("piston_area", parameters.piston_area);
  positive("stroke", parameters.stroke);
  positive("dead_volume", parameters.dead_volume);
  non_negative("leakage_coefficient", parameters.leakage_coefficient);
  positive("piston_mass", parameters.piston_mass);
  non_negative("friction", parameters.friction);
  const long substeps = fields.integer_or("substeps", parameters.substeps);
  if (substeps < 1 || substeps > kMaxServoHydraulicSubsteps)
    fields.fail(fields.field_path("substeps"), "must be 1 to " + std::to_string(kMaxServoHydraulicSubsteps) +
                                                   " RK4 sub-steps per tick, found " + std::to_string(substeps));
  parameters.substeps = static_cast<int>(substeps);
}

}  // namespace rths::host
