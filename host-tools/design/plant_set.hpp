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
  PlantParameter inner_loop_gain, extra_latency_ticks;
  long draws = 0;
  std::uint64_t seed = 1;
  bool structure = false;
  double physical_damping = kThesisPhysicalDamping;
  std::vector<double> sweep_hz;
};

struct PlantCase {
  std::string name;
  Polynomial numerator, denominator;
  int extra_latency_ticks = 0;
};

// Reads "plant_set"; every problem names its field (no plants, a draw count outside 1..100000,
// min above max, non-finite numbers, an unstable or improper plant, a partition sweep past
// Mn > 0).
PlantSetSpecification parse_plant_set(const JsonFields& set);

// The nominal plant first, then the explicit plants, the value grid and the draws.
std::vector<PlantCase> expand_plant_set(const PlantSetSpecification& set, const Polynomial& numerator, const Polynomial& denominator);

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
