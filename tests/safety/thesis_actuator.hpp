#pragma once
// The thesis actuator's physical limits, the bounds a fault scenario's true displacement and
// force must stay inside (scenario_verdict.hpp): the rig file's actuator_half_stroke and
// actuator_force_capacity (examples/rigs/thesis-rig.json; RigLimitsFile.ThesisActuatorIsTheRigFiles
// checks that they are the file's). One definition for the host's safety tests and the
// target's scenario image (tests/target-safety/image/), which has no file to read.
namespace rths::safety_test {

inline constexpr double kThesisActuatorHalfStroke = 2.0;        // in: a 4 in stroke
inline constexpr double kThesisActuatorForceCapacity = 2200.0;  // lb: a 2.2 kip actuator

}  // namespace rths::safety_test
