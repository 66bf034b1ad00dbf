#include "host-tools/analysis/reference_path_bound.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <cstdio>
#include <vector>

#include "host-tools/analysis/analysis_file.hpp"
#include "host-tools/control_math/minimum_phase.hpp"
#include "host-tools/design/design_file.hpp"
#include "tests/accuracy/accuracy_setup.hpp"

// Issue 14's |x_m/x_d| <= 1.5 above 50 Hz against its accuracy goals, for every
// reference path at once: the minimum-phase bound of
// host-tools/analysis/reference_path_bound.hpp, and the cepstral minimum phase
// it rests on against filters whose phase is known in closed form.
namespace reference_path_bound_test {

using namespace rths::host;
using rths::accuracy::source;

constexpr std::size_t kPoints = 4096;

std::complex<double> at(double angle) { return std::polar(1.0, angle); }

// A minimum-phase filter: zeros 0.5 and -0.2, poles 0.9 and a pair at radius
// 0.71.
std::complex<double> minimum_phase_filter(std::complex<double> z) {
  return 0.3 * (1.0 - 0.5 / z) * (1.0 + 0.2 / z) / ((1.0 - 0.9 / z) * (1.0 - 0.3 / z + 0.5 / (z * z)));
}

TEST(MinimumPhase, IsTheKnownPhaseOfAMinimumPhaseFilterFromItsMagnitudeAlone) {
  std::vector<double> log_magnitude(kPoints);
  for (std::size_t k = 0; k < kPoints; ++k)
    log_magnitude[k] = std::log(std::abs(minimum_phase_filter(at(2 * M_PI * double(k) / kPoints))));
  const std::vector<double> phase = minimum_phase(log_magnitude);
  double worst = 0;
  for (std::size_t k = 1; k < kPoints / 2; ++k)
    worst = std::max(worst, std::abs(phase[k] - std::arg(minimum_phase_filter(at(2 * M_PI * double(k) / kPoints)))));
  EXPECT_LT(worst, 1e-9);
}

// A zero outside the unit circle (at 2): the same magnitude as the zero
// reflected to 1/2 (times 2), whose phase the cepstrum returns, lagging less
// than the filter itself at every frequency.
TEST(MinimumPhase, ReflectsAZeroOutsideTheCircleAndSoLagsLessThanTheFilterWithIt) {
  const auto outside = [](std::complex<double> z) { return (1.0 - 2.0 / z) / (1.0 - 0.9 / z); };
  const auto reflected = [](std::complex<double> z) { return (2.0 - 1.0 / z) / (1.0 - 0.9 / z); };
  std::vector<double> log_magnitude(kPoints);
  for (std::size_t k = 0; k < kPoints; ++k)
    log_magnitude[k] = std::log(std::abs(outside(at(2 * M_PI * double(k) / kPoints))));
  const std::vector<double> phase = minimum_phase(log_magnitude);
  for (std::size_t k = 8; k < kPoints / 2; k += 64) {
    const std::complex<double> z = at(2 * M_PI * double(k) / kPoints);
    EXPECT_NEAR(phase[k], std::arg(reflected(z)), 1e-9) << k;
    // Unwrapped: the zero outside adds pi of lag from DC to Nyquist; its
    // reflection adds none.
    double lag_outside = std::arg(1.0 - 2.0 / z);
    if (lag_outside > 0) lag_outside -= 2 * M_PI;
    EXPECT_LT(lag_outside + std::arg(1.0 / (1.0 - 0.9 / z)), phase[k]) << k;
  }
  EXPECT_THROW(minimum_phase(std::vector<double>(100, 0.0)), std::invalid_argument);
}

struct Strategy {
  StateSpace plant_zoh;
  rths::CoefficientImage image;
  double period;
};

Strategy robust_feedback(const char* analysis_file) {
  const AnalysisSetup setup = read_analysis_file(source(std::string("examples/designs/") + analysis_file));
  for (const AnalysisStrategy& s : setup.strategies)
    if (s.model.name == "h_infinity_robust") {
      const double period = 1.0 / setup.sample_rate_hz;
      return {zero_order_hold(setup.plant, period), s.model.image, period};
    }
  ADD_FAILURE() << "no h_infinity_robust in " << analysis_file;
  return {};
}

// The robust feedback (thesis-hinf-robust.json), |x_m/x_d| held to 1 up to 30
// Hz and to 1.5 from 50 Hz, |R| at most 10. Measured: on the physical model at
// least 0.426 / 0.408 / 0.317 / 0.028 ms of lag beyond the floor at 5 / 10 / 20
// / 30 Hz (|R| at most 100: 0.142 / 0.123 / 0.031 / -0.257); on G 0.155 / 0.136
// / 0.045 / -0.243 (|R| at most 100: lead to spare). The stage at its
// equilibrium has about none (0.0016 / 0.0040 at 5 / 10 Hz on the physical
// model, its |x_m/x_d| 4.8 above 50 Hz); a pure lag of 0.6 ms alone costs 0.047
// at 5 Hz (issue 14), so a third of a millisecond is several times the 0.01
// goal. Relaxing the ceiling on |R| (100) or holding |x_m/x_d| to 1.5 from 40
// Hz lowers the bound; that needs |R| at 10 from about 300 Hz.
TEST(ReferencePathBound, WithXmOverXdAtMostOnePointFiveAboveFiftyHzEveryReferencePathLagsAtLowW) {
  const double at_hz[] = {5, 10, 20, 30};
  for (const char* file : {"thesis-analysis-physical-rig.json", "thesis-analysis-robust.json"}) {
    const Strategy s = robust_feedback(file);
    const ReferencePathBound bound = least_reference_path_lag(s.plant_zoh, s.image, s.period, 30, 50, 1.5, 10,
                                                              std::vector<double>(std::begin(at_hz), std::end(at_hz)));
    const ReferencePathBound looser_ceiling = least_reference_path_lag(
        s.plant_zoh, s.image, s.period, 30, 50, 1.5, 100, std::vector<double>(std::begin(at_hz), std::end(at_hz)));
    const ReferencePathBound earlier_cap = least_reference_path_lag(
        s.plant_zoh, s.image, s.period, 30, 40, 1.5, 10, std::vector<double>(std::begin(at_hz), std::end(at_hz)));
    const ReferencePathBound no_cap = least_reference_path_lag(s.plant_zoh, s.image, s.period, 30, 50, 10, 10,
                                                               std::vector<double>(std::begin(at_hz), std::end(at_hz)));
    const bool physical = std::string(file).find("physical") != std::string::npos;
    ASSERT_EQ(bound.at.size(), 4u);
    for (std::size_t i = 0; i < bound.at.size(); ++i) {
      std::printf(
          "%s, %.0f Hz: least lag %.3f ms (|R| ceiling 100: %.3f; cap "
          "from 40 Hz: %.3f; |x_m/x_d| up to 10: %.3f); "
          "|R| %.3f\n",
          physical ? "physical" : "identified", bound.at[i].hz, bound.at[i].least_lag_ms,
          looser_ceiling.at[i].least_lag_ms, earlier_cap.at[i].least_lag_ms, no_cap.at[i].least_lag_ms,
          bound.at[i].reference_path_gain);
      // More allowed magnitude above the band buys lead, never lag.
      EXPECT_LE(looser_ceiling.at[i].least_lag_ms, bound.at[i].least_lag_ms + 1e-9);
      EXPECT_LE(earlier_cap.at[i].least_lag_ms, bound.at[i].least_lag_ms + 1e-9);
      EXPECT_LE(no_cap.at[i].least_lag_ms, bound.at[i].least_lag_ms + 1e-9);
      // In the band |R| is 1/|T|.
      EXPECT_NEAR(
          bound.at[i].reference_path_gain * std::abs(discrete_tracking(s.plant_zoh, s.image, bound.at[i].hz, s.period)),
          1.0, 1e-9);
    }
    std::printf("%s: |R| reaches its ceiling 10 from %.1f Hz\n", physical ? "physical" : "identified",
                bound.gain_ceiling_from_hz);
    // The goal's own conflict: on the physical model at least 0.3 ms at 5-20 Hz
    // with |R| <= 10, still 0.1 ms at 5-10 Hz with |R| <= 100; on G 0.12 ms at
    // 5-10 Hz with |R| <= 10, and lead to spare with |R| <= 100.
    for (std::size_t i = 0; i < (physical ? 3u : 2u); ++i)
      EXPECT_GT(bound.at[i].least_lag_ms, physical ? 0.3 : 0.12) << bound.at[i].hz << " Hz";
    for (std::size_t i = 0; i < 2; ++i) {
      if (physical)
        EXPECT_GT(looser_ceiling.at[i].least_lag_ms, 0.1) << bound.at[i].hz << " Hz";
      else
        EXPECT_LT(looser_ceiling.at[i].least_lag_ms, 0.0) << bound.at[i].hz << " Hz";
    }
  }
}

// What the bound asks of the feedback (session 14): the same robust design with
// only the precompensator's roll-off moved from 600 Hz to 5000 Hz (a double
// Tustin pole near z = -0.88 instead of one at 600 Hz). T then rolls off later,
// |R| <= 10 holds |x_m/x_d| near 1 further up, and the bound falls: measured
// on the physical model from 0.426 / 0.408 / 0.317 to 0.102 / 0.083 / -0.009
// ms at 5 / 10 / 20 Hz, on G to lead to spare (-0.19 / -0.21 / -0.30). The
// price is the controller's gain near Nyquist, which carries the LVDT's noise
// to the valve command: with the rig's noise the split stage on that feedback
// tripped the supervisor at 5 Hz (docs/synthesis.md, "What the bound asks of
// the feedback"), which is why the shipped design keeps its 600 Hz roll-off.
TEST(ReferencePathBound, ThePrecompensatorsRollOffIsWhatTheBoundPaysForAndWhatKeepsNoiseOffTheCommand) {
  const std::vector<double> at_hz = {5, 10, 20};
  HInfinityDesignParameters parameters = read_design_file(source("examples/designs/thesis-hinf-robust.json"));
  const HInfinityDesign robust = design_h_infinity(parameters);
  parameters.roll_off_hz = 5000;
  const HInfinityDesign wide = design_h_infinity(parameters);
  for (const char* file : {"thesis-analysis-physical-rig.json", "thesis-analysis-robust.json"}) {
    const Strategy s = robust_feedback(file);
    const bool physical = std::string(file).find("physical") != std::string::npos;
    const ReferencePathBound robust_bound =
        least_reference_path_lag(s.plant_zoh, robust.image, s.period, 30, 50, 1.5, 10, at_hz);
    const ReferencePathBound wide_bound =
        least_reference_path_lag(s.plant_zoh, wide.image, s.period, 30, 50, 1.5, 10, at_hz);
    for (std::size_t i = 0; i < at_hz.size(); ++i) {
      std::printf("%s, %.0f Hz: least lag %.3f ms with the 600 Hz roll-off, %.3f ms with 5000 Hz\n",
                  physical ? "physical" : "identified", at_hz[i], robust_bound.at[i].least_lag_ms,
                  wide_bound.at[i].least_lag_ms);
      // The analysis file's own robust strategy is the same design.
      EXPECT_NEAR(robust_bound.at[i].least_lag_ms,
                  least_reference_path_lag(s.plant_zoh, s.image, s.period, 30, 50, 1.5, 10, at_hz).at[i].least_lag_ms,
                  1e-9);
      EXPECT_LT(wide_bound.at[i].least_lag_ms, robust_bound.at[i].least_lag_ms - 0.25) << at_hz[i] << " Hz";
      if (physical && i < 2) {
        EXPECT_LT(wide_bound.at[i].least_lag_ms, 0.15) << at_hz[i] << " Hz";
      }
      if (!physical) {
        EXPECT_LT(wide_bound.at[i].least_lag_ms, 0.0) << at_hz[i] << " Hz";
      }
    }
  }
  // The price: near Nyquist the wider roll-off's controller has several times
  // the gain (measured 1.5 / 3.1 / 21 times at 300 / 400 / 480 Hz).
  for (double hz : {400.0, 480.0}) {
    const std::complex<double> z = std::polar(1.0, 2 * M_PI * hz / parameters.sample_rate_hz);
    const double robust_gain = std::abs(siso_response(robust.controller_discrete, z));
    const double wide_gain = std::abs(siso_response(wide.controller_discrete, z));
    std::printf("|C| at %.0f Hz: %.3f with the 600 Hz roll-off, %.3f with 5000 Hz\n", hz, robust_gain, wide_gain);
    EXPECT_GT(wide_gain, 2.5 * robust_gain) << hz << " Hz";
  }
}

TEST(ReferencePathBound, RefusesABandThatDoesNotEndBelowTheCapOrACapAboveTheCeiling) {
  const Strategy s = robust_feedback("thesis-analysis-robust.json");
  EXPECT_THROW(least_reference_path_lag(s.plant_zoh, s.image, s.period, 50, 50, 1.5, 10, {10}), std::invalid_argument);
  EXPECT_THROW(least_reference_path_lag(s.plant_zoh, s.image, s.period, 30, 600, 1.5, 10, {10}), std::invalid_argument);
  EXPECT_THROW(least_reference_path_lag(s.plant_zoh, s.image, s.period, 30, 50, 1.5, 1, {10}), std::invalid_argument);
  EXPECT_THROW(least_reference_path_lag(s.plant_zoh, s.image, s.period, 30, 50, 1.5, 10, {0}), std::invalid_argument);
}

}  // namespace reference_path_bound_test
