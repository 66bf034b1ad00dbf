#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "host-tools/config/config_error.hpp"
#include "host-tools/config/test_file.hpp"

// A bad test or rig file never starts a run, and its error names the field.
namespace {

nlohmann::json base_test() {
  std::ifstream stream(std::string(RTHS_SOURCE_DIR) + "/examples/tests/thesis-worst-case-5hz.json");
  nlohmann::json test = nlohmann::json::parse(stream);
  std::ifstream rig(std::string(RTHS_SOURCE_DIR) + "/examples/rigs/thesis-rig.json");
  test["rig"] = nlohmann::json::parse(rig);
  test["ground_motion"]["file"] = std::string(RTHS_GROUND_MOTION_DIR) + "/I-ELC180.AT2";
  return test;
}

std::string error_of(const nlohmann::json& test) {
  const std::string path = std::string(RTHS_SOURCE_DIR) + "/examples/tests/in-memory.json";
  try {
    rths::host::parse_test(test, path);
  } catch (const rths::host::ConfigError& error) {
    return error.field() + " | " + error.what();
  }
  return "accepted";
}

}  // namespace

TEST(BadTestFile, TheBaseIsAccepted) { EXPECT_EQ(error_of(base_test()), "accepted"); }

TEST(BadTestFile, EachBadFieldIsNamed) {
  struct Case {
    const char* pointer;
    nlohmann::json value;
    const char* field;
  };
  const Case cases[] = {
      {"/structure/frequency_hz", -5.0, "/structure/frequency_hz"},
      {"/structure/frequency_hz", "five", "/structure/frequency_hz"},
      {"/structure/recipe", "table2", "/structure/recipe"},
      {"/structure/integrator", "euler", "/structure/integrator"},
      {"/controller/strategy", "magic", "/controller/strategy"},
      {"/controller/alpha", 0.5, "/controller/alpha"},
      {"/ground_motion/scale", 0.0, "/ground_motion/scale"},
      {"/ground_motion/units", "furlongs", "/ground_motion/units"},
      {"/ground_motion/file", "/nonexistent/record.AT2", "/ground_motion/file"},
      {"/rig/sensors/dac_bits", 12, "/rig/sensors/dac_bits"},
      {"/rig/sensors/dac_noise_shaping", "yes", "/rig/sensors/dac_noise_shaping"},
      {"/rig/sensors/dac_noise_shaping", 1, "/rig/sensors/dac_noise_shaping"},
      {"/rig/sensors/lvdt_noise_rms", -1e-4, "/rig/sensors/lvdt_noise_rms"},
      {"/rig/limits/max_displacement", 3.0, "/rig/limits/max_displacement"},
      {"/rig/actuator/denominator", nlohmann::json::array({1.0}), "/rig/actuator/denominator"},
      {"/rig/specimen/stiffnes", 1.0, "/rig/specimen/stiffnes"},
      {"/durration_s", 5.0, "/durration_s"},
      {"/controller_arithmetic", "q32", "/controller_arithmetic"},
  };
  for (const Case& c : cases) {
    nlohmann::json test = base_test();
    test[nlohmann::json::json_pointer(c.pointer)] = c.value;
    const std::string error = error_of(test);
    EXPECT_EQ(error.substr(0, error.find(" | ")), c.field) << c.pointer << " -> " << error;
  }
}

TEST(BadTestFile, ABrokenFileIsRefusedWithItsName) {
  const std::string path = std::filesystem::temp_directory_path() / "rths-broken-test.json";
  std::ofstream(path) << "{ \"structure\": ";
  try {
    rths::host::read_test_file(path);
    FAIL() << "a truncated JSON file was accepted";
  } catch (const rths::host::ConfigError& error) {
    EXPECT_NE(std::string(error.what()).find(path), std::string::npos) << error.what();
    EXPECT_NE(std::string(error.what()).find("not valid JSON"), std::string::npos) << error.what();
  }
}
