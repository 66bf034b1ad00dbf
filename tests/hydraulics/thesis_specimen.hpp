#pragma once
// The tick and the specimen every physical-actuator test runs with: the thesis's 1024 Hz rig and
// its specimen (Table 1: mass 8.55e-2 lb s^2/in, damping 5.47 lb s/in, stiffness 8.6e3 lb/in).
#include "bsp/specimen/servo_hydraulic_actuator.hpp"

namespace rths::hydraulics_test {

inline constexpr double kPeriod = 1.0 / 1024.0;
inline constexpr SpecimenProperties kSpecimen{8.55e-2, 5.47, 8.6e3};

}  // namespace rths::hydraulics_test
