// Identification: a 0-10 Hz chirp through the thesis's G(s) (ZOH, 1024 Hz) with LVDT noise;
// the fit recovers G's coefficients and its response.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <random>

#include "host-tools/control_math/linear_system.hpp"
#include "host-tools/identify/identify_command.hpp"

namespace rths::host {
namespace {

const Polynomial kNumerator{4.529e9}, kDenominator{1, 577, 2.68e5, 6.28e7, 4.93e9};

void simulate_chirp(double noise_rms, double f_end, std::vector<double>& command, std::vector<double>& displacement) {
  const double rate = 1024, duration = 60;
  const StateSpace plant = zero_order_hold(realise(kNumerator, kDenominator), 1.0 / rate);
  std::mt19937 random(42);
  std::normal_distribution<double> noise(0.0, noise_rms);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(plant.states());
  const int n = static_cast<int>(duration * rate);
  for (int k = 0; k < n; ++k) {
    const double t = k / rate;
    // 0 -> 10 Hz linear chirp, faded in and out over 2 s and followed by 2 s at rest, so the
    // record starts and ends at rest (what `rths identify` asks of a log).
    const double fade = std::min({1.0, t / 2.0, std::max(0.0, (duration - 2.0 - t) / 2.0)});
    const double u = t < duration - 2.0 ? 0.1 * fade * std::sin(M_PI * f_end / (duration - 2.0) * t * t) : 0.0;
    command.push_back(u);
    displacement.push_back((plant.c * x)(0) + noise(random));
    x = plant.a * x + plant.b.col(0) * u;
  }
}

// A chirp that reaches the plant's poles (~40 Hz) determines every coefficient.
TEST(Identify, RecoversTheThesisCoefficientsFromAChirpToFortyHertz) {
  std::vector<double> u, y;
  simulate_chirp(0.0, 40, u, y);
  FitOptions options;
  options.band_high_hz = 40;
  const FitResult fit = fit_transfer_function(u, y, 1024, options);
  ASSERT_EQ(fit.denominator.size(), 5u);
  ASSERT_EQ(fit.numerator.size(), 1u);
  for (int i = 0; i < 5; ++i) EXPECT_NEAR(fit.denominator[i] / kDenominator[i], 1.0, 1e-3) << i;
  EXPECT_NEAR(fit.numerator[0] / kNumerator[0], 1.0, 1e-3);
  u.clear();
  y.clear();
  simulate_chirp(1e-4, 40, u, y);  // with the thesis's smallest LVDT noise: within 5 %
  const FitResult noisy = fit_transfer_function(u, y, 1024, options);
  for (int i = 0; i < 5; ++i) EXPECT_NEAR(noisy.denominator[i] / kDenominator[i], 1.0, 0.05) << i;
}

// The thesis's 0-10 Hz chirp: the response in the band (what the design uses) and the DC gain
// come out right; the individual coefficients do not (the s^4 term changes |G| in the band by
// 0.3 % at most, so the least-squares problem cannot pin it: measured, they come out ~2x off).
TEST(Identify, ThesisChirpWithLvdtNoiseGivesTheResponseInTheBandWithinOnePercent) {
  std::vector<double> u, y;
  simulate_chirp(1e-4, 10, u, y);
  const FitResult fit = fit_transfer_function(u, y, 1024, FitOptions{});
  for (double hz = 0.5; hz <= 10; hz += 0.5) {
    const std::complex<double> s(0, 2 * M_PI * hz);
    const auto truth = evaluate(kNumerator, s) / evaluate(kDenominator, s);
    const auto fitted = evaluate(fit.numerator, s) / evaluate(fit.denominator, s);
    EXPECT_LT(std::abs(fitted / truth - 1.0), 0.01) << hz;
  }
  EXPECT_NEAR((fit.numerator.back() / fit.denominator.back()) / (4.529e9 / 4.93e9), 1.0, 5e-3);
}

TEST(Identify, CommandReadsALogAndRefusesBadRows) {
  std::vector<double> u, y;
  simulate_chirp(0.0, 10, u, y);
  const std::string path = (std::filesystem::temp_directory_path() / "rths-synthesis-chirp.csv").string();
  {
    std::ofstream stream(path);
    stream << "time,command,measured_displacement\n";
    for (std::size_t k = 0; k < u.size(); ++k) stream << k / 1024.0 << "," << u[k] << "," << y[k] << "\n";
  }
  const CommandLog log = read_command_log(path, "command", "displacement", 0);
  EXPECT_NEAR(log.sample_rate_hz, 1024, 1e-3);  // from the printed time column
  EXPECT_EQ(log.command.size(), u.size());
  const std::string out = path + ".fit";
  EXPECT_EQ(identify_command({path, "--out", out}), 0);
  EXPECT_TRUE(std::filesystem::exists(out + "/fit.json"));
  {
    std::ofstream stream(path);
    stream << "time,command,measured_displacement\n0,1,2\n0.001,x,3\n";
  }
  try {
    read_command_log(path, "command", "displacement", 0);
    ADD_FAILURE() << "accepted a bad row";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("row 3"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("command"), std::string::npos) << e.what();
  }
  EXPECT_THROW(fit_transfer_function({1, 2, 3}, {1, 2}, 1024, FitOptions{}), std::invalid_argument);
}

// The plant of issue 13: the thesis's G with a lightly damped 67 Hz mode (a valve or specimen
// mode), logged with LVDT noise through a 0-100 Hz chirp.
const double kModeHz = 67, kModeDamping = 0.02;
void simulate_mode_plant_chirp(double noise_rms, std::vector<double>& command, std::vector<double>& displacement) {
  const double rate = 1024, duration = 60, f_end = 100, w = 2 * M_PI * kModeHz;
  const StateSpace plant = zero_order_hold(
      realise(scale(kNumerator, w * w), multiply(kDenominator, {1, 2 * kModeDamping * w, w * w})), 1.0 / rate);
  std::mt19937 random(7);
  std::normal_distribution<double> noise(0.0, noise_rms);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(plant.states());
  const int n = static_cast<int>(duration * rate);
  for (int k = 0; k < n; ++k) {
    const double t = k / rate;
    const double fade = std::min({1.0, t / 2.0, std::max(0.0, (duration - 2.0 - t) / 2.0)});
    const double u = t < duration - 2.0 ? 0.1 * fade * std::sin(M_PI * f_end / (duration - 2.0) * t * t) : 0.0;
    command.push_back(u);
    displacement.push_back((plant.c * x)(0) + noise(random));
    x = plant.a * x + plant.b.col(0) * u;
  }
}

std::string write_log(const std::string& name, const std::vector<double>& u, const std::vector<double>& y) {
  const std::string path = (std::filesystem::temp_directory_path() / ("rths-identify-" + name + ".csv")).string();
  std::ofstream stream(path);
  stream << "time,command,measured_displacement\n";
  for (std::size_t k = 0; k < u.size(); ++k) stream << k / 1024.0 << "," << u[k] << "," << y[k] << "\n";
  return path;
}

TEST(Identify, BandDefaultsToWhereTheCommandHasEnergy) {
  std::vector<double> u, y;
  simulate_chirp(0.0, 10, u, y);
  double low = 0, high = 0;
  band_with_energy(u, 1024, low, high);
  EXPECT_GT(high, 9.0);
  EXPECT_LT(high, 12.0);
  EXPECT_LT(low, 0.5);
  u.clear();
  y.clear();
  simulate_mode_plant_chirp(0.0, u, y);
  band_with_energy(u, 1024, low, high);
  EXPECT_GT(high, 95.0);
  EXPECT_LT(high, 115.0);
}

// A noisy log of a lightly damped plant: the old defaults (4 poles, 0.2-10 Hz) give an unstable
// fit (measured: a pole pair at 27.7 Hz with damping -0.32), which `rths identify` refuses (exit
// 3, nothing written); the order it picks by validation error over the band where the command
// has energy finds the 67 Hz mode within 2 % in frequency, stable, and reports the error per band.
TEST(Identify, NoisyLogOfALightlyDampedPlantUnstableFitRefusedChosenOrderFindsTheMode) {
  std::vector<double> u, y;
  simulate_mode_plant_chirp(1e-4, u, y);
  const std::string path = write_log("mode", u, y);
  double low = 0, high = 0;
  band_with_energy(u, 1024, low, high);
  FitOptions old_defaults;  // 4 poles, 0.2-10 Hz
  const FitResult four = fit_transfer_function(u, y, 1024, old_defaults);
  EXPECT_FALSE(four.stable);
  const std::string out = path + ".fit";  // --out DIR: the fit goes to DIR/fit.json
  std::filesystem::remove_all(out);
  testing::internal::CaptureStdout();
  testing::internal::CaptureStderr();
  EXPECT_EQ(identify_command({path, "--poles", "4", "--band", "0.2", "10", "--out", out}), 3);
  testing::internal::GetCapturedStdout();
  const std::string refusal = testing::internal::GetCapturedStderr();
  EXPECT_NE(refusal.find("UNSTABLE"), std::string::npos) << refusal;
  EXPECT_FALSE(std::filesystem::exists(out + "/fit.json"));

  FitOptions options;
  options.band_low_hz = low;
  options.band_high_hz = high;
  options.frequencies = 600;
  const OrderSelection selection = select_model_order(u, y, 1024, options, 2, 8);
  ASSERT_TRUE(selection.chosen.stable);
  EXPECT_GE(selection.chosen_poles, 6);
  double best = INFINITY;
  for (const auto& p : selection.chosen.poles) {
    const double hz = std::abs(p) / (2 * M_PI);
    if (std::abs(hz / kModeHz - 1) < std::abs(best / kModeHz - 1)) best = hz;
  }
  EXPECT_LT(std::abs(best / kModeHz - 1), 0.02) << best;
  ASSERT_EQ(selection.chosen.band_errors.size(), 4u);
  for (const BandError& b : selection.chosen.band_errors) EXPECT_LT(b.relative_error, 0.05) << b.low_hz << "-" << b.high_hz;
  testing::internal::CaptureStdout();
  EXPECT_EQ(identify_command({path, "--out", out}), 0);
  const std::string printed = testing::internal::GetCapturedStdout();
  EXPECT_NE(printed.find("<- chosen"), std::string::npos) << printed;
  EXPECT_NE(printed.find("fit error per band"), std::string::npos) << printed;
  EXPECT_TRUE(std::filesystem::exists(out + "/fit.json"));
}

}  // namespace
}  // namespace rths::host
