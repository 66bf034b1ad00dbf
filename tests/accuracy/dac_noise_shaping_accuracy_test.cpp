#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "host-tools/run/loop_noise_prediction.hpp"
#include "tests/accuracy/accuracy_setup.hpp"

// The DAC's rounding noise-shaped by the firmware (rig sensors.dac_noise_shaping,
// firmware/io/dac_noise_shaping.hpp) at the test matrix's scale cap 0.2, where at 24-30 Hz the
// reference peak is 12-25 counts of the thesis rig's 16-bit DAC and its rounding is the largest
// part of the noise-free error left (docs/synthesis.md, "The split stage"). Emulated with the
// split stage, noise off, deterministic; and the prediction's differenced rounding against an
// impulse response summed tick by tick.
namespace dac_noise_shaping_accuracy_test {

using namespace rths::host;
using rths::accuracy::physical_setup;
using rths::accuracy::thesis_setup;

const char* const kSplit = "thesis-hinf-robust-mode-band.json";

TestOutcome run(TestSetup setup, bool shaped) {
  setup.rig.firmware.dac_noise_shaping = shaped;
  TestRunOptions options;
  options.keep_history = false;
  options.predict_noise = true;
  return run_test(setup, options);
}

// The Gramian route against the impulse response of the cascade summed directly: an
// independent computation of sum_k (h(k) - h(k-1))^2.
TEST(DacNoiseShapingPrediction, DifferencedRoundingVarianceIsTheDifferencedImpulseResponsesEnergy) {
  StateSpace system;
  system.a = Eigen::MatrixXd(3, 3);
  system.a << 0.9, 0.2, 0.0, -0.3, 0.7, 0.1, 0.0, 0.05, -0.4;
  system.b = Eigen::MatrixXd(3, 2);
  system.b << 1.0, 0.3, 0.0, -0.5, 0.4, 0.2;
  system.c = Eigen::MatrixXd(1, 3);
  system.c << 0.5, -1.0, 2.0;
  system.d = Eigen::MatrixXd(1, 2);
  system.d << 0.25, -0.1;
  for (int input : {0, 1}) {
    double previous = 0, energy = 0, plain = 0;
    Eigen::VectorXd state = Eigen::VectorXd::Zero(3);
    for (int k = 0; k < 4000; ++k) {
      const double u = k == 0 ? 1.0 : 0.0;
      const double h = (system.c * state)(0) + system.d(0, input) * u;
      state = system.a * state + system.b.col(input) * u;
      energy += (h - previous) * (h - previous);
      plain += h * h;
      previous = h;
    }
    EXPECT_NEAR(differenced_white_noise_output_variance(system, input, 0), energy, 1e-12 * energy) << "input " << input;
    EXPECT_NEAR(white_noise_output_variance(system, input, 0), plain, 1e-12 * plain) << "input " << input;
  }
}

// Measured (noise off, scale 0.2, split stage): identified plant 0.0108 / 0.0119 / 0.0123 at
// 24 / 26 / 30 Hz plain, 0.0095 / 0.0103 / 0.0086 shaped; physical model 0.0110 / 0.0132 /
// 0.0134 plain, 0.0102 / 0.0117 / 0.0100 shaped. The DAC's predicted part falls 6.8 / 6.2 / 5.3
// times, as |1 - z^-1| at w (0.147 / 0.159 / 0.184); what is left is the displacement ADC's
// rounding and the loop's own error. Emulated over predicted: 1.12-1.41 shaped, 0.90-1.21 plain.
TEST(DacNoiseShapingAccuracy, LowersTheNoiseFreeErrorAtHighWAsTheDifferencedRoundingPredicts) {
  for (bool physical : {false, true}) {
    for (double hz : {24.0, 26.0, 30.0}) {
      const TestSetup setup = physical ? physical_setup(kSplit, hz, 3.0, false) : thesis_setup(kSplit, hz, false);
      const TestOutcome plain = run(setup, false), shaped = run(setup, true);
      const char* plant = physical ? "physical" : "identified";
      ASSERT_TRUE(plain.verdict.stable && shaped.verdict.stable) << plant << ", " << hz << " Hz";
      ASSERT_TRUE(plain.has_noise_prediction && shaped.has_noise_prediction) << plant << ", " << hz << " Hz";
      const double e_plain = plain.metrics.normalised_rms_rths_error, e_shaped = shaped.metrics.normalised_rms_rths_error;
      const LoopNoisePrediction& p_plain = plain.noise_prediction;
      const LoopNoisePrediction& p_shaped = shaped.noise_prediction;
      std::printf("%s, %.0f Hz, scale 0.2: plain %.5f (predicted %.5f, DAC part %.5f), shaped %.5f (predicted %.5f, "
                  "DAC part %.5f)\n",
                  plant, hz, e_plain, p_plain.without_noise_normalised_rms_rths_error,
                  p_plain.command_rounding_rms / plain.metrics.reference_peak, e_shaped,
                  p_shaped.without_noise_normalised_rms_rths_error,
                  p_shaped.command_rounding_rms / shaped.metrics.reference_peak);
      // The DAC's part through 1 - z^-1: 2 sin(pi w / 1024) is 0.15-0.18 at 24-30 Hz.
      const double factor = p_shaped.command_rounding_rms / p_plain.command_rounding_rms;
      const double at_w = 2 * std::sin(3.14159265358979 * hz / 1024);
      EXPECT_GT(factor, 0.5 * at_w) << plant << ", " << hz << " Hz";
      EXPECT_LT(factor, 2.0 * at_w) << plant << ", " << hz << " Hz";
      EXPECT_LT(e_shaped, 0.93 * e_plain) << plant << ", " << hz << " Hz";
      EXPECT_GE(e_shaped, 0.85 * p_shaped.without_noise_normalised_rms_rths_error) << plant << ", " << hz << " Hz";
      // As for the split stage without shaping (mode_band_accuracy_test.cpp): the prediction
      // freezes the stage at its equilibrium, the emulation starts it at (1, 0).
      EXPECT_LE(e_shaped, 1.5 * p_shaped.without_noise_normalised_rms_rths_error) << plant << ", " << hz << " Hz";
    }
  }
}

}  // namespace dac_noise_shaping_accuracy_test
