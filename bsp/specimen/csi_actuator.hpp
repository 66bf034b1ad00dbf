#pragma once
#include "bsp/specimen/specimen_properties.hpp"
#include "firmware/core/status.hpp"
// The linear servo-hydraulic actuator with control-structure interaction (CSI), after Dyke,
// Spencer, Quast and Sain (1995) and the RTHS papers that use it: the actuator force couples
// the oil column to the specimen, so the specimen's mass, damping and stiffness shape the
// actuator's own dynamics.
//
//   inner loop   u   = Kp (x_c - x)                 (proportional, on the LVDT displacement)
//   servo-valve  x_v = Hv(s) u,  Hv = 1/(tau s + 1)  or  wv^2/(s^2 + 2 zv wv s + wv^2)
//   flow         q   = kq x_v - kc p                (valve flow gain, leakage coefficient)
//   chambers     V/(4 beta) p' = q - A x'            (oil compressibility)
//   specimen     (m + mp) x'' + c x' + k x = A p     (mp: the piston's own mass)
// Eliminating p, with D(s) = ((m + mp) s^2 + c s + k)(V/(4 beta) s + kc) + A^2 s:
//   G(s) = x/x_c = Kp kq A Hv(s) / (D(s) + Kp kq A Hv(s)).
// The oil column is a spring kh = 4 beta A^2 / V: with a stiff valve and small leakage the
// actuator resonates near sqrt((k + kh)/(m + mp)), so a stiffer specimen raises the resonance.
//
// Simulated exactly between ticks (zero-order hold, matrix exponential at configuration) on the
// states [x, x', F = A p, valve states], with power-of-two balancing before the exponential
// (the force row holds kh, many decades above the others). The load cell, between rod and
// specimen, reads m x'' + c x' + k x (not the piston's inertia); the LVDT reads x.
// Parameters in any consistent units (docs/hydraulics.md gives an SI set and the thesis's).
namespace rths {

struct CsiActuatorParameters {
  double proportional_gain;     // Kp: valve input per unit displacement error
  double valve_flow_gain;       // kq: flow per unit valve input at steady state
  int valve_order;              // 1 or 2
  double valve_time_constant;   // tau (s), first order
  double valve_frequency_hz;    // wv / 2 pi, second order
  double valve_damping_ratio;   // zv, second order
  double piston_area;           // A
  double oil_bulk_modulus;      // beta
  double chamber_volume;        // V: both chambers
  double leakage_coefficient;   // kc: flow per pressure (leakage and valve flow-pressure coefficient)
  double piston_mass;           // mp: moving mass on the actuator side of the load cell
};

inline constexpr int kCsiMaxStates = 5;

class CsiActuator {
 public:
  Status configure(const CsiActuatorParameters& parameters, const SpecimenProperties& specimen, double period);
  void reset();
  // Holds `command` for one period and advances the state.
  void advance(double command);
  double displacement() const { return state_[0]; }
  double velocity() const { return state_[1]; }
  double acceleration() const;
  // The force the load cell reads: what moves the specimen.
  double load_cell_force() const;
  double actuator_force() const { return state_[2]; }
  int states() const { return states_; }
  // The continuous model (for tests and the analysis): x' = A x + B x_c, y = x.
  void continuous_model(double (&a)[kCsiMaxStates][kCsiMaxStates], double (&b)[kCsiMaxStates]) const;

 private:
  CsiActuatorParameters parameters_{};
  SpecimenProperties specimen_{};
  int states_ = 0;
  double a_[kCsiMaxStates][kCsiMaxStates]{};
  double b_[kCsiMaxStates]{};
  double transition_[kCsiMaxStates][kCsiMaxStates]{};
  double input_[kCsiMaxStates]{};
  double state_[kCsiMaxStates]{};
  double last_command_ = 0;
};

}  // namespace rths
