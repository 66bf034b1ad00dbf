#pragma once
#include <algorithm>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "host-tools/config/test_file.hpp"
#include "host-tools/run/reference_solution.hpp"
#include "host-tools/run/rths_test_run.hpp"
// The thesis worst-case test with a chosen design, frequency, arithmetic and sensor noise: the
// accuracy tests' one way to build a run (the test file's record and rig), the record scaled as
// the test matrix scales it (examples/sweeps/test-matrix*.json "intensity": the reference's peak
// spring force 500 lb, the scale at most 0.2), so that no w trips the rig's 1500 lb force limit
// (the file's fixed scale 0.1 gives a 1640 lb reference force at 2 Hz).
namespace rths::accuracy {

inline std::string source(const std::string& relative) { return std::string(RTHS_SOURCE_DIR) + "/" + relative; }

// The test matrix's scaling and the noise switch, on a parsed test. `max_scale`: the test
// matrix's cap (0.2); 1.0 is the record at its own scale wherever the force rule allows it.
inline host::TestSetup scaled_like_the_test_matrix(host::TestSetup setup, bool noise, double max_scale = 0.2) {
  const std::vector<double> reference =
      host::reference_displacement(setup.partition, setup.ground_acceleration, 1.0 / setup.rate_hz(), setup.ticks);
  double peak = 0;
  for (double x : reference) peak = std::max(peak, std::abs(x));
  const double scale = std::min(max_scale, setup.ground_motion_scale * 500.0 / (peak * setup.partition.physical_stiffness));
  for (double& a : setup.ground_acceleration) a *= scale / setup.ground_motion_scale;
  setup.ground_motion_scale = scale;
  if (!noise) {
    setup.rig.emulated.sensors.displacement_noise_rms = 0;
    setup.rig.emulated.sensors.force_noise_rms = 0;
  }
  return setup;
}

inline host::TestSetup thesis_setup(const std::string& design, double frequency_hz, bool noise,
                                    const std::string& arithmetic = "floating_point", double max_scale = 0.2) {
  const std::string base = source("examples/tests/thesis-worst-case-5hz.json");
  std::ifstream stream(base);
  nlohmann::json test = nlohmann::json::parse(stream);
  test["structure"]["frequency_hz"] = frequency_hz;
  test["controller"] = {{"design", "../designs/" + design}};
  if (arithmetic != "floating_point") test["controller_arithmetic"] = arithmetic;
  return scaled_like_the_test_matrix(host::parse_test(test, base), noise, max_scale);
}

// The physical rig model (examples/rigs/thesis-rig-physical.json: servo-valve, oil column, the
// SC6000's PID) with the inner-loop P gain set, as examples/sweeps/robustness-p-gain-*.json do.
inline host::TestSetup physical_setup(const std::string& design, double frequency_hz, double proportional_gain,
                                      bool noise = false, double max_scale = 0.2) {
  const std::string base = source("examples/tests/thesis-physical-6hz.json");
  std::ifstream stream(base);
  nlohmann::json test = nlohmann::json::parse(stream);
  std::ifstream rig_stream(source("examples/rigs/thesis-rig-physical.json"));
  nlohmann::json rig = nlohmann::json::parse(rig_stream);
  rig["actuator"]["proportional_gain"] = proportional_gain;
  test["rig"] = rig;
  test["structure"]["frequency_hz"] = frequency_hz;
  test["controller"] = {{"design", "../designs/" + design}};
  return scaled_like_the_test_matrix(host::parse_test(test, base), noise, max_scale);
}

}  // namespace rths::accuracy
