#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <cstdio>

#include "firmware/signal/adaptive_tracking.hpp"
#include "host-tools/analysis/adaptive_equilibrium.hpp"

// The split adaptive stage (kFlagAdaptiveModeBand, firmware/signal/adaptive_tracking.hpp): a
// quasi-static pair from the plain fit and a mode pair fitted and applied through a band-pass at
// the structure's mode. Checked against independent computations: the band-pass's gain at the
// mode measured by running the filter on a sinusoid (not from the closed form the correction
// uses); the stage's gradient steps in single precision against the host's least-squares
// equilibrium in double (host-tools/analysis/adaptive_equilibrium.cpp); bounds and fallback on
// plants that are wrong on purpose.
namespace mode_band_stage_test {

using rths::AdaptiveTracking;
using rths::CoefficientImage;
using rths::ModeWeighting;
using Complex = std::complex<double>;

constexpr double kRate = 1024.0;
constexpr double kPi = 3.14159265358979323846;
constexpr double kMaxDisplacement = 1.8;
constexpr double kModeHz = 25.0;

CoefficientImage split_image(bool split = true) {
  CoefficientImage image = rths::make_inner_loop_only_image(1024);
  image.flags |= rths::kFlagAdaptiveTracking;
  if (split) image.flags |= rths::kFlagAdaptiveModeBand;
  image.adaptation = {8, 8, 20, 32};  // amplitude 1 +- 0.2, lead +- 2 ticks
  rths::seal_coefficient_image(image);
  return image;
}

ModeWeighting band() { return rths::mode_weighting(kModeHz, 1 / kRate, rths::kModeBandDamping); }

// W's complex gain at `hz`, measured: the filter driven by cos(theta k) for 20000 ticks, the last
// 4096 fitted by least squares as a cos + b sin (its steady state Re(W e^(j theta k))).
Complex measured_band_gain(const ModeWeighting& weighting, double hz) {
  rths::ModeWeightingFilter<double> filter;
  filter.configure(weighting);
  filter.start_at(1.0);
  const double theta = 2 * kPi * hz / kRate;
  double cc = 0, cs = 0, ss = 0, yc = 0, ys = 0;
  for (int k = 0; k < 20000; ++k) {
    const double y = filter.step(std::cos(theta * k));
    if (k < 20000 - 4096) continue;
    const double c = std::cos(theta * k), s = std::sin(theta * k);
    cc += c * c, cs += c * s, ss += s * s, yc += y * c, ys += y * s;
  }
  const double determinant = cc * ss - cs * cs;
  const double a = (yc * ss - ys * cs) / determinant, b = (ys * cc - yc * cs) / determinant;
  // a cos + b sin = Re((a - j b) e^(j theta k)).
  return {a, -b};
}

// At the mode, alpha + beta D through the measured W gives exactly the pair's difference
// d_amplitude + d_lead D (D = 1 - e^(-j theta)), for modes from 2 to 120 Hz.
TEST(ModeBandStage, TheCorrectionThroughTheBandPassIsThePairsDifferenceAtTheMode) {
  for (double hz : {2.0, 10.0, 25.0, 60.0, 120.0}) {
    const ModeWeighting weighting = rths::mode_weighting(hz, 1 / kRate, rths::kModeBandDamping);
    ASSERT_TRUE(weighting.enabled);
    const rths::ModeBandCorrection m = rths::mode_band_correction(weighting);
    const Complex gain = measured_band_gain(weighting, hz);
    EXPECT_NEAR(std::abs(gain), 1.0, 0.05) << hz << " Hz: W is about 1 at the mode";
    const double theta = 2 * kPi * hz / kRate;
    const Complex difference = 1.0 - std::exp(Complex(0, -theta));
    for (const auto& [amplitude, lead] : {std::pair{0.1, 0.0}, std::pair{0.0, -0.3}, std::pair{-0.07, 0.2}}) {
      const double alpha = m.alpha_per_amplitude * amplitude + m.alpha_per_lead * lead;
      const double beta = m.beta_per_amplitude * amplitude + m.beta_per_lead * lead;
      const Complex applied = (alpha + beta * difference) * gain, wanted = amplitude + lead * difference;
      EXPECT_NEAR(std::abs(applied - wanted), 0.0, 1e-6) << hz << " Hz, (" << amplitude << ", " << lead << ")";
    }
  }
  EXPECT_FALSE(rths::mode_weighting(0.0, 1 / kRate, rths::kModeBandDamping).enabled) << "no mode given";
}

// A tracking loop whose behaviour changes with frequency as the thesis loop's does: one tick of
// delay through a lightly damped pole pair at 60 Hz with unit static gain,
//     y(k) = a1 y(k-1) + a2 y(k-2) + b0 r(k-1),   x_m(k) = y(k),
// so that its gain rises from 1 at the quasi-static band to about 1.2 at 25 Hz and its lag grows.
struct ResonantLoop {
  double a1, a2, b0;
  double y1 = 0, y2 = 0;
  ResonantLoop() {
    const double radius = std::exp(-0.3 * 2 * kPi * 60 / kRate), angle = 2 * kPi * 60 / kRate * std::sqrt(1 - 0.09);
    a1 = 2 * radius * std::cos(angle);
    a2 = -radius * radius;
    b0 = 1 - a1 - a2;
  }
  double measure() const { return y1; }  // x_m(k), from the references before tick k
  void take(double reference) {          // r(k): gives x_m(k+1)
    const double y = a1 * y1 + a2 * y2 + b0 * reference;
    y2 = y1, y1 = y;
  }
  rths::host::StateSpace state_space() const {
    // state(k) = [y(k), y(k-1)]: y(k+1) = a1 y(k) + a2 y(k-1) + b0 r(k); no feedthrough.
    rths::host::StateSpace s;
    s.a = Eigen::MatrixXd(2, 2);
    s.a << a1, a2, 1, 0;
    s.b = Eigen::MatrixXd::Zero(2, 1);
    s.b(0, 0) = b0;
    s.c = Eigen::MatrixXd::Zero(1, 2);
    s.c(0, 0) = 1;
    s.d = Eigen::MatrixXd::Zero(1, 1);
    return s;
  }
};

// An RTHS-like x_d(k+1): a quasi-static 2 Hz part and a part at the mode, 2 mm each.
double desired_at(std::uint32_t k) {
  const double t = k / kRate;
  return 0.002 * std::sin(2 * kPi * 2 * t) + 0.002 * std::sin(2 * kPi * kModeHz * t);
}

// The least and largest value a parameter took over a run.
struct Range {
  double low, high;
  explicit Range(double start) : low(start), high(start) {}
  void note(double value) { low = std::min(low, value), high = std::max(high, value); }
};

struct SplitRun {
  double final_rms_error = 0;  // RMS one-tick tracking error, last second
  Range amplitude{1}, lead{0}, mode_amplitude{1}, mode_lead{0};
};

template <typename Plant>
SplitRun close_loop(AdaptiveTracking& stage, Plant& plant, std::uint32_t ticks) {
  SplitRun run;
  double sum = 0;
  int counted = 0;
  for (std::uint32_t k = 0; k < ticks; ++k) {
    const double desired_next = desired_at(k + 1);
    plant.take(stage.reference(desired_next, plant.measure(), true));
    if (k + std::uint32_t(kRate) >= ticks) {
      const double e = desired_next - plant.measure();
      sum += e * e;
      ++counted;
    }
    run.amplitude.note(stage.amplitude());
    run.lead.note(stage.lead_ticks());
    run.mode_amplitude.note(stage.mode_amplitude());
    run.mode_lead.note(stage.mode_lead_ticks());
  }
  run.final_rms_error = std::sqrt(sum / counted);
  return run;
}

// Both pairs converge to the host's least-squares equilibrium for the same loop and signal (the
// plain fit; the fit through the band alone: measured within 0.0001 and 0.017 tick), and the
// split tracks the two-tone signal better than the single pair weighted at the mode, which must
// compromise between the two tones (measured RMS one-tick error 1.04e-4 in against 1.96e-4 in;
// what the split leaves is mostly its first-order inverse's own error at 0.8 tick of lag).
TEST(ModeBandStage, FitsEachBandAsTheLeastSquaresEquilibriumAndTracksBetterThanOnePair) {
  AdaptiveTracking stage;
  stage.configure(split_image(), kMaxDisplacement, rths::mode_weighting(kModeHz, 1 / kRate), band());
  ASSERT_TRUE(stage.mode_band());
  ResonantLoop loop;
  const SplitRun split = close_loop(stage, loop, 60000);

  std::vector<double> desired(60000);
  for (std::uint32_t k = 0; k < desired.size(); ++k) desired[k] = desired_at(k + 1);
  const rths::host::AdaptiveEquilibrium e = rths::host::adaptive_equilibrium(
      ResonantLoop{}.state_space(), desired, split_image().adaptation, rths::mode_weighting(kModeHz, 1 / kRate), band());
  ASSERT_TRUE(e.mode_band);
  std::printf("split stage: quasi-static (%.4f, %+.4f), mode (%.4f, %+.4f); equilibrium (%.4f, %+.4f), (%.4f, %+.4f)\n",
              stage.amplitude(), stage.lead_ticks(), stage.mode_amplitude(), stage.mode_lead_ticks(), e.amplitude,
              e.lead_ticks, e.mode_amplitude, e.mode_lead_ticks);
  EXPECT_NEAR(stage.amplitude(), e.amplitude, 0.01);
  EXPECT_NEAR(stage.lead_ticks(), e.lead_ticks, 0.03);
  EXPECT_NEAR(stage.mode_amplitude(), e.mode_amplitude, 0.01);
  EXPECT_NEAR(stage.mode_lead_ticks(), e.mode_lead_ticks, 0.03);
  // The two bands are different plants: the split is not one pair twice.
  EXPECT_GT(std::abs(e.mode_amplitude - e.amplitude), 0.05);
  EXPECT_EQ(stage.bound_hits(), 0u);

  AdaptiveTracking single;
  single.configure(split_image(false), kMaxDisplacement, rths::mode_weighting(kModeHz, 1 / kRate));
  EXPECT_FALSE(single.mode_band());
  ResonantLoop same;
  const SplitRun one_pair = close_loop(single, same, 60000);
  std::printf("one-tick RMS tracking error: split %.3g in, one pair weighted at the mode %.3g in\n", split.final_rms_error,
              one_pair.final_rms_error);
  EXPECT_LT(split.final_rms_error, one_pair.final_rms_error / 1.5);
}

// A plant far outside the bounds (half the gain, two ticks late): both pairs go to their bounds
// and never past them, on every tick.
TEST(ModeBandStage, AWrongPlantPushesBothPairsToTheirBoundsNeverPast) {
  struct SlowHalfPlant {
    double history[4] = {0, 0, 0, 0};  // r(k-1), r(k-2), ...
    double measure() const { return 0.5 * history[2]; }
    void take(double reference) {
      for (int i = 3; i > 0; --i) history[i] = history[i - 1];
      history[0] = reference;
    }
  } plant;
  AdaptiveTracking stage;
  stage.configure(split_image(), kMaxDisplacement, rths::mode_weighting(kModeHz, 1 / kRate), band());
  const SplitRun run = close_loop(stage, plant, 30000);
  const double single = 1e-6;
  for (const Range* amplitude : {&run.amplitude, &run.mode_amplitude}) {
    EXPECT_GE(amplitude->low, 0.8 - single);
    EXPECT_LE(amplitude->high, 1.2 + single);
    EXPECT_NEAR(amplitude->high, 1.2, single) << "each pair reached its amplitude bound";
  }
  for (const Range* lead : {&run.lead, &run.mode_lead}) {
    EXPECT_GE(lead->low, -2.0);
    EXPECT_LE(lead->high, 2.0);
  }
  EXPECT_GT(stage.bound_hits(), 0u);
}

// A stuck actuator: the one-tick error exceeds half the signal, both pairs return to (1, 0) and
// the reference is x_d itself from then on (the verified linear design).
TEST(ModeBandStage, AStuckActuatorMakesBothPairsFallBack) {
  struct Stuck {
    double measure() const { return 0; }
    void take(double) {}
  } plant;
  AdaptiveTracking stage;
  stage.configure(split_image(), kMaxDisplacement, rths::mode_weighting(kModeHz, 1 / kRate), band());
  close_loop(stage, plant, 5000);
  ASSERT_TRUE(stage.fallen_back());
  EXPECT_EQ(stage.amplitude(), 1.0f);
  EXPECT_EQ(stage.lead_ticks(), 0.0f);
  EXPECT_EQ(stage.mode_amplitude(), 1.0f);
  EXPECT_EQ(stage.mode_lead_ticks(), 0.0f);
  for (std::uint32_t k = 5000; k < 6000; ++k) {
    const rths::real x = rths::real(desired_at(k));
    EXPECT_EQ(stage.reference(x, 0, true), x) << "tick " << k;
  }
}

// The split stage's gate counts the DAC's rounding as noise: a signal of about one count RMS (a
// record's quiet tail at the test matrix's scale) takes no step when the stage knows the count,
// and the same signal does step when it does not.
TEST(ModeBandStage, ASignalOfAFewDacCountsTakesNoStep) {
  const double count = 0.2 * 10 / 32768.0;  // the thesis rig's 16-bit DAC: 6.1e-5 in
  auto run = [&](double command_step) {
    AdaptiveTracking stage;
    stage.configure(split_image(), kMaxDisplacement, rths::mode_weighting(kModeHz, 1 / kRate), band(), rths::real(command_step));
    ResonantLoop loop;
    for (std::uint32_t k = 0; k < 20000; ++k) {
      const double desired_next = count * std::sin(2 * kPi * kModeHz * (k + 1) / kRate);  // 0.7 count RMS
      loop.take(stage.reference(desired_next, loop.measure(), true));
    }
    return std::pair{stage.mode_amplitude(), stage.mode_lead_ticks()};
  };
  const auto gated = run(count), ungated = run(0);
  EXPECT_EQ(gated.first, 1.0f);
  EXPECT_EQ(gated.second, 0.0f);
  EXPECT_NE(ungated.second, 0.0f) << "without the count the same signal steps";
}

// Without a mode frequency (a structure that gives none) a split set is the plain fit alone:
// bit for bit the single stage without weighting. A set that asks for the split without the
// stage is refused by the image check.
TEST(ModeBandStage, WithoutAModeItIsThePlainFitAndWithoutTheStageItIsRefused) {
  AdaptiveTracking split, plain;
  split.configure(split_image(), kMaxDisplacement, ModeWeighting{}, ModeWeighting{});
  plain.configure(split_image(false), kMaxDisplacement);
  EXPECT_FALSE(split.mode_band());
  ResonantLoop a, b;
  for (std::uint32_t k = 0; k < 20000; ++k) {
    const rths::real x = rths::real(desired_at(k + 1));
    const rths::real r_split = split.reference(x, rths::real(a.measure()), true);
    const rths::real r_plain = plain.reference(x, rths::real(b.measure()), true);
    ASSERT_EQ(r_split, r_plain) << "tick " << k;
    a.take(r_split);
    b.take(r_plain);
  }

  CoefficientImage orphan = rths::make_inner_loop_only_image(1024);
  orphan.flags |= rths::kFlagAdaptiveModeBand;
  rths::seal_coefficient_image(orphan);
  EXPECT_EQ(rths::check_coefficient_image(orphan, 1024), rths::Status::bad_adaptation);
  EXPECT_EQ(rths::check_coefficient_image(split_image(), 1024), rths::Status::ok);
}

}  // namespace mode_band_stage_test
