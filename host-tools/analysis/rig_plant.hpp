#pragma once
#include <string>

#include "bsp/specimen/servo_hydraulic_parameters.hpp"
#include "bsp/specimen/specimen_properties.hpp"
#include "host-tools/config/rig_file.hpp"
#include "host-tools/control_math/polynomial.hpp"
// The plant a rig file's actuator presents to the tracking loop (command -> displacement, the
// inner loop closed), as a transfer function for `rths analyze`: a "transfer_function" actuator
// as written; a "servo_hydraulic" one linearised at the centred piston with both chambers at
// the mean of supply and return (docs/hydraulics.md, "How it was calibrated"). So a design made
// on the identified G(s) can be analysed on the physical model the emulation runs, whose
// valve and oil column differ from G above 20-30 Hz, where the H-infinity loop crosses over.
namespace rths::host {

struct PlantPolynomials {
  Polynomial numerator, denominator;  // highest power first, denominator monic
};

// valve S(s) = wv^2 / (s^2 + 2 zeta wv s + wv^2);
// actuator X / spool = A Kq / ((M s^2 + B s + Ke)(V0 / (2 beta) s + CL) + A^2 s), Kq = K sqrt(ps - p0),
//   M = piston + specimen mass, B = friction + specimen damping, V0 = dead volume + A stroke / 2;
// inner loop spool = [(P + I/s)(Xc - X) - D s X] / (units_per_volt full_scale_volts).
// With I = 0 the loop has no pole at s = 0 and the order is 5; with I the order is 6.
PlantPolynomials linearised_servo_hydraulic(const ServoHydraulicParameters& parameters, const SpecimenProperties& specimen);

// The rig's actuator as above; a "csi" actuator (not linearised here) is refused, naming the
// file and what to give instead.
PlantPolynomials rig_plant(const Rig& rig, const std::string& rig_file);

}  // namespace rths::host
