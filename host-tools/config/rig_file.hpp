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
};

Rig parse_rig(const JsonFields& fields);
Rig read_rig_file(const std::string& path);

}  // namespace rths::host
