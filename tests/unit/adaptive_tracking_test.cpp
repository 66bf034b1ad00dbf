#include "firmware/signal/adaptive_tracking.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <deque>
#include <random>

// The adaptive amplitude and lead stage alone (firmware/signal/adaptive_tracking.hpp), closed
// around plants whose answers are known analytically: a plant of the stage's own model class
// x_m(k) = G0 r(k-1) + G1 (r(k-1) - r(k-2)) must be identified exactly and inverted to first
// order (amplitude 1/G0, lead -G1/G0^2); a wrong plant may push the parameters to their bounds,
// never past; altered commands and noise-dominated signals take no step; a stuck actuator
// makes it fall back to the linear design.
namespace {

using rths::AdaptiveTracking;
using rths::CoefficientImage;

constexpr double kRate = 1024.0;
constexpr double kPi = 3.14159265358979323846;
constexpr double kMaxDisplacement = 1.8;  // the thesis rig's: sets the excitation floor
constexpr double kSingle = 1e-6;          // a bound held in single precision (adaptation_real)

CoefficientImage adaptive_image(int gain_exponent = 8, int amplitude_percent = 30, int lead_sixteenths = 48) {
  CoefficientImage image = rths::make_inner_loop_only_image(1024);
  image.flags |= rths::kFlagAdaptiveTracking;
  image.adaptation = {static_cast<std::uint8_t>(gain_exponent), 8, static_cast<std::uint8_t>(amplitude_percent),
                      static_cast<std::uint8_t>(lead_sixteenths)};
  rths::seal_coefficient_image(image);
  return image;
}

// Two tones, 2 and 7 Hz, 0.05 in: an RTHS-like desired displacement x_d(k+1).
double desired_at(std::uint32_t k) {
  const double t = k / kRate;
  return 0.03 * std::sin(2 * kPi * 2 * t) + 0.02 * std::sin(2 * kPi * 7 * t);  // from rest, as a test starts
}

// x_m(k) = g0 r(k-1 - extra_delay) + g1 (r(k-1 - extra_delay) - r(k-2 - extra_delay)).
struct ModelPlant {
  double g0, g1;
  int extra_delay = 0;
  std::deque<double> references = std::deque<double>(16, 0.0);  // newest first
  double measure() const {
    const double r1 = references[extra_delay], r2 = references[extra_delay + 1];
    return g0 * r1 + g1 * (r1 - r2);
  }
  void take(double reference) {
    references.push_front(reference);
    references.pop_back();
  }
};

struct LoopRun {
  double final_rms_error = 0;  // one-tick tracking error over the last second
  double min_amplitude = 1, max_amplitude = 1, min_lead = 0, max_lead = 0;
};

// Every tick of the run inside amplitude 1 +- amplitude_bound and lead +- lead_bound ticks
// (the amplitude bound held in single precision).
void expect_inside(const LoopRun& run, double amplitude_bound, double lead_bound) {
  EXPECT_GE(run.min_amplitude, 1 - amplitude_bound - kSingle);
  EXPECT_LE(run.max_amplitude, 1 + amplitude_bound + kSingle);
  EXPECT_GE(run.min_lead, -lead_bound);
  EXPECT_LE(run.max_lead, lead_bound);
}

// Closes the stage around `plant` for `ticks`, desired from desired_at(), measurement noise of
// RMS `noise` (seeded), `may_adapt` on every tick.
LoopRun close_loop(AdaptiveTracking& stage, ModelPlant& plant, std::uint32_t ticks, double noise = 0, bool may_adapt = true,
               double desired_scale = 1) {
  std::mt19937 generator(7);
  std::normal_distribution<double> white(0.0, 1.0);
  LoopRun run;
  double sum = 0;
  std::uint32_t counted = 0;
  for (std::uint32_t k = 0; k < ticks; ++k) {
    const double measured = plant.measure() + noise * white(generator);
    const double desired_next = desired_scale * desired_at(k + 1);
    const double reference = stage.reference(desired_next, measured, may_adapt);
    plant.take(reference);
    if (k + std::uint32_t(kRate) >= ticks) {
      // x_m(k+1) (the plant's next measurement, noise-free) against x_d(k+1).
      const double e = desired_next - plant.measure();
      sum += e * e;
      ++counted;
    }
    run.min_amplitude = std::min(run.min_amplitude, double(stage.amplitude()));
    run.max_amplitude = std::max(run.max_amplitude, double(stage.amplitude()));
    run.min_lead = std::min(run.min_lead, double(stage.lead_ticks()));
    run.max_lead = std::max(run.max_lead, double(stage.lead_ticks()));
  }
  run.final_rms_error = counted ? std::sqrt(sum / counted) : 0;
  return run;
}

TEST(AdaptiveTracking, OffPassesTheDesiredDisplacementThroughBitForBit) {
  AdaptiveTracking stage;
  stage.configure(rths::make_inner_loop_only_image(1024), kMaxDisplacement);
  EXPECT_FALSE(stage.enabled());
  for (std::uint32_t k = 0; k < 2000; ++k) {
    const rths::real x = rths::real(desired_at(k));
    EXPECT_EQ(stage.reference(x, rths::real(0.5) * x, true), x);
  }
}

TEST(AdaptiveTracking, IdentifiesAPlantOfItsModelClassAndInvertsIt) {
  // A slow actuator: 10 % low and half a tick late (x_m(k) = 0.9 (r(k-1) + r(k-2)) / 2, so
  // G0 = 0.9, G1 = -0.45): the stage must find amplitude 1/0.9 and lead 0.45/0.81 ticks.
  AdaptiveTracking stage;
  stage.configure(adaptive_image(), kMaxDisplacement);
  ModelPlant plant{0.9, -0.45};
  const LoopRun adapted = close_loop(stage, plant, 40000);
  EXPECT_NEAR(stage.model_gain(), 0.9, 1e-3);
  EXPECT_NEAR(stage.model_difference_gain(), -0.45, 5e-3);
  EXPECT_NEAR(stage.amplitude(), 1 / 0.9, 2e-3);
  EXPECT_NEAR(stage.lead_ticks(), 0.45 / 0.81, 1e-2);
  EXPECT_FALSE(stage.fallen_back());
  EXPECT_EQ(stage.bound_hits(), 0u);

  AdaptiveTracking off;
  off.configure(rths::make_inner_loop_only_image(1024), kMaxDisplacement);
  ModelPlant same{0.9, -0.45};
  const LoopRun linear = close_loop(off, same, 40000);
  std::printf("one-tick RMS tracking error: adapted %.3g in, without the stage %.3g in\n", adapted.final_rms_error,
              linear.final_rms_error);
  // First-order inverse: what is left is second order in the plant's lag (w T * 0.5)^2 ~ 1e-3.
  EXPECT_LT(adapted.final_rms_error, linear.final_rms_error / 20);
}

TEST(AdaptiveTracking, OnThePlantItAssumesItStaysAtOneAndZero) {
  AdaptiveTracking stage;
  stage.configure(adaptive_image(), kMaxDisplacement);
  ModelPlant exact{1.0, 0.0};
  const LoopRun run = close_loop(stage, exact, 20000);
  // Single precision (adaptation_real): the model's prediction error is round-off, 1e-7 of it.
  EXPECT_NEAR(stage.amplitude(), 1.0, 1e-5);
  EXPECT_NEAR(stage.lead_ticks(), 0.0, 1e-5);
  EXPECT_LT(run.final_rms_error, 1e-7);
}

TEST(AdaptiveTracking, AWrongPlantPushesItToItsBoundsNeverPast) {
  // 20 % low and a whole tick late: the inverse wants amplitude 1.25 and a lead of 1.25 ticks;
  // the image allows 1 +- 0.2 and +- 1 tick.
  AdaptiveTracking stage;
  stage.configure(adaptive_image(8, 20, 16), kMaxDisplacement);
  ModelPlant wrong{0.8, 0.0, 1};
  const LoopRun run = close_loop(stage, wrong, 40000);
  expect_inside(run, 0.2, 1.0);
  EXPECT_FALSE(stage.fallen_back()) << "the error stays below half the signal: a bound, not the fallback, holds it";
  EXPECT_GT(stage.bound_hits(), 0u);
  EXPECT_FLOAT_EQ(stage.amplitude(), 1.2f) << "held at the bound the plant pushes it to";
  EXPECT_FLOAT_EQ(stage.lead_ticks(), 1.0f);
}

TEST(AdaptiveTracking, APlantFarOutsideItsModelStaysBoundedOrFallsBack) {
  // 30 % low and 3 ticks late: the two-parameter model cannot follow; whatever the fit does,
  // every tick's parameters stay inside 1 +- 0.2 and +- 2 ticks.
  AdaptiveTracking stage;
  stage.configure(adaptive_image(8, 20, 32), kMaxDisplacement);
  ModelPlant wrong{0.7, 0.0, 3};
  const LoopRun run = close_loop(stage, wrong, 40000);
  expect_inside(run, 0.2, 2.0);
  EXPECT_TRUE(stage.fallen_back() || stage.bound_hits() > 0);
}

TEST(AdaptiveTracking, AStuckActuatorMakesItFallBackToTheLinearDesign) {
  AdaptiveTracking stage;
  stage.configure(adaptive_image(), kMaxDisplacement);
  ModelPlant slow{0.9, -0.45};
  close_loop(stage, slow, 20000);
  ASSERT_GT(std::fabs(stage.amplitude() - 1), 0.05) << "adapted before the fault";
  ModelPlant stuck{0.0, 0.0};  // the actuator no longer moves: x_m = 0
  close_loop(stage, stuck, 4000);
  EXPECT_TRUE(stage.fallen_back());
  EXPECT_EQ(stage.amplitude(), 1);
  EXPECT_EQ(stage.lead_ticks(), 0);
  // and it stays there when the plant recovers (until the next configuration)
  ModelPlant recovered{0.9, -0.45};
  close_loop(stage, recovered, 20000);
  EXPECT_TRUE(stage.fallen_back());
  EXPECT_EQ(stage.amplitude(), 1);
  EXPECT_EQ(stage.lead_ticks(), 0);
}

TEST(AdaptiveTracking, NoStepWhileTheCommandIsAltered) {
  AdaptiveTracking stage;
  stage.configure(adaptive_image(), kMaxDisplacement);
  ModelPlant slow{0.9, -0.45};
  close_loop(stage, slow, 20000, 0, /*may_adapt=*/false);
  EXPECT_EQ(stage.amplitude(), 1);
  EXPECT_EQ(stage.lead_ticks(), 0);
  EXPECT_EQ(stage.model_gain(), 1);
}

TEST(AdaptiveTracking, NoStepWhereTheSensorNoiseIsAsLargeAsTheSignal) {
  // 1e-4 in of LVDT noise (the thesis rig's) against a desired signal of 5e-5 in: gated.
  AdaptiveTracking stage;
  stage.configure(adaptive_image(), kMaxDisplacement);
  ModelPlant slow{0.9, -0.45};
  close_loop(stage, slow, 20000, 1e-4, true, 1e-3);
  EXPECT_EQ(stage.amplitude(), 1);
  EXPECT_EQ(stage.lead_ticks(), 0);
  // The same noise under the full signal (SNR ~ 300): the fit takes the steps and, the noise
  // being in the output only, lands on the plant within the noise's scatter.
  AdaptiveTracking loud;
  loud.configure(adaptive_image(), kMaxDisplacement);
  ModelPlant same{0.9, -0.45};
  close_loop(loud, same, 40000, 1e-4);
  EXPECT_NEAR(loud.amplitude(), 1 / 0.9, 5e-3);
  EXPECT_NEAR(loud.lead_ticks(), 0.45 / 0.81, 0.1);
}

}  // namespace
