#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "host-tools/sweep/sweep_command.hpp"
#include "tests/accuracy/accuracy_setup.hpp"

// `rths sweep` with "noise_free_companion" (issue 14): each noisy case is run again with the
// sensor noise off, and results.csv gives that error and the floor of the tick beside the noisy
// one, and the loop's error, the converters' rounding and the sensors' noise predicted
// (run/loop_noise_prediction.hpp). Checked against runs made here, independently of the sweep.
namespace {

using namespace rths::host;
using rths::accuracy::source;

std::vector<std::vector<std::string>> read_csv(const std::string& path) {
  std::ifstream stream(path);
  std::vector<std::vector<std::string>> rows;
  for (std::string line; std::getline(stream, line);) {
    std::vector<std::string> fields;
    std::string field;
    bool quoted = false;
    for (char c : line) {
      if (c == '"') quoted = !quoted;
      else if (c == ',' && !quoted) fields.push_back(field), field.clear();
      else field += c;
    }
    fields.push_back(field);
    rows.push_back(fields);
  }
  return rows;
}

TEST(SweepNoiseFreeCompanion, ResultsGiveTheNoiseFreeErrorAndTheFloorBesideTheNoisyOne) {
  const std::string directory = ::testing::TempDir() + "/sweep-noise-free";
  std::filesystem::remove_all(directory);
  std::filesystem::create_directories(directory);
  const std::string file = directory + "/sweep.json";
  nlohmann::json sweep = {
      {"name", "noise-free companion check"},
      {"base_test", source("examples/tests/thesis-worst-case-5hz.json")},
      {"set", {{"controller", {{"design", source("examples/designs/thesis-hinf-prefilter.json")}}}}},
      {"axes", {{{"name", "w (Hz)"}, {"path", "structure.frequency_hz"}, {"values", {2, 5}}}}},
      {"intensity", {{"reference_peak_force", 500}, {"max_scale", 0.2}}},
      {"noise_free_companion", true}};
  std::ofstream(file) << sweep.dump();
  ASSERT_EQ(sweep_command({file, "--out", directory + "/out", "--no-plots"}), 0);
  const auto rows = read_csv(directory + "/out/results.csv");
  ASSERT_EQ(rows.size(), 3u);
  const auto column = [&](const std::string& name) {
    for (std::size_t i = 0; i < rows[0].size(); ++i)
      if (rows[0][i] == name) return i;
    ADD_FAILURE() << "no column " << name;
    return std::size_t(0);
  };
  const std::size_t noisy = column("normalised_rms_rths_error"), quiet = column("noise_free_normalised_rms_rths_error"),
                    floor = column("one_tick_floor"), rounding = column("converter_rounding"),
                    noise = column("sensor_noise"), predicted = column("predicted_without_noise"),
                    predicted_noisy = column("predicted_with_noise");
  const double hz[] = {2, 5};
  for (int i = 0; i < 2; ++i) {
    TestRunOptions predicting;
    predicting.predict_noise = true;
    const TestOutcome with_noise = run_test(rths::accuracy::thesis_setup("thesis-hinf-prefilter.json", hz[i], true), predicting);
    const TestOutcome without = run_test(rths::accuracy::thesis_setup("thesis-hinf-prefilter.json", hz[i], false));
    const std::vector<std::string>& row = rows[i + 1];
    EXPECT_NEAR(std::stod(row[noisy]), with_noise.metrics.normalised_rms_rths_error,
                1e-5 * with_noise.metrics.normalised_rms_rths_error);
    EXPECT_NEAR(std::stod(row[quiet]), without.metrics.normalised_rms_rths_error, 1e-5 * without.metrics.normalised_rms_rths_error);
    EXPECT_NE(row[noisy], row[quiet]) << "the noise changes the error";
    EXPECT_NEAR(std::stod(row[floor]), without.floor_normalised_rms_rths_error, 1e-5 * without.floor_normalised_rms_rths_error);
    // The predicted parts, of the noisy case's run.
    ASSERT_TRUE(with_noise.has_noise_prediction);
    const LoopNoisePrediction& p = with_noise.noise_prediction;
    EXPECT_NEAR(std::stod(row[rounding]), p.rounding_normalised_rms_rths_error, 1e-5 * p.rounding_normalised_rms_rths_error);
    EXPECT_NEAR(std::stod(row[noise]), p.sensor_noise_normalised_rms_rths_error, 1e-5 * p.sensor_noise_normalised_rms_rths_error);
    EXPECT_NEAR(std::stod(row[predicted]), p.without_noise_normalised_rms_rths_error,
                1e-5 * p.without_noise_normalised_rms_rths_error);
    EXPECT_NEAR(std::stod(row[predicted_noisy]), p.with_noise_normalised_rms_rths_error,
                1e-5 * p.with_noise_normalised_rms_rths_error);
  }
  std::filesystem::remove_all(directory);
}

}  // namespace
