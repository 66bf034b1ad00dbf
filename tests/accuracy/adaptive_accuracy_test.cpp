#include <gtest/gtest.h>

#include <cstdio>

#include "tests/accuracy/accuracy_setup.hpp"

// The adaptive amplitude and lead stage (firmware/signal/adaptive_tracking.hpp) in lockstep
// emulation, deterministic (virtual time, no noise unless stated, seeded when stated), so that
// each bound is a real check of accuracy, not a timing. examples/designs/thesis-hinf-adaptive.json
// is the feedback of thesis-hinf.json with the stage in front; the goals are checked on
// the plant the design was made for and on the physical rig model with the SC6000's P gain
// changed without redesign.
namespace {

using namespace rths::host;
using rths::accuracy::physical_setup;
using rths::accuracy::thesis_setup;

constexpr const char* kAdaptive = "thesis-hinf-adaptive.json";
constexpr const char* kLinear = "thesis-hinf.json";

struct AdaptiveCase {
  double hz;
  double bound;
};

void expect_stage_inside_its_bounds(const TestOutcome& outcome, double hz) {
  const rths::AdaptationOutcome& a = outcome.emulation.adaptation;
  ASSERT_TRUE(a.enabled) << hz << " Hz";
  EXPECT_FALSE(a.fallen_back) << hz << " Hz";
  EXPECT_GE(a.min_amplitude, 0.8 - 1e-6) << hz << " Hz";  // the bounds are held in single precision
  EXPECT_LE(a.max_amplitude, 1.2 + 1e-6) << hz << " Hz";
  EXPECT_GE(a.min_lead_ticks, -2.0) << hz << " Hz";
  EXPECT_LE(a.max_lead_ticks, 2.0) << hz << " Hz";
}

// Identified plant (the design's), noise off. Measured (docs/synthesis.md, "Adaptive amplitude
// and lead"): 0.00031 / 0.00092 / 0.00177 at 2 / 5 / 10 Hz, against 0.119 / 0.081 / 0.047 for the
// same feedback without the stage, and the floor of the tick 0.00010 / 0.00053 / 0.0015. (The
// plain fit, before the weighting at the mode: 0.00032 / 0.00078 / 0.0048.)
TEST(AdaptiveTrackingAccuracy, DesignPlantTwoFiveTenHzBelowBoundsAndFarBelowTheLinearDesign) {
  for (const AdaptiveCase& c : {AdaptiveCase{2.0, 0.0006}, AdaptiveCase{5.0, 0.0012}, AdaptiveCase{10.0, 0.0025}}) {
    const TestOutcome adaptive = run_test(thesis_setup(kAdaptive, c.hz, false));
    const TestOutcome linear = run_test(thesis_setup(kLinear, c.hz, false));
    ASSERT_TRUE(adaptive.verdict.stable) << c.hz << " Hz: " << adaptive.verdict.reason;
    const double e = adaptive.metrics.normalised_rms_rths_error;
    const rths::AdaptationOutcome& a = adaptive.emulation.adaptation;
    std::printf("w %.0f Hz: adaptive %.5f (bound %.4f), feedback only %.5f, floor %.5f; amplitude %.4f, lead %.3f ticks\n",
                c.hz, e, c.bound, linear.metrics.normalised_rms_rths_error, adaptive.floor_normalised_rms_rths_error,
                a.amplitude, a.lead_ticks);
    EXPECT_LT(e, c.bound) << c.hz << " Hz";
    EXPECT_LT(e, linear.metrics.normalised_rms_rths_error / 9) << c.hz << " Hz";
    expect_stage_inside_its_bounds(adaptive, c.hz);
    // The feedback alone arrives about 0.6 ms early and 2-3 % low at these w: the stage must
    // have found a lag (negative lead) and a gain above one, not merely stayed put.
    EXPECT_LT(a.lead_ticks, -0.3) << c.hz << " Hz";
    EXPECT_GT(a.amplitude, 1.005) << c.hz << " Hz";
  }
}

// The same in the Q31 controller: the stage feeds the Q31 controller's input.
TEST(AdaptiveTrackingAccuracy, Q31ControllerKeepsTheBounds) {
  for (const AdaptiveCase& c : {AdaptiveCase{2.0, 0.0006}, AdaptiveCase{5.0, 0.0012}, AdaptiveCase{10.0, 0.0025}}) {
    const TestOutcome q31 = run_test(thesis_setup(kAdaptive, c.hz, false, "q31"));
    const TestOutcome floating = run_test(thesis_setup(kAdaptive, c.hz, false));
    ASSERT_TRUE(q31.verdict.stable) << c.hz << " Hz: " << q31.verdict.reason;
    const double e = q31.metrics.normalised_rms_rths_error;
    std::printf("w %.0f Hz: adaptive, Q31 controller %.5f, double %.5f\n", c.hz, e,
                floating.metrics.normalised_rms_rths_error);
    EXPECT_LT(e, c.bound) << c.hz << " Hz";
    EXPECT_NEAR(e, floating.metrics.normalised_rms_rths_error, 0.1 * floating.metrics.normalised_rms_rths_error + 2e-5)
        << c.hz << " Hz";
  }
}

// Between the quasi-static band and the mode: the plain fit is right where the signal's power is,
// below the mode, and T's gain rises towards the mode; weighted at the mode (the structure
// configuration's reference_mode_frequency_hz, firmware/signal/mode_weighting.hpp) it is right
// where the RTHS loop is sensitive. Identified plant, noise off; the same stage without a mode
// frequency (the plain fit) beside it.
TEST(AdaptiveTrackingAccuracy, TheFitWeightedAtTheModeMakesTwelveToTwentyHzAccurate) {
  for (const AdaptiveCase& c : {AdaptiveCase{12.0, 0.004}, AdaptiveCase{15.0, 0.007}, AdaptiveCase{18.0, 0.010},
                                AdaptiveCase{20.0, 0.013}}) {
    const TestOutcome weighted = run_test(thesis_setup(kAdaptive, c.hz, false));
    TestSetup plain_setup = thesis_setup(kAdaptive, c.hz, false);
    plain_setup.structure.reference_mode_frequency_hz = 0;
    const TestOutcome plain = run_test(plain_setup);
    ASSERT_TRUE(weighted.verdict.stable) << c.hz << " Hz: " << weighted.verdict.reason;
    ASSERT_TRUE(plain.verdict.stable) << c.hz << " Hz: " << plain.verdict.reason;
    EXPECT_EQ(weighted.emulation.adaptation.mode_weighted_hz, c.hz);
    EXPECT_EQ(plain.emulation.adaptation.mode_weighted_hz, 0.0);
    const double e = weighted.metrics.normalised_rms_rths_error;
    std::printf("w %.0f Hz: weighted at the mode %.5f (bound %.4f), plain fit %.5f, floor %.5f; amplitude %.4f / %.4f, "
                "lead %.3f / %.3f ticks\n",
                c.hz, e, c.bound, plain.metrics.normalised_rms_rths_error, weighted.floor_normalised_rms_rths_error,
                weighted.emulation.adaptation.amplitude, plain.emulation.adaptation.amplitude,
                weighted.emulation.adaptation.lead_ticks, plain.emulation.adaptation.lead_ticks);
    EXPECT_LT(e, c.bound) << c.hz << " Hz";
    EXPECT_LT(e, plain.metrics.normalised_rms_rths_error / 2) << c.hz << " Hz";
    expect_stage_inside_its_bounds(weighted, c.hz);
  }
}

// The robustness goal: P gain 2.5 and 3.5 without redesign, the physical rig model,
// noise off, the rig's default rate limit: NRMS <= 0.02 at 2, 5 and 10 Hz and stable at 20 Hz.
// Measured: 2.5: 0.00041 / 0.0024 / 0.011, stable to 28 Hz; 3.5: 0.00038 / 0.00067 / 0.0027,
// stable to 25 Hz. The linear design: 2.5: 0.118 / 0.056 / 0.031 and unstable at 20 Hz.
TEST(AdaptiveTrackingAccuracy, InnerLoopGainChangedWithoutRedesign) {
  for (double gain : {2.5, 3.5}) {
    for (double hz : {2.0, 5.0, 10.0}) {
      const TestOutcome adaptive = run_test(physical_setup(kAdaptive, hz, gain));
      const TestOutcome linear = run_test(physical_setup(kLinear, hz, gain));
      ASSERT_TRUE(adaptive.verdict.stable) << "P " << gain << ", " << hz << " Hz: " << adaptive.verdict.reason;
      const double e = adaptive.metrics.normalised_rms_rths_error;
      std::printf("P gain %.1f, w %.0f Hz: adaptive %.5f (goal 0.02), feedback only %.5f; amplitude %.4f, lead %.3f\n",
                  gain, hz, e, linear.metrics.normalised_rms_rths_error, adaptive.emulation.adaptation.amplitude,
                  adaptive.emulation.adaptation.lead_ticks);
      EXPECT_LT(e, 0.02) << "P " << gain << ", " << hz << " Hz";
      EXPECT_LT(e, linear.metrics.normalised_rms_rths_error / 2) << "P " << gain << ", " << hz << " Hz";
      expect_stage_inside_its_bounds(adaptive, hz);
    }
    const TestOutcome twenty = run_test(physical_setup(kAdaptive, 20.0, gain));
    EXPECT_TRUE(twenty.verdict.stable) << "P " << gain << ", 20 Hz: " << twenty.verdict.reason;
  }
  // The linear design at P gain 2.5 is not stable at 20 Hz: the case is one that needs the stage.
  EXPECT_FALSE(run_test(physical_setup(kLinear, 20.0, 2.5)).verdict.stable);
}

// With the rig's sensor noise (LVDT 1e-4 in, load cell 0.2 lb) the stage takes no step where the
// noise moves the loop about as much as the test: at 25-30 Hz the reference peaks at 0.001 in,
// and a fit there identified the RTHS loop instead of the actuator (the lead ran to +2 ticks and
// the loop diverged) before the noise gate. With the gate the stage is stable wherever the
// linear design is (to 30 Hz with noise), and at 5 Hz, where the signal is large, it adapts.
TEST(AdaptiveTrackingAccuracy, WithSensorNoiseItAdaptsOnlyWhereTheSignalIsAboveTheNoise) {
  const TestOutcome five = run_test(thesis_setup(kAdaptive, 5.0, true));
  ASSERT_TRUE(five.verdict.stable) << five.verdict.reason;
  EXPECT_LT(five.metrics.normalised_rms_rths_error, 0.003);
  EXPECT_LT(five.emulation.adaptation.lead_ticks, -0.3);
  const TestOutcome thirty = run_test(thesis_setup(kAdaptive, 30.0, true));
  ASSERT_TRUE(thirty.verdict.stable) << thirty.verdict.reason;
  const rths::AdaptationOutcome& a = thirty.emulation.adaptation;
  std::printf("30 Hz with noise: NRMS %.4f, amplitude %.4f..%.4f, lead %.3f..%.3f ticks\n",
              thirty.metrics.normalised_rms_rths_error, a.min_amplitude, a.max_amplitude, a.min_lead_ticks, a.max_lead_ticks);
  EXPECT_LT(a.max_lead_ticks, 0.5) << "the lead must not run away on noise";
  EXPECT_FALSE(a.fallen_back);
}

}  // namespace
