#pragma once
#include <string>

#include "bsp/specimen/emulated_rig.hpp"
#include "firmware/tick/rig_configuration.hpp"
#include "host-tools/config/json_fields.hpp"
// A rig file (examples/rigs/*.json): the actuator and its inner loop, the specimen, the sensors
// and converters, and the limits. Two views come out of it: what the firmware is told
// (RigConfiguration) and what the emulation simulates (EmulatedRigConfiguration). The two share
// calibrations unless the file sets "true_calibration" to model a miscalibrated sensor.
namespace rths::host {

// The rig's units ("units" in the rig file): one consistent set, which every value of the rig,
// structure and test files is in. Empty when the file does not say (the thesis's files: in,
// lbf, lbf s^2/in, s).
struct RigUnits {
  std::string length, force, mass, time;
};

struct Rig {
  RigConfiguration firmware;
  EmulatedRigConfiguration emulated;
  RigUnits units;
  // The displacement range of the Q31 controller's inputs (x_d and x_m; the filtered x_m gets
  // the filter's gain on it), in the rig's length unit: "sensors.fixed_point_displacement_range".
  // When the file gives none: twice limits.actuator_half_stroke (the thesis rig's +-4 in, the
  // constant it used to be), else twice the largest displacement the supervisor lets through.
  double fixed_point_displacement_range = 0;
  // The rig's length unit as a message prints it ("in" when the file states no units).
  std::string length_unit() const { return units.length.empty() ? "in" : units.length; }
};

Rig parse_rig(const JsonFields& fields);
Rig read_rig_file(const std::string& path);

}  // namespace rths::host
