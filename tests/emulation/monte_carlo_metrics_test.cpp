// Issue 13: the metrics a lab compares across papers (host-tools/run/rths_metrics.hpp) and the
// Monte Carlo sweep (host-tools/sweep/monte_carlo.hpp): each figure against its definition on
// signals whose answer is known, bad Monte Carlo plans refused with the field named, and a small
// seeded study of the thesis case end to end.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>

#include "host-tools/config/config_error.hpp"
#include "host-tools/config/json_fields.hpp"
#include "host-tools/run/rths_metrics.hpp"
#include "host-tools/sweep/monte_carlo.hpp"
#include "host-tools/sweep/sweep_command.hpp"
#include "host-tools/sweep/sweep_file.hpp"

namespace rths::host {
namespace {

const std::string kSource = RTHS_SOURCE_DIR;

// A broadband signal, 1-10 Hz (300 tones of random frequency and phase, so that its spectrum is
// continuous like a structure's response), evaluated at any time: a delay of a fraction of a
// tick is exact; plus white measurement noise.
void delayed(double delay_s, double noise_rms, std::vector<double>& desired, std::vector<double>& measured) {
  std::mt19937 random(3);
  std::uniform_real_distribution<double> frequency(1.0, 10.0), phase(0.0, 2 * M_PI);
  std::vector<std::pair<double, double>> tones;
  for (int i = 0; i < 300; ++i) tones.push_back({frequency(random), phase(random)});
  const auto signal = [&](double t) {
    double sum = 0;
    for (const auto& [f, p] : tones) sum += std::sin(2 * M_PI * f * t + p) / std::sqrt(150.0);
    return sum;
  };
  std::normal_distribution<double> noise(0.0, noise_rms);
  for (int k = 0; k < 20480; ++k) {
    const double t = k / 1024.0;
    desired.push_back(signal(t));
    measured.push_back(signal(t - delay_s) + noise(random));
  }
}

TEST(RthsMetrics, CrossSpectrumDelayRecoversFractionalLagsAndLeadsUnderNoise) {
  for (double delay : {0.00062, -0.00062, 0.0031}) {
    for (double noise : {0.0, 0.5}) {  // 0.5 RMS against a signal of RMS 1
      std::vector<double> d, m;
      delayed(delay, noise, d, m);
      double low = 0, high = 0;
      const double estimate = cross_spectrum_delay(d, m, 1.0 / 1024, &low, &high);
      // within a tenth of a tick (the record does not start or end at rest: some leakage)
      EXPECT_NEAR(estimate, delay, 1e-4) << delay << " s, noise " << noise;
      EXPECT_GT(low, 0.5);  // the band is where the signal is
      EXPECT_LT(low, 1.5);
      EXPECT_GT(high, 8.5);
      EXPECT_LT(high, 12.0);
    }
  }
}

// RMS error over the reference's standard deviation: x = 1.1 x_ref gives 0.1 exactly (whole
// periods of a zero-mean sine); tracking likewise; the peak tracking error over the desired peak.
TEST(RthsMetrics, StandardDeviationNormalisationsFollowTheirDefinitions) {
  std::vector<double> reference, rths, desired, measured;
  for (int k = 0; k < 4096; ++k) {
    const double s = std::sin(2 * M_PI * k / 256.0);
    reference.push_back(s);
    rths.push_back(1.1 * s);
    desired.push_back(2 * s);
    measured.push_back(2 * s * 0.95);
  }
  const RthsMetrics m = compute_rths_metrics(rths, reference, desired, measured, 1.0 / 1024);
  EXPECT_NEAR(m.rms_rths_error_over_reference_std, 0.1, 1e-9);
  EXPECT_NEAR(m.rms_tracking_error_over_desired_std, 0.05, 1e-9);
  EXPECT_NEAR(m.normalised_peak_tracking_error, 0.05, 1e-9);
  EXPECT_NEAR(m.peak_tracking_error, 0.1, 1e-9);
}

TEST(MonteCarlo, PercentilesFollowTheirDefinition) {
  std::vector<double> values;
  for (int i = 100; i >= 1; --i) values.push_back(i);  // unsorted on purpose
  EXPECT_DOUBLE_EQ(percentile(values, 0.5), 50.5);
  EXPECT_DOUBLE_EQ(percentile(values, 0.05), 1 + 0.05 * 99);
  EXPECT_DOUBLE_EQ(percentile(values, 0.95), 1 + 0.95 * 99);
  const Distribution d = distribution_of(values);
  EXPECT_EQ(d.count, 100u);
  EXPECT_DOUBLE_EQ(d.worst, 100);
  EXPECT_TRUE(std::isnan(distribution_of({}).median));
}

std::string write_plan(const std::string& name, const nlohmann::json& monte_carlo,
                       const nlohmann::json& settings = nlohmann::json::object()) {
  nlohmann::json plan = {{"name", name},
                         {"base_test", kSource + "/examples/tests/thesis-worst-case-5hz.json"},
                         {"monte_carlo", monte_carlo}};
  if (!settings.empty()) plan["set"] = settings;
  const std::string path = (std::filesystem::temp_directory_path() / ("rths-monte-carlo-" + name + ".json")).string();
  std::ofstream(path) << plan.dump(2);
  return path;
}

TEST(MonteCarlo, BadPlansAreRefusedWithTheFieldNamed) {
  const nlohmann::json stiffness = {{"path", "rig.specimen.stiffness"}, {"min", 8000}, {"max", 9000}};
  const auto refused = [](const std::string& name, const nlohmann::json& mc, const std::string& field) {
    try {
      read_sweep_file(write_plan(name, mc));
      ADD_FAILURE() << name << ": accepted";
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << name << ": " << e.what();
    }
  };
  refused("zero-draws", {{"draws", 0}, {"parameters", {stiffness}}}, "/monte_carlo/draws");
  refused("huge-draws", {{"draws", 1e9}, {"parameters", {stiffness}}}, "/monte_carlo/draws");
  refused("fractional-draws", {{"draws", 2.5}, {"parameters", {stiffness}}}, "/monte_carlo/draws");
  refused("no-parameters", {{"draws", 5}, {"parameters", nlohmann::json::array()}}, "/monte_carlo/parameters");
  refused("min-above-max", {{"draws", 5}, {"parameters", {{{"path", "rig.specimen.stiffness"}, {"min", 9000}, {"max", 8000}}}}},
          "/monte_carlo/parameters/0/min");
  refused("nan-mean", {{"draws", 5}, {"parameters", {{{"path", "rig.specimen.stiffness"}, {"mean", "NaN"}, {"std", 1}}}}},
          "/monte_carlo/parameters/0/mean");
  refused("negative-std", {{"draws", 5}, {"parameters", {{{"path", "rig.specimen.stiffness"}, {"mean", 1}, {"std", -1}}}}},
          "/monte_carlo/parameters/0/std");
  refused("two-kinds", {{"draws", 5}, {"parameters", {{{"path", "rig.specimen.stiffness"}, {"min", 1}, {"max", 2}, {"mean", 1}}}}},
          "/monte_carlo/parameters/0");
  refused("misspelt", {{"draws", 5}, {"parameters", {stiffness}}, {"seeds", 3}}, "seeds");
}

// Four seeded draws of the thesis case, end to end: the same seed draws the same values, the
// report counts the stable draws as draws.csv lists them, and its distribution is ordered.
// (Measured: a specimen 1.1 % stiffer than the partition assumes, 8697 lb/in, is judged
// unstable, its free vibration growing x2 after the record; 8662 lb/in is stable.)
TEST(MonteCarlo, SmallSeededStudyOfTheThesisCaseRuns) {
  const nlohmann::json mc = {{"draws", 4},
                             {"seed", 11},
                             {"parameters",
                              {{{"path", "rig.specimen.stiffness"}, {"mean", 8600}, {"std", 200}},
                               {{"path", "rig.sensors.noise_seed"}, {"min", 1}, {"max", 1000}, {"integer", true}}}}};
  // The thesis rig's default, set explicitly: the report must say what "set" changed.
  const std::string path = write_plan("small", mc, {{"rig.sensors.dac_noise_shaping", false}});
  const SweepPlan a = read_sweep_file(path), b = read_sweep_file(path);
  ASSERT_EQ(a.draws.drawn.size(), 4u);
  for (std::size_t i = 0; i < 4; ++i) EXPECT_EQ(a.draws.drawn[i], b.draws.drawn[i]);
  EXPECT_TRUE(a.draws.drawn[0][1].is_number_integer());
  const std::string out = (std::filesystem::temp_directory_path() / "rths-monte-carlo-small").string();
  std::filesystem::remove_all(out);
  testing::internal::CaptureStdout();
  ASSERT_EQ(sweep_command({path, "--out", out, "--no-plots"}), 0);
  const std::string printed = testing::internal::GetCapturedStdout();
  std::ifstream draws(out + "/draws.csv");
  std::string header, line;
  std::getline(draws, header);
  int rows = 0, stable = 0;
  while (std::getline(draws, line)) {
    ++rows;
    // draw, two parameters, stable
    std::size_t comma = 0;
    for (int i = 0; i < 3; ++i) comma = line.find(',', comma) + 1;
    stable += line[comma] == '1';
  }
  EXPECT_EQ(rows, 4);
  EXPECT_GE(stable, 2);
  EXPECT_NE(printed.find("Stable: " + std::to_string(stable) + " of 4 draws"), std::string::npos) << printed;
  std::ifstream report_file(out + "/report.md");
  const std::string report((std::istreambuf_iterator<char>(report_file)), std::istreambuf_iterator<char>());
  EXPECT_NE(report.find("Set for every draw: `rig.sensors.dac_noise_shaping` = `false`."), std::string::npos) << report;
  std::ifstream distributions(out + "/distributions.csv");
  std::getline(distributions, header);
  ASSERT_TRUE(std::getline(distributions, line));  // normalised_rms_rths_error
  double median = 0, p5 = 0, p95 = 0, worst = 0;
  const std::string prefix = "normalised_rms_rths_error," + std::to_string(stable) + ",%lf,%lf,%lf,%lf";
  ASSERT_EQ(std::sscanf(line.c_str(), prefix.c_str(), &median, &p5, &p95, &worst), 4) << line;
  EXPECT_LE(p5, median);
  EXPECT_LE(median, p95);
  EXPECT_LE(p95, worst);
  EXPECT_GT(p5, 0);
}

}  // namespace
}  // namespace rths::host
