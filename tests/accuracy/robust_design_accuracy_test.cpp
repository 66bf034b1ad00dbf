#include <gtest/gtest.h>

#include <cstdio>

#include "host-tools/analysis/analysis_file.hpp"
#include "host-tools/design/real_loop.hpp"
#include "tests/accuracy/accuracy_setup.hpp"

// The design kept robust on the physical rig model (examples/designs/thesis-hinf-robust*.json:
// the thesis recipe with precompensator gain 1.5 and roll-off 600 Hz), with the adaptive stage:
// issue 14's goals on the physical model, which the thesis design misses there (its gain margin
// is 2.94 dB, its RTHS range ends at 28 Hz). Measured values are in docs/synthesis.md, "Checked
// on the physical rig model".
namespace robust_design_accuracy_test {

using namespace rths::host;
using rths::accuracy::physical_setup;
using rths::accuracy::source;
using rths::accuracy::thesis_setup;

const char* const kRobustAdaptive = "thesis-hinf-robust-adaptive.json";
const char* const kThesisAdaptive = "thesis-hinf-adaptive.json";

// The real loop (ZOH plant, the image's controller and filter as the tick runs them) on G(s)
// and on the physical model linearised at its own P 3.0: GM >= 4 dB and PM >= 40 deg on both
// (measured 5.41 dB / 51.5 deg and 5.05 dB / 51.0 deg).
TEST(RobustDesign, KeepsTheMarginsOnTheIdentifiedAndOnThePhysicalPlant) {
  const AnalysisSetup identified = read_analysis_file(source("examples/designs/thesis-analysis-robust.json"));
  const AnalysisSetup physical = read_analysis_file(source("examples/designs/thesis-analysis-physical-rig.json"));
  for (const AnalysisSetup* setup : {&identified, &physical}) {
    for (const AnalysisStrategy& strategy : setup->strategies) {
      if (strategy.model.name.find("robust") == std::string::npos) continue;
      const RealLoop loop = assess_real_loop(setup->plant, strategy.model.image, 0);
      std::printf("%s on %s: GM %.2f dB, PM %.1f deg\n", strategy.model.name.c_str(), setup->file.c_str(),
                  loop.margins.gain_margin_db, loop.margins.phase_margin_deg);
      EXPECT_TRUE(loop.stable());
      EXPECT_GE(loop.margins.gain_margin_db, 4.0) << strategy.model.name << " on " << setup->file;
      EXPECT_GE(loop.margins.phase_margin_deg, 40.0) << strategy.model.name << " on " << setup->file;
    }
  }
}

// Stable to 30 Hz on the physical model at P 3.0 with the rig's default rate limit, noise off
// (measured: stable to 30, diverging at 31 Hz; NRMS 0.0113 at 30 Hz). The thesis design with
// the same stage diverges at 29 Hz there.
TEST(RobustDesign, PhysicalModelStableToThirtyHz) {
  const TestOutcome thirty = run_test(physical_setup(kRobustAdaptive, 30.0, 3.0));
  ASSERT_TRUE(thirty.verdict.stable) << thirty.verdict.reason;
  std::printf("robust + stage, physical P 3.0, 30 Hz: NRMS %.5f\n", thirty.metrics.normalised_rms_rths_error);
  EXPECT_LT(thirty.metrics.normalised_rms_rths_error, 0.02);
  EXPECT_FALSE(run_test(physical_setup(kThesisAdaptive, 29.0, 3.0)).verdict.stable);
}

// P gain 2.5 and 3.5 without redesign: NRMS <= 0.02 at 2, 5, 10 Hz and stable at 25 Hz
// (measured 2.5: 0.0010 / 0.0032 / 0.0041, stable to 28 Hz; 3.5: 0.0005 / 0.0020 / 0.0033,
// stable to 31 Hz).
TEST(RobustDesign, InnerLoopGainChangedWithoutRedesign) {
  for (double gain : {2.5, 3.5}) {
    for (double hz : {2.0, 5.0, 10.0}) {
      const TestOutcome run = run_test(physical_setup(kRobustAdaptive, hz, gain));
      ASSERT_TRUE(run.verdict.stable) << "P " << gain << ", " << hz << " Hz: " << run.verdict.reason;
      std::printf("P gain %.1f, w %.0f Hz: NRMS %.5f\n", gain, hz, run.metrics.normalised_rms_rths_error);
      EXPECT_LT(run.metrics.normalised_rms_rths_error, 0.02) << "P " << gain << ", " << hz << " Hz";
    }
    const TestOutcome twenty_five = run_test(physical_setup(kRobustAdaptive, 25.0, gain));
    EXPECT_TRUE(twenty_five.verdict.stable) << "P " << gain << ", 25 Hz: " << twenty_five.verdict.reason;
  }
}

// On the identified plant, noise off: the accuracy the stage gives this feedback at 2, 5 and
// 10 Hz (measured 0.00036 / 0.0017 / 0.0040: about twice the thesis design's with the stage, the
// price of the margins; rths analyze predicts 0.00033 / 0.0016 / 0.0039 at the equilibrium).
TEST(RobustDesign, IdentifiedPlantTwoFiveTenHzBelowBounds) {
  const struct {
    double hz, bound;
  } cases[] = {{2.0, 0.0008}, {5.0, 0.003}, {10.0, 0.006}};
  for (const auto& c : cases) {
    const TestOutcome run = run_test(thesis_setup(kRobustAdaptive, c.hz, false));
    ASSERT_TRUE(run.verdict.stable) << c.hz << " Hz: " << run.verdict.reason;
    const double e = run.metrics.normalised_rms_rths_error;
    // The same in the Q31 controller (its scaling recomputed for this design by rths design).
    const TestOutcome q31 = run_test(thesis_setup(kRobustAdaptive, c.hz, false, "q31"));
    ASSERT_TRUE(q31.verdict.stable) << c.hz << " Hz, Q31: " << q31.verdict.reason;
    const double e_q31 = q31.metrics.normalised_rms_rths_error;
    std::printf("identified plant, w %.0f Hz: NRMS %.5f, Q31 controller %.5f (bound %.4f)\n", c.hz, e, e_q31, c.bound);
    EXPECT_LT(e, c.bound) << c.hz << " Hz";
    EXPECT_LT(e_q31, c.bound) << c.hz << " Hz, Q31";
    EXPECT_NEAR(e_q31, e, 0.1 * e + 2e-5) << c.hz << " Hz";
  }
}

}  // namespace robust_design_accuracy_test
