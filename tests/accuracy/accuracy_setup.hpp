#pragma once
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "host-tools/config/test_file.hpp"
#include "host-tools/run/rths_test_run.hpp"
// The thesis worst-case test with a chosen design, frequency, arithmetic and sensor noise: the
// accuracy tests' one way to build a run (the test file's record, rig and scale, unchanged).
namespace rths::accuracy {

inline std::string source(const std::string& relative) { return std::string(RTHS_SOURCE_DIR) + "/" + relative; }

inline host::TestSetup thesis_setup(const std::string& design, double frequency_hz, bool noise,
                                    const std::string& arithmetic = "floating_point") {
  const std::string base = source("examples/tests/thesis-worst-case-5hz.json");
  std::ifstream stream(base);
  nlohmann::json test = nlohmann::json::parse(stream);
  test["structure"]["frequency_hz"] = frequency_hz;
  test["controller"] = {{"design", "../designs/" + design}};
  if (arithmetic != "floating_point") test["controller_arithmetic"] = arithmetic;
  host::TestSetup setup = host::parse_test(test, base);
  if (!noise) {
    setup.rig.emulated.sensors.displacement_noise_rms = 0;
    setup.rig.emulated.sensors.force_noise_rms = 0;
  }
  return setup;
}

}  // namespace rths::accuracy
