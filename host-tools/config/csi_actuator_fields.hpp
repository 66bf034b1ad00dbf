#pragma once
#include "bsp/specimen/csi_actuator.hpp"
#include "host-tools/config/json_fields.hpp"
// The rig file's "actuator" with "model": "csi" (bsp/specimen/csi_actuator.hpp): every
// parameter required, in the rig's consistent units (docs/hydraulics.md, "The CSI actuator").
namespace rths::host {

void parse_csi_actuator(const JsonFields& fields, CsiActuatorParameters& parameters);

}  // namespace rths::host
