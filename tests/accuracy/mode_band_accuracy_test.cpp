#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>

#include "tests/accuracy/accuracy_setup.hpp"

// The split adaptive stage (examples/designs/thesis-hinf-robust-mode-band.json: the robust
// feedback, a quasi-static pair and a pair for the band at the structure's mode) against issue
// 14's goals, in emulation, deterministic (so each bound is a real check, not a timing):
//   - noise-free NRMS <= 0.01 from 2 to 30 Hz on the identified plant and on the physical rig
//     model, at the record's own scale (1.0, or less where the test matrix's 500 lb force rule
//     asks: below 14 Hz). The test matrix caps the scale at 0.2, where at 22-30 Hz the reference
//     peak is 12-30 counts of the rig's 16-bit DAC and the converters' rounding alone is
//     predicted at 0.006-0.012 (docs/synthesis.md, "The split stage");
//   - better than the single pair at 22-26 Hz, where the single pair's linear limit was;
//   - the linear loop with the stage at its equilibrium (the prediction every rths run prints)
//     agrees with the emulation, which starts the stage from (1, 0) and so carries its
//     convergence in the strong motion;
//   - P 2.5 and 3.5 without redesign; stable at 30 Hz at the rig's default rate limit.
// Measured values are in docs/synthesis.md, "The split stage".
namespace mode_band_accuracy_test {

using namespace rths::host;
using rths::accuracy::physical_setup;
using rths::accuracy::thesis_setup;

const char* const kSplit = "thesis-hinf-robust-mode-band.json";
const char* const kSinglePair = "thesis-hinf-robust-adaptive.json";
constexpr double kRecordScale = 1.0;

TestOutcome run(const TestSetup& setup) {
  TestRunOptions options;
  options.keep_history = false;
  options.predict_noise = true;
  return run_test(setup, options);
}

TestSetup on_plant(bool physical, const char* design, double hz, double max_scale = kRecordScale) {
  return physical ? physical_setup(design, hz, 3.0, false, max_scale)
                  : thesis_setup(design, hz, false, "floating_point", max_scale);
}

// Measured (identified / physical): at most 0.0088 / 0.0099 (14 and 26 Hz); 0.00033-0.0015 at
// 2-5 Hz. The emulation against the linear prediction: 0.95-1.40 times it (the stage's
// convergence from (1, 0) during the strong motion is the excess).
TEST(ModeBandAccuracy, NoiseFreeAtMostOnePercentFromTwoToThirtyHzOnBothPlants) {
  for (bool physical : {false, true}) {
    double worst = 0, worst_hz = 0;
    for (double hz : {2.0, 5.0, 10.0, 14.0, 17.0, 20.0, 22.0, 24.0, 26.0, 28.0, 30.0}) {
      const TestOutcome r = run(on_plant(physical, kSplit, hz));
      const char* plant = physical ? "physical" : "identified";
      ASSERT_TRUE(r.verdict.stable) << plant << ", " << hz << " Hz: " << r.verdict.reason;
      ASSERT_TRUE(r.has_noise_prediction) << plant << ", " << hz << " Hz";
      const double e = r.metrics.normalised_rms_rths_error;
      const double predicted = r.noise_prediction.without_noise_normalised_rms_rths_error;
      const auto& a = r.emulation.adaptation;
      std::printf("split stage, %s, %4.0f Hz: NRMS %.5f (predicted %.5f, floor %.5f); quasi-static (%.3f, %+.3f), mode "
                  "band (%.3f, %+.3f)\n",
                  plant, hz, e, predicted, r.floor_normalised_rms_rths_error, a.amplitude, a.lead_ticks,
                  a.mode_amplitude, a.mode_lead_ticks);
      EXPECT_TRUE(a.mode_band) << plant << ", " << hz << " Hz";
      EXPECT_FALSE(a.fallen_back) << plant << ", " << hz << " Hz";
      EXPECT_LE(e, 0.01) << plant << ", " << hz << " Hz";
      EXPECT_GE(e, 0.85 * predicted) << plant << ", " << hz << " Hz";
      EXPECT_LE(e, 1.5 * predicted) << plant << ", " << hz << " Hz";
      if (e > worst) worst = e, worst_hz = hz;
    }
    std::printf("split stage, %s: at most %.5f (at %.0f Hz)\n", physical ? "physical" : "identified", worst, worst_hz);
  }
}

// Measured: 0.60-0.72 times the single pair's error at 22, 24 and 26 Hz on both plants.
TEST(ModeBandAccuracy, BelowTheSinglePairWhereItsLinearLimitWas) {
  for (bool physical : {false, true}) {
    for (double hz : {22.0, 24.0, 26.0}) {
      const double split = run(on_plant(physical, kSplit, hz)).metrics.normalised_rms_rths_error;
      const double single = run(on_plant(physical, kSinglePair, hz)).metrics.normalised_rms_rths_error;
      std::printf("%s, %.0f Hz: split %.5f, single pair %.5f (%.2f)\n", physical ? "physical" : "identified", hz, split,
                  single, split / single);
      EXPECT_LT(split, 0.8 * single) << (physical ? "physical" : "identified") << ", " << hz << " Hz";
    }
  }
}

// The physical model with the SC6000's P gain at 2.5 and 3.5, no redesign, at the test matrix's
// scale: NRMS <= 0.02 at 2, 5 and 10 Hz and stable at 20 and 30 Hz (measured 2.5: 0.0007 /
// 0.0026 / 0.0041, stable to 30 Hz, diverging at 32; 3.5: 0.0004 / 0.0018 / 0.0034, the same).
TEST(ModeBandAccuracy, InnerLoopGainChangedWithoutRedesign) {
  for (double gain : {2.5, 3.5}) {
    for (double hz : {2.0, 5.0, 10.0}) {
      const TestOutcome r = run(physical_setup(kSplit, hz, gain));
      ASSERT_TRUE(r.verdict.stable) << "P " << gain << ", " << hz << " Hz: " << r.verdict.reason;
      std::printf("split stage, P %.1f, %.0f Hz: NRMS %.5f\n", gain, hz, r.metrics.normalised_rms_rths_error);
      EXPECT_LT(r.metrics.normalised_rms_rths_error, 0.02) << "P " << gain << ", " << hz << " Hz";
    }
    for (double hz : {20.0, 30.0})
      EXPECT_TRUE(run(physical_setup(kSplit, hz, gain)).verdict.stable) << "P " << gain << ", " << hz << " Hz";
  }
}

// With the rig's sensor noise at 30 Hz (reference peak 0.00076 in against 1e-4 in of LVDT noise)
// the noise gate holds both pairs at (1, 0) all through, and the run stays stable at the test
// matrix's scale and the rig's default rate limit, on both plants.
TEST(ModeBandAccuracy, UnderTheRigsNoiseAtThirtyHzTheGateHoldsBothPairs) {
  for (bool physical : {false, true}) {
    const TestSetup setup =
        physical ? physical_setup(kSplit, 30.0, 3.0, true) : thesis_setup(kSplit, 30.0, true);
    const TestOutcome r = run(setup);
    ASSERT_TRUE(r.verdict.stable) << r.verdict.reason;
    const auto& a = r.emulation.adaptation;
    std::printf("split stage with the rig's noise, %s, 30 Hz: NRMS %.4f\n", physical ? "physical" : "identified",
                r.metrics.normalised_rms_rths_error);
    EXPECT_EQ(a.min_amplitude, a.max_amplitude);
    EXPECT_EQ(a.min_mode_amplitude, a.max_mode_amplitude);
    EXPECT_EQ(a.min_mode_lead_ticks, a.max_mode_lead_ticks);
    EXPECT_EQ(a.mode_amplitude, 1.0);
  }
}

// The Q31 controller and filter with the split stage (the stage is single precision in every
// build): within 10 % of the double build at 10 and 22 Hz.
TEST(ModeBandAccuracy, Q31ControllerKeepsTheAccuracy) {
  for (double hz : {10.0, 22.0}) {
    const double e = run(thesis_setup(kSplit, hz, false, "floating_point", kRecordScale)).metrics.normalised_rms_rths_error;
    const TestOutcome q31 = run(thesis_setup(kSplit, hz, false, "q31", kRecordScale));
    ASSERT_TRUE(q31.verdict.stable) << hz << " Hz: " << q31.verdict.reason;
    std::printf("split stage, %.0f Hz: NRMS %.5f, Q31 controller %.5f\n", hz, e, q31.metrics.normalised_rms_rths_error);
    EXPECT_NEAR(q31.metrics.normalised_rms_rths_error, e, 0.1 * e) << hz << " Hz";
  }
}

}  // namespace mode_band_accuracy_test
