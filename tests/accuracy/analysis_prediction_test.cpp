#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <cstdio>
#include <fstream>

#include "host-tools/analysis/analysis_command.hpp"
#include "host-tools/analysis/analysis_file.hpp"
#include "host-tools/analysis/rths_analysis.hpp"
#include "host-tools/run/rths_error_prediction.hpp"
#include "host-tools/config/config_error.hpp"
#include "tests/accuracy/accuracy_setup.hpp"

// `rths analyze` with an accuracy test (issue 14): the predicted RTHS error of every strategy
// at every w beside the floor, checked against the emulation of the same record, and the pole
// that ends each discrete range.
namespace {

using namespace rths::host;
using rths::accuracy::source;

const std::string kAnalysis = source("examples/designs/thesis-analysis-reference-path.json");

const std::vector<StrategySweep>& analysed() {
  static const std::vector<StrategySweep> sweeps = [] {
    AnalysisSetup setup = read_analysis_file(kAnalysis);
    setup.plots = false;
    return run_analysis(setup);
  }();
  return sweeps;
}

const AnalysisPoint& at(const StrategySweep& sweep, double hz) {
  for (const AnalysisPoint& p : sweep.points)
    if (std::abs(p.frequency_hz - hz) < 1e-9) return p;
  throw std::logic_error("no sweep point at the frequency");
}

TEST(AnalysisPrediction, EmulationConfirmsThePredictedErrorOfEveryStrategy) {
  const char* designs[] = {"thesis-hinf.json", "thesis-hinf-prefilter.json", "thesis-hinf-prefilter-3tap.json",
                           "thesis-hinf-adaptive.json"};
  ASSERT_EQ(analysed().size(), 4u);
  for (std::size_t s = 0; s < 4; ++s) {
    for (double hz : {2.0, 5.0, 10.0}) {
      const AnalysisPoint& p = at(analysed()[s], hz);
      ASSERT_TRUE(std::isfinite(p.predicted_normalised_rms_rths_error)) << designs[s] << " " << hz << " Hz";
      // The emulation: the same record (scaled as the test matrix scales it: the prediction is
      // linear, so the normalised error does not depend on the scale), noise off, DAC and ADC
      // codes, the supervisor's rate limit.
      const TestOutcome e = run_test(rths::accuracy::thesis_setup(designs[s], hz, false));
      ASSERT_TRUE(e.verdict.stable) << designs[s] << " " << hz << " Hz";
      const double emulated = e.metrics.normalised_rms_rths_error;
      std::printf("%-34s w %4.1f Hz: predicted %.5f, emulated %.5f, floor %.5f (emulation's %.5f)\n", designs[s], hz,
                  p.predicted_normalised_rms_rths_error, emulated, p.floor_normalised_rms_rths_error,
                  e.floor_normalised_rms_rths_error);
      if (s < 3) {
        EXPECT_NEAR(p.predicted_normalised_rms_rths_error, emulated, std::max(0.2 * emulated, 1e-4)) << designs[s] << " " << hz;
      } else {
        // The adaptive set is predicted as the loop it settles to; the emulation also holds the
        // stage's first second, before it has settled (measured: 0.00015 / 0.00092 / 0.0056
        // predicted, 0.00032 / 0.00078 / 0.0048 emulated at 2 / 5 / 10 Hz).
        EXPECT_GT(emulated, 0.4 * p.predicted_normalised_rms_rths_error) << designs[s] << " " << hz;
        EXPECT_LT(emulated, 2.5 * p.predicted_normalised_rms_rths_error) << designs[s] << " " << hz;
      }
      EXPECT_NEAR(p.floor_normalised_rms_rths_error, e.floor_normalised_rms_rths_error,
                  1e-6 * e.floor_normalised_rms_rths_error)
          << "the floor is linear in the record: its scale does not change it";
    }
  }
}

TEST(AnalysisPrediction, EachDiscreteLimitNamesThePoleThatLeavesTheUnitCircle) {
  // Feedback only: 35.86 Hz, a loop mode near 152 Hz (StabilityLimitMechanism checks the same
  // by its own bisection). With the reference path the escaping mode is faster still.
  const StrategySweep& h = analysed()[0];
  EXPECT_NEAR(h.discrete_limit.refined_hz, 35.86, 0.02);
  EXPECT_GT(h.escaping_pole_hz, 140.0);
  EXPECT_LT(h.escaping_pole_hz, 165.0);
  EXPECT_GT(h.escaping_pole_radius, 1.0);
  for (std::size_t s = 1; s < 3; ++s) {
    const StrategySweep& r = analysed()[s];
    ASSERT_FALSE(r.discrete_limit.stable_everywhere);
    EXPECT_GT(r.escaping_pole_radius, 1.0);
    EXPECT_GT(r.escaping_pole_hz, 250.0) << r.name;
    std::printf("%s: stable to %.2f Hz, pole leaving at %.1f Hz\n", r.name.c_str(), r.discrete_limit.refined_hz, r.escaping_pole_hz);
  }
}

// The adaptive set is analysed at the equilibrium of its stage: the least-squares fit of the
// linear T in closed form (adaptive_equilibrium.hpp), weighted at the structure's mode as the
// stage weights it. The firmware's stage gets there by its own gradient steps in the emulation;
// the two are independent computations of the same point.
TEST(AnalysisPrediction, TheAdaptiveEquilibriumIsWhereTheFirmwaresStageSettles) {
  const StrategySweep& adaptive = analysed()[3];
  ASSERT_TRUE(adaptive.adaptive);
  ASSERT_EQ(adaptive.equilibria.size(), adaptive.points.size());
  for (double hz : {2.0, 5.0, 10.0}) {
    std::size_t i = 0;
    while (std::abs(adaptive.points[i].frequency_hz - hz) > 1e-9) ++i;
    const AdaptiveEquilibrium& predicted = adaptive.equilibria[i];
    const TestOutcome e = run_test(rths::accuracy::thesis_setup("thesis-hinf-adaptive.json", hz, false));
    const rths::AdaptationOutcome& settled = e.emulation.adaptation;
    std::printf("w %4.1f Hz: equilibrium amplitude %.4f lead %.3f ticks; emulation's stage at the end %.4f, %.3f\n", hz,
                predicted.amplitude, predicted.lead_ticks, settled.amplitude, settled.lead_ticks);
    EXPECT_FALSE(predicted.at_bound);
    // The stage forgets over 2^8 ticks and ends on the record's last seconds (the free vibration
    // at w), the fit is over the whole record. Weighted at the mode, both are mostly the fit at w
    // (measured: within 0.0005 in amplitude and 0.011 tick in lead; the plain fit, before the
    // weighting, differed by 0.0101 in amplitude at 10 Hz).
    EXPECT_NEAR(settled.amplitude, predicted.amplitude, 0.002) << hz << " Hz";
    EXPECT_NEAR(settled.lead_ticks, predicted.lead_ticks, 0.025) << hz << " Hz";
  }
  // Analysed at that equilibrium the feedback's own limit is kept (feedback only: 35.86 Hz).
  EXPECT_GT(adaptive.discrete_limit.refined_hz, 30.0);
}

// |x_m/x_d| above 50 Hz with the stage at its equilibrium (issue 14's noise-amplification goal):
// the analysis multiplies the feedback's own tracking by the stage's analytic gain
// |a + L (1 - e^-jwT)| (r = a x_d(k+1) + L (x_d(k+1) - x_d(k)); rths_analysis.cpp), checked
// against the loop evaluated independently with the stage merged into the image as a prefilter
// (with_frozen_adaptation: the image the stability analysis runs).
TEST(AnalysisPrediction, TheStagesGainAboveTheBandMultipliesTheFeedbacksTracking) {
  // The feedback alone and the adaptive set over a few w, the stage fitted on a free vibration
  // at each (no accuracy test: the whole analysis takes about a minute under ASan).
  AnalysisSetup setup = read_analysis_file(kAnalysis);
  setup.plots = false;
  setup.accuracy_test_file.clear();
  setup.sweep_hz = {1, 5, 10, 20, 30};
  setup.strategies = {setup.strategies[0], setup.strategies[3]};
  const std::vector<StrategySweep> sweeps = run_analysis(setup);
  const StrategySweep& adaptive = sweeps[1];
  const double period = 1.0 / setup.sample_rate_hz;
  const StateSpace plant_zoh = zero_order_hold(setup.plant, period);
  const rths::CoefficientImage& image = setup.strategies[1].model.image;
  const TrackingPeak& with_stage = adaptive.tracking_peak_above_50_hz_with_stage;
  ASSERT_TRUE(std::isfinite(adaptive.tracking_peak_equilibrium_of_hz));
  std::size_t i = 0;
  while (adaptive.points[i].frequency_hz != adaptive.tracking_peak_equilibrium_of_hz) ++i;
  const AdaptiveEquilibrium& e = adaptive.equilibria[i];
  const double independent_peak =
      tracking_peak_above(plant_zoh, with_frozen_adaptation(image, e.amplitude, e.lead_ticks), 50, period).gain;
  std::printf("with the stage at the equilibrium of w = %g Hz (%.4f, %+.3f ticks): at most %.4f at %.2f Hz; merged image %.4f; "
              "feedback alone %.4f at %.2f Hz\n", adaptive.tracking_peak_equilibrium_of_hz, e.amplitude, e.lead_ticks,
              with_stage.gain, with_stage.hz, independent_peak, adaptive.tracking_peak_above_50_hz.gain,
              adaptive.tracking_peak_above_50_hz.hz);
  EXPECT_NEAR(with_stage.gain, independent_peak, 1e-6 * independent_peak);
  // The feedback alone (the image as designed: the stage at (1, 0)) is the thesis design's
  // 3.14 near 69 Hz; the stage there lags (negative lead) and changes it by under 2 %.
  EXPECT_NEAR(adaptive.tracking_peak_above_50_hz.gain, sweeps[0].tracking_peak_above_50_hz.gain, 1e-9);
  EXPECT_NEAR(adaptive.tracking_peak_above_50_hz.gain, 3.14, 0.01);
  EXPECT_GT(with_stage.gain, 0.98 * adaptive.tracking_peak_above_50_hz.gain);
  EXPECT_LT(with_stage.gain, 1.02 * adaptive.tracking_peak_above_50_hz.gain);
  // Every equilibrium's peak is at most the worst one.
  const std::vector<TrackingSample> response = tracking_response_above(plant_zoh, image, 50, period);
  for (const AdaptiveEquilibrium& other : adaptive.equilibria)
    EXPECT_LE(tracking_peak(response, period, other.amplitude, other.lead_ticks).gain, with_stage.gain);
}

TEST(AnalysisPrediction, AMissingAccuracyTestIsRefusedByName) {
  std::ifstream stream(kAnalysis);
  nlohmann::json analysis = nlohmann::json::parse(stream);
  analysis["accuracy_test"] = "../tests/no-such-test.json";
  const std::string path = ::testing::TempDir() + "/accuracy-missing-test.json";
  std::ofstream(path) << analysis.dump();
  try {
    read_analysis_file(path);
    ADD_FAILURE() << "accepted a missing accuracy test";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("accuracy_test"), std::string::npos) << e.what();
  }
}

}  // namespace
