#pragma once
#include <nlohmann/json.hpp>
#include <cstdint>
#include <string>
#include <vector>

#include "host-tools/config/test_file.hpp"
// A sweep file (examples/sweeps/*.json): one base test and up to two axes of variation. Each
// axis sets one field of the test (a dotted JSON path such as "structure.frequency_hz" or
// "rig.sensors.lvdt_noise_rms") to each of its values; the cases are the Cartesian product.
// The first axis is the x axis of the report's plots, the second gives the series. "set"
// (optional) fixes fields for every case the same way.
//
// "intensity" (optional) scales the ground motion of each case so that the reference
// structure's peak spring force (Ke times the reference peak displacement) equals
// `reference_peak_force`, never above `max_scale`: the thesis scaled El Centro from 0.02 to 0.2
// for the actuator's force and stroke, and a sweep over w needs the same per case.
namespace rths::host {

struct SweepAxis {
  std::string name;
  std::string path;
  std::vector<nlohmann::json> values;
  std::vector<std::string> labels;
  // A plant-set axis: its labels are case numbers (the plots' x axis needs numbers) and these
  // say which plant each is; `origin` is the sweep file's field for refusals.
  std::vector<std::string> descriptions;
  std::string origin;
};

// "plant_set" (instead of an axis, or with one axis): the plants of a design file's plant set
// (a path: that file's "plant_set") or of one given here (the same fields,
// host-tools/design/plant_set.hpp), each run as the rig's actuator. The base test's rig must
// have a transfer-function actuator: it is the set's nominal plant; each case puts its plant
// (inner-loop gain, valve flow gain and lag, the fractional part of a delay) in
// rig.actuator, its whole ticks of latency on rig.sensors.io_latency_ticks, and its specimen
// stiffness in rig.specimen.stiffness. With an axis, the plants are the report's series.

// "monte_carlo" (instead of "axes"): N seeded random draws of test fields, e.g.
//   {"draws": 1000, "seed": 1, "parameters": [
//      {"path": "rig.actuator.proportional_gain", "min": 2.5, "max": 3.5},          uniform
//      {"path": "rig.specimen.stiffness", "mean": 8600, "std": 430},               normal
//      {"path": "rig.sensors.noise_seed", "values": [1, 2, 3], "integer": true}]}   picked uniformly
// Each draw is one case; the report gives the distributions of the errors (monte_carlo.hpp).
struct MonteCarloParameter {
  std::string path;
  std::string name;
  enum class Kind { uniform, normal, values } kind = Kind::uniform;
  double minimum = 0, maximum = 0, mean = 0, deviation = 0;
  std::vector<nlohmann::json> values;
  bool integer = false;  // a drawn number rounded to a whole one (a seed, a count)
};

struct MonteCarloPlan {
  long draws = 0;
  std::uint64_t seed = 1;
  std::vector<MonteCarloParameter> parameters;
  std::vector<std::vector<nlohmann::json>> drawn;  // [draw][parameter]
};

struct SweepPlan {
  std::string file;
  std::string name;
  nlohmann::json base_test;  // with its rig inlined and every path made absolute
  std::string base_test_file;
  std::vector<SweepAxis> axes;
  nlohmann::json settings = nlohmann::json::object();  // "set": fixed for every case
  double reference_peak_force = 0;  // 0: keep the base test's scale
  double max_scale = 1.0;
  // "noise_free_companion" (optional, issue 14): each case whose rig has sensor noise is run a
  // second time with the noise off; the report gives both errors and the floor of the tick.
  bool noise_free_companion = false;
  bool monte_carlo = false;  // then axes holds one axis "draw" 1..N and draws the values
  MonteCarloPlan draws;
};

SweepPlan read_sweep_file(const std::string& path);

// The test JSON of one case: the base with each axis's value set at its path.
nlohmann::json sweep_case(const SweepPlan& plan, const std::vector<std::size_t>& indices);

// The case read and checked as a test; a refusal names the sweep file's own field that set
// the refused value ("/axes/0/values/3", "/set/rig.limits.max_command_step") and the test's.
TestSetup parse_sweep_case(const SweepPlan& plan, const std::vector<std::size_t>& indices);

}  // namespace rths::host
