#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "host-tools/run/loop_noise_prediction.hpp"
#include "host-tools/run/rths_error_prediction.hpp"
#include "tests/accuracy/accuracy_setup.hpp"

// The converters' rounding and the sensors' noise in the RTHS error, predicted through the linear
// loop (host-tools/run/loop_noise_prediction.hpp). With the sensor noise off the emulation still
// rounds the command to DAC counts and x_m and the force to ADC counts. At 30 Hz under the test
// matrix's scale cap (0.2) the reference peak is 0.00076 in, 12 counts of the thesis rig's
// 16-bit DAC, and the "noise-free" error there is as much rounding as tracking. The checks: the
// white-noise model's variance against a direct sum, and its prediction against the emulation,
// which rounds real signals and draws real noise and shares no code with it. Measured values are
// in docs/synthesis.md, "The converters' share".
namespace loop_noise_prediction_test {

using namespace rths;
using namespace rths::host;
using rths::accuracy::thesis_setup;

// The doubling sum against the impulse response summed term by term (a random stable system),
// and a first-order system's closed form b^2 c^2 / (1 - a^2).
TEST(LoopNoisePrediction, WhiteNoiseVarianceIsTheImpulseResponsesEnergy) {
  StateSpace first;
  first.a = Eigen::MatrixXd::Constant(1, 1, 0.9);
  first.b = Eigen::MatrixXd::Constant(1, 1, 2.0);
  first.c = Eigen::MatrixXd::Constant(1, 1, 0.5);
  first.d = Eigen::MatrixXd::Zero(1, 1);
  EXPECT_NEAR(white_noise_output_variance(first, 0, 0), 1.0 / (1 - 0.81), 1e-12);

  std::mt19937 random(7);
  std::normal_distribution<double> normal;
  StateSpace s;
  s.a = Eigen::MatrixXd::NullaryExpr(6, 6, [&] { return normal(random); });
  s.a *= 0.97 / spectral_radius(s.a);
  s.b = Eigen::MatrixXd::NullaryExpr(6, 2, [&] { return normal(random); });
  s.c = Eigen::MatrixXd::NullaryExpr(1, 6, [&] { return normal(random); });
  s.d = Eigen::MatrixXd::Zero(1, 2);
  for (int input = 0; input < 2; ++input) {
    double sum = 0;
    Eigen::VectorXd x = s.b.col(input);
    for (int k = 0; k < 20000; ++k) {
      const double y = (s.c * x)(0, 0);
      sum += y * y;
      x = s.a * x;
    }
    EXPECT_NEAR(white_noise_output_variance(s, input, 0), sum, 1e-9 * sum) << "input " << input;
  }
  StateSpace unstable = first;
  unstable.a(0, 0) = 1.0;
  EXPECT_THROW(white_noise_output_variance(unstable, 0, 0), std::invalid_argument);
}

// One count of each converter of the thesis rig, in inches and pounds: the command's 16-bit DAC
// over +-10 V at 0.2 in/V, the 18-bit ADCs at 0.2 in/V and 220 lb/V; an 18-bit DAC's count is a
// quarter of the 16-bit one's.
TEST(LoopNoisePrediction, StepsAreOneCountOfEachConverter) {
  TestSetup setup = thesis_setup("thesis-hinf.json", 5.0, false);
  ConverterSteps steps = converter_steps(setup.rig.emulated.sensors);
  EXPECT_NEAR(steps.command, 0.2 * 10 / 32768.0, 1e-15);
  EXPECT_NEAR(steps.displacement, 0.2 * 10 / 131072.0, 1e-15);
  EXPECT_NEAR(steps.force, 220.0 * 10 / 131072.0, 1e-12);
  setup.rig.emulated.sensors.dac_bits = 18;
  EXPECT_NEAR(converter_steps(setup.rig.emulated.sensors).command, steps.command / 4, 1e-15);
}

TestOutcome run_predicted(const TestSetup& setup) {
  TestRunOptions options;
  options.keep_history = false;
  options.predict_noise = true;
  return run_test(setup, options);
}

TestSetup scaled(TestSetup setup, double factor) {
  for (double& a : setup.ground_acceleration) a *= factor;
  setup.ground_motion_scale *= factor;
  return setup;
}

TestSetup with_dac_bits(TestSetup setup, int bits) {
  setup.rig.emulated.sensors.dac_bits = bits;  // what the rig's DAC resolves
  setup.rig.firmware.dac_bits = bits;          // what the firmware writes
  return setup;
}

// The emulation against the prediction at 30 Hz, noise off, for two feedbacks without a stage
// (a stage moves during the run, and the prediction freezes it: docs/synthesis.md gives that
// case's figures): under the test matrix's scale (12 DAC counts of reference peak) the emulated
// error is far above the linear loop's own (measured 0.0130 against 0.0069, robust design);
// the loop's error and the predicted rounding in quadrature come within 10 % of it with the
// rig's 16-bit DAC (measured 1.4 % and 2.4 %) and at a five times larger scale (62 counts,
// where the rounding is small beside the loop's error: 0.1 % and 0.5 %), within 15 % with an
// 18-bit DAC (measured 10.5 % and 6.6 % low: the displacement ADC's rounding, then the larger
// share, is less white than the model takes it).
TEST(LoopNoisePrediction, ExplainsTheNoiseFreeErrorAtThirtyHertz) {
  for (const char* design : {"thesis-hinf-robust.json", "thesis-hinf.json"}) {
    const TestSetup matrix = thesis_setup(design, 30.0, false);
    ASSERT_NEAR(matrix.ground_motion_scale, 0.2, 1e-12);
    const struct {
      const char* what;
      TestSetup setup;
      double tolerance;
    } cases[] = {{"the test matrix's scale", matrix, 0.10},
                 {"an 18-bit DAC", with_dac_bits(matrix, 18), 0.15},
                 {"five times the scale", scaled(matrix, 5.0), 0.10}};
    double excess_16 = 0, excess_18 = 0;
    for (const auto& c : cases) {
      const TestOutcome run = run_predicted(c.setup);
      ASSERT_TRUE(run.verdict.stable) << design << ", " << c.what << ": " << run.verdict.reason;
      ASSERT_TRUE(run.has_noise_prediction) << design << ", " << c.what;
      const LoopNoisePrediction& q = run.noise_prediction;
      const double emulated = run.metrics.normalised_rms_rths_error;
      std::printf("%s, %s: emulated %.5f, linear loop %.5f, rounding %.5f, both %.5f\n", design, c.what, emulated,
                  q.linear_normalised_rms_rths_error, q.rounding_normalised_rms_rths_error,
                  q.without_noise_normalised_rms_rths_error);
      EXPECT_DOUBLE_EQ(q.sensor_noise_normalised_rms_rths_error, 0.0) << "noise off";
      EXPECT_NEAR(emulated / q.without_noise_normalised_rms_rths_error, 1.0, c.tolerance) << design << ", " << c.what;
      const double excess = emulated * emulated - q.linear_normalised_rms_rths_error * q.linear_normalised_rms_rths_error;
      if (&c == &cases[0]) {
        excess_16 = excess;
        EXPECT_GT(emulated, 1.3 * q.linear_normalised_rms_rths_error) << design << ": the rounding is a visible part";
      }
      if (&c == &cases[1]) excess_18 = excess;
    }
    // The DAC is the larger share on this rig: a count four times finer takes away more than
    // half of the emulated excess over the loop's own error.
    EXPECT_LT(excess_18, 0.5 * excess_16) << design;
  }
}

// With the rig's sensor noise (LVDT 1e-4 in, load cell 0.2 lb RMS, white per tick) at 25 and
// 30 Hz, where it is most of the error: the prediction with noise within 10 % of the emulated
// error (measured: thesis design 0.0489 / 0.0774 against 0.0502 / 0.0764, robust 0.0706 /
// 0.1139 against 0.0736 / 0.1105), and the LVDT's noise the larger part.
TEST(LoopNoisePrediction, ExplainsTheNoisyErrorAtHighW) {
  for (const char* design : {"thesis-hinf.json", "thesis-hinf-robust.json"}) {
    for (double hz : {25.0, 30.0}) {
      const TestOutcome run = run_predicted(thesis_setup(design, hz, true));
      ASSERT_TRUE(run.verdict.stable) << design << ", " << hz << " Hz: " << run.verdict.reason;
      ASSERT_TRUE(run.has_noise_prediction);
      const LoopNoisePrediction& p = run.noise_prediction;
      const double emulated = run.metrics.normalised_rms_rths_error;
      std::printf("%s, %.0f Hz with noise: emulated %.5f, predicted %.5f (noise %.5f: LVDT %.3g in, load cell %.3g in)\n",
                  design, hz, emulated, p.with_noise_normalised_rms_rths_error, p.sensor_noise_normalised_rms_rths_error,
                  p.displacement_noise_rms, p.force_noise_rms);
      EXPECT_NEAR(emulated / p.with_noise_normalised_rms_rths_error, 1.0, 0.10) << design << ", " << hz << " Hz";
      EXPECT_GT(p.sensor_noise_normalised_rms_rths_error, 2 * p.without_noise_normalised_rms_rths_error);
      EXPECT_GT(p.displacement_noise_rms, 2 * p.force_noise_rms);
    }
  }
}

// A 1-DOF Chen-Ricles run that asks for it (rths run and rths sweep do) has it, also on the
// physical rig model (linearised at the centred piston), and there the prediction is within 2 %
// of the emulation at 6 Hz (measured 0.08347 against 0.08287, the rounding 1e-4).
TEST(LoopNoisePrediction, EveryOneDofRunReportsItAlsoOnThePhysicalModel) {
  const TestSetup setup = rths::accuracy::physical_setup("thesis-hinf.json", 6.0, 3.0);
  const TestOutcome run = run_predicted(setup);
  ASSERT_TRUE(run.verdict.stable) << run.verdict.reason;
  EXPECT_FALSE(run_test(setup).has_noise_prediction) << "off by default";
  ASSERT_TRUE(run.has_noise_prediction);
  EXPECT_NEAR(run.metrics.normalised_rms_rths_error / run.noise_prediction.without_noise_normalised_rms_rths_error, 1.0, 0.02);
  EXPECT_GT(run.noise_prediction.rounding_normalised_rms_rths_error, 0.0);
  const nlohmann::json summary = summary_json(setup, run);
  ASSERT_TRUE(summary.contains("predicted"));
  EXPECT_DOUBLE_EQ(summary["predicted"]["converter_rounding_normalised_rms_rths_error"].get<double>(),
                   run.noise_prediction.rounding_normalised_rms_rths_error);
}

}  // namespace loop_noise_prediction_test
