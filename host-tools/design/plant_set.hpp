#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "host-tools/analysis/rths_analysis.hpp"
#include "host-tools/config/json_fields.hpp"
#include "host-tools/design/h_infinity_design.hpp"
// Robustness over a plant set (issue 13): one designed image against the plants a lab may
// really have, each judged on its real loop (real_loop.hpp) and, when a structure sweep is
// given, on its RTHS stability limit (the tick-exact loop of rths_loop_model.hpp).
//
// The set, field "plant_set" of a design file:
//   "plants": [{"name": N, "numerator": [...], "denominator": [...]}, ...]   extra plants, as given
//   "inner_loop_gain": {"nominal": 3.0, "values": [2.5, 3.0, 3.5]}  or  {"nominal": 3.0, "min": 2.5, "max": 3.5}
//       the SC6000's proportional gain P. The design's plant G is the closed inner loop
//       G = P Go / (1 + P Go) of a unity-feedback P loop around the open-loop actuator Go, so at
//       P' the plant is G' = r N / (D - N + r N) with G = N / D and r = P'/P (exact for that loop;
//       a change of the valve's flow gain acts the same way, as a factor on P Go);
//   "extra_latency_ticks": {"values": [0, 1]}  or  {"min": 0, "max": 2}   whole ticks of I/O delay
//   "extra_delay_s": {"values": [0, 0.0004]}  or  {"min": 0, "max": 0.003}   a delay in seconds,
//       fractions of a tick included: its whole ticks as I/O latency, the rest as a (2,2) Pade
//       approximant (1 - s t/2 + (s t)^2/12) / (1 + s t/2 + (s t)^2/12) of e^{-s t} in series
//       with the plant (t < one tick: phase error below 0.03 deg at 100 Hz for 1 ms at 1024 Hz);
//   "valve_flow_gain": {"values": [0.8, 1.2]}  or  {"min": .., "max": ..}   a factor on the servo
//       valve's flow gain: a factor on P Go, as the inner-loop gain (both multiply r);
//   "valve_time_constant_s": {"values": [0, 0.002]}  or  {"min": .., "max": ..}   a first-order
//       valve lag 1/(tau s + 1) in the open inner loop: G' = r N / ((D - N)(tau s + 1) + r N),
//       exact for the unity-feedback P loop as above;
//   "specimen_stiffness": {"values": [7740, 9460]}  or  {"min": .., "max": ..}   the specimen's
//       stiffness in the structure sweep's partition (the numerical part stays the nominal
//       design's). The design's plant is a transfer function with no control-structure
//       interaction, so it moves the RTHS stability limit only, not the real loop; in `rths
//       sweep` it sets the emulated rig's specimen (rig.specimen.stiffness);
//   "draws": N, "seed": S   N seeded random draws (ranges uniform, value lists picked uniformly)
//   "structure": {"physical_damping": 5.47, "sweep_hz": {"from": 1, "to": 45, "points": 30}}
//       the thesis's Table 1 partition over w, for each plant's RTHS stability limit.
// Value lists without draws give their Cartesian product (others at nominal); ranges need draws.
namespace rths::host {

struct PlantParameter {
  bool given = false;
  double nominal = 0;
  std::vector<double> values;     // either values ...
  double minimum = 0, maximum = 0;  // ... or a range (values empty)
};

struct PlantSetSpecification {
  bool given = false;
  struct Extra {
    std::string name;
    Polynomial numerator, denominator;
  };
  std::vector<Extra> plants;
  PlantParameter inner_loop_gain, extra_latency_ticks, extra_delay_s, valve_flow_gain, valve_time_constant_s,
      specimen_stiffness;
  long draws = 0;
  std::uint64_t seed = 1;
  bool structure = false;
  // The varied parameters, in the order of a case's name.
  std::vector<const PlantParameter*> parameters() const {
    return {&inner_loop_gain, &valve_flow_gain, &valve_time_constant_s, &extra_latency_ticks, &extra_delay_s, &specimen_stiffness};
  }
  double physical_damping = kThesisPhysicalDamping;
  std::vector<double> sweep_hz;
};

struct PlantCase {
  std::string name;
  Polynomial numerator, denominator;  // the fractional part of a delay included (Pade)
  int extra_latency_ticks = 0;        // whole ticks, from extra_latency_ticks and extra_delay_s
  double specimen_stiffness = 0;      // 0: the partition's own
};

// Reads "plant_set"; every problem names its field (no plants, a draw count outside 1..100000,
// min above max, non-finite numbers, an unstable or improper plant, a partition sweep past
// Mn > 0).
PlantSetSpecification parse_plant_set(const JsonFields& set);

// The nominal plant first, then the explicit plants, the value grid and the draws, at the
// design's tick period (for the whole ticks of extra_delay_s).
std::vector<PlantCase> expand_plant_set(const PlantSetSpecification& set, const Polynomial& numerator, const Polynomial& denominator,
                                        double period);

struct PlantCaseResult {
  PlantCase plant;
  RealLoop loop;
  std::vector<std::string> violations;  // of the design's requirements
  StabilityLimit limit;                 // when the set has a structure
};

struct Robustness {
  std::vector<PlantCaseResult> cases;  // cases[0] is the nominal plant
  // Index into cases of the worst of each figure.
  std::size_t worst_gain_margin = 0, worst_phase_margin = 0, worst_delay_margin = 0, worst_damping = 0,
              worst_spectral_radius = 0, worst_limit = 0;
  std::size_t unstable = 0, failing = 0;
};

Robustness assess_robustness(const HInfinityDesign& design, const PlantSetSpecification& set);

}  // namespace rths::host
