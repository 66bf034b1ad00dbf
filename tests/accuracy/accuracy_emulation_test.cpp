#include <gtest/gtest.h>

#include <cstdio>

#include "host-tools/run/rths_error_prediction.hpp"
#include "host-tools/design/design_file.hpp"
#include "tests/accuracy/accuracy_setup.hpp"

// Accuracy of the reference path in lockstep emulation (deterministic: virtual time, seeded
// noise, so a bound is a real check). The thesis worst-case test (El Centro x 0.1, the thesis
// rig with its default command rate limit 0.006 in/tick, identified plant), sensor noise off,
// at w = 2, 5 and 10 Hz: the normalised RMS RTHS error must stay below the stated bounds, in
// double and in the Q31 controller, and agree with the prediction of the linear loop model.
namespace {

using namespace rths::host;
using rths::accuracy::thesis_setup;

struct Case {
  double hz;
  double bound;  // noise-free normalised RMS RTHS error, emulation
};
// Bounds above the errors measured in this emulation (docs/synthesis.md, "Reference path"),
// the record scaled as the test matrix scales it (accuracy_setup.hpp). 2-tap FIR (the
// stability end): 0.0128 / 0.0194 / 0.0066 at 2 / 5 / 10 Hz; 3-tap FIR (the accuracy end):
// 0.00016 / 0.00035 / 0.0011.
constexpr Case kCases[] = {{2.0, 0.016}, {5.0, 0.024}, {10.0, 0.008}};
constexpr Case kCasesThreeTap[] = {{2.0, 0.0003}, {5.0, 0.0006}, {10.0, 0.0015}};

TEST(ReferencePathAccuracy, NoiseFreeErrorAtTwoFiveTenHzIsBelowItsBound) {
  for (const Case& c : kCases) {
    const TestOutcome fresh = run_test(thesis_setup("thesis-hinf-prefilter.json", c.hz, false));
    const TestOutcome old = run_test(thesis_setup("thesis-hinf.json", c.hz, false));
    ASSERT_TRUE(fresh.verdict.stable) << c.hz << " Hz: " << fresh.verdict.reason;
    ASSERT_TRUE(old.verdict.stable) << c.hz << " Hz: " << old.verdict.reason;
    const double e = fresh.metrics.normalised_rms_rths_error;
    std::printf("w %.0f Hz: reference path %.5f (bound %.3f), feedback only %.5f, floor %.5f\n", c.hz, e, c.bound,
                old.metrics.normalised_rms_rths_error, fresh.floor_normalised_rms_rths_error);
    EXPECT_LT(e, c.bound) << c.hz << " Hz";
    // and well below the feedback-only controller's error on the same test (4.3 / 4.3 / 7.2 x)
    EXPECT_LT(e, old.metrics.normalised_rms_rths_error / 3) << c.hz << " Hz";
    ASSERT_TRUE(fresh.has_floor);
  }
}

TEST(ReferencePathAccuracy, ThreeTapFirComesNearTheFloor) {
  for (const Case& c : kCasesThreeTap) {
    const TestOutcome fresh = run_test(thesis_setup("thesis-hinf-prefilter-3tap.json", c.hz, false));
    ASSERT_TRUE(fresh.verdict.stable) << c.hz << " Hz: " << fresh.verdict.reason;
    const double e = fresh.metrics.normalised_rms_rths_error;
    std::printf("w %.0f Hz: 3-tap reference path %.5f (bound %.4f), floor %.5f\n", c.hz, e, c.bound,
                fresh.floor_normalised_rms_rths_error);
    EXPECT_LT(e, c.bound) << c.hz << " Hz";
    // Within a factor of two of the floor of the tick, either side (a tracking path can beat
    // the floor a little: its residual lag can cancel part of the integrator's own error).
    EXPECT_LT(e, 2 * fresh.floor_normalised_rms_rths_error) << c.hz << " Hz";
    EXPECT_GT(e, 0.5 * fresh.floor_normalised_rms_rths_error) << c.hz << " Hz";
  }
}

TEST(ReferencePathAccuracy, Q31ControllerKeepsTheBounds) {
  for (const Case& c : kCases) {
    const TestOutcome q31 = run_test(thesis_setup("thesis-hinf-prefilter.json", c.hz, false, "q31"));
    ASSERT_TRUE(q31.verdict.stable) << c.hz << " Hz: " << q31.verdict.reason;
    std::printf("w %.0f Hz: Q31 %.5f\n", c.hz, q31.metrics.normalised_rms_rths_error);
    EXPECT_LT(q31.metrics.normalised_rms_rths_error, c.bound) << c.hz << " Hz";
  }
}

TEST(ReferencePathAccuracy, PredictionFromTheLinearLoopAgreesWithTheEmulation) {
  const HInfinityDesign d = design_h_infinity_from_file(rths::accuracy::source("examples/designs/thesis-hinf-prefilter.json"));
  for (const Case& c : kCases) {
    const TestSetup setup = thesis_setup("thesis-hinf-prefilter.json", c.hz, false);
    const TestOutcome outcome = run_test(setup);
    const RthsErrorPrediction p =
        predict_rths_error(setup.partition, d.plant, setup.coefficients, 0, setup.ground_acceleration, setup.ticks);
    ASSERT_TRUE(p.stable);
    const double e = outcome.metrics.normalised_rms_rths_error;
    std::printf("w %.0f Hz: predicted %.5f, emulated %.5f\n", c.hz, p.normalised_rms_rths_error, e);
    // The emulation adds converter quantisation (16-bit DAC and ADC codes) to the linear
    // model: within 20 % of the emulated error or 3e-4 absolute.
    EXPECT_NEAR(p.normalised_rms_rths_error, e, std::max(0.2 * e, 3e-4)) << c.hz << " Hz";
  }
}

TEST(ReferencePathAccuracy, RunSummaryPrintsTheFloorAndTheNoiseFreeError) {
  const TestSetup noisy = thesis_setup("thesis-hinf-prefilter.json", 5.0, true);
  TestRunOptions options;
  options.noise_free_companion = true;
  const TestOutcome outcome = run_test(noisy, options);
  ASSERT_TRUE(outcome.has_noise_free);
  ASSERT_TRUE(outcome.has_floor);
  const std::string text = summary_text(noisy, outcome);
  EXPECT_NE(text.find("floor of the tick"), std::string::npos) << text;
  EXPECT_NE(text.find("without sensor noise"), std::string::npos) << text;
  // The floor printed is the one computed independently of the run here.
  const double floor = one_tick_floor_error(noisy.partition, noisy.ground_acceleration, 1.0 / 1024, outcome.rths.size());
  EXPECT_DOUBLE_EQ(floor, outcome.floor_normalised_rms_rths_error);
  char expected[64];
  std::snprintf(expected, sizeof expected, "normalised RMS RTHS error %.4g", floor);
  EXPECT_NE(text.find(expected), std::string::npos) << text;
}

TEST(OneTickFloor, IsTheIntegratorsSecondOrderError) {
  // The floor is the Chen-Ricles step's own error: halving the period divides it by about four.
  const TestSetup setup = thesis_setup("thesis-hinf.json", 10.0, false);
  const std::vector<double>& ground = setup.ground_acceleration;
  std::vector<double> fine(2 * ground.size());
  for (std::size_t k = 0; k < fine.size(); ++k) {
    const std::size_t i = k / 2;
    fine[k] = k % 2 == 0 || i + 1 >= ground.size() ? ground[i] : 0.5 * (ground[i] + ground[i + 1]);
  }
  const double coarse_error = one_tick_floor_error(setup.partition, ground, 1.0 / 1024, setup.ticks);
  const double fine_error = one_tick_floor_error(setup.partition, fine, 1.0 / 2048, 2 * setup.ticks);
  EXPECT_GT(coarse_error / fine_error, 3.0);
  EXPECT_LT(coarse_error / fine_error, 5.0);
}

}  // namespace
