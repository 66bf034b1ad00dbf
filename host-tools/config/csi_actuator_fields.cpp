#include "host-tools/config/csi_actuator_fields.hpp"

namespace rths::host {

void parse_csi_actuator(const JsonFields& fields, CsiActuatorParameters& p) {
  fields.only({"model", "proportional_gain", "valve_flow_gain", "valve_order", "valve_time_constant_s", "valve_frequency_hz",
               "valve_damping_ratio", "piston_area", "oil_bulk_modulus", "chamber_volume", "leakage_coefficient",
               "piston_mass"});
  p = {};
  p.proportional_gain = fields.positive("proportional_gain");
  p.valve_flow_gain = fields.positive("valve_flow_gain");
  const long order = fields.integer("valve_order");
  if (order == 1) {
    p.valve_time_constant = fields.positive("valve_time_constant_s");
  } else if (order == 2) {
    p.valve_frequency_hz = fields.positive("valve_frequency_hz");
    p.valve_damping_ratio = fields.positive("valve_damping_ratio");
  } else {
    fields.fail(fields.field_path("valve_order"), "must be 1 (valve_time_constant_s) or 2 (valve_frequency_hz, valve_damping_ratio)");
  }
  p.valve_order = static_cast<int>(order);
  p.piston_area = fields.positive("piston_area");
  p.oil_bulk_modulus = fields.positive("oil_bulk_modulus");
  p.chamber_volume = fields.positive("chamber_volume");
  p.leakage_coefficient = fields.non_negative("leakage_coefficient");
  p.piston_mass = fields.non_negative("piston_mass");
}

}  // namespace rths::host
