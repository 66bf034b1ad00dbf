// The host tool's Q31 scaling (host-tools/design/fixed_point_scaling.hpp): every exponent holds
// its signal's worst case without wasting a bit, the worst case is really reached (checked by
// driving the firmware's double controller with the worst-case input sequence), the Q31
// controller does not saturate under it, and bad scaling is refused.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "firmware/signal/q31_state_space_controller.hpp"
#include "firmware/signal/state_space_controller.hpp"
#include "firmware/tick/rig_configuration.hpp"
#include "host-tools/design/coefficient_image_file.hpp"
#include "host-tools/design/fixed_point_scaling.hpp"
#include "tests/fixed-point/controller_runs.hpp"

namespace rths::fixed_point_test {
namespace {

using DoubleController = FloatingPointStateSpaceController<double>;

double full_scale(int exponent) { return std::ldexp(1.0, exponent); }

TEST(FixedPointScaling, EveryExponentHoldsItsBoundWithoutAWastedBit) {
  for (const host::StrategyModel& model : thesis_strategies()) {
    SCOPED_TRACE(model.name);
    const CoefficientImage& image = model.image;
    const host::FixedPointBounds bounds = host::fixed_point_bounds(image);
    std::printf("%-26s inputs 2^%d 2^%d, output 2^%d, filter 2^%d (||F||_1 %.4f), states", model.name.c_str(),
                image.input_exponent[0], image.input_exponent[1], image.output_exponent, image.filter_exponent,
                bounds.filter_l1_gain);
    for (int i = 0; i < image.controller_order; ++i) std::printf(" %d", image.state_exponent[i]);
    std::printf("\n");
    EXPECT_EQ(image.input_exponent[0], 2);  // +-4 in
    for (int i = 0; i < image.controller_order; ++i) {
      EXPECT_LE(bounds.state_bounds[i], full_scale(image.state_exponent[i])) << "state " << i;
      EXPECT_GT(bounds.state_bounds[i], full_scale(image.state_exponent[i] - 1)) << "state " << i;
    }
    EXPECT_LE(bounds.output_bound, full_scale(image.output_exponent));
    EXPECT_GT(bounds.output_bound, full_scale(image.output_exponent - 1));
    if (image.filter_sections > 0) {
      EXPECT_LE(bounds.filter_signal_bound, full_scale(image.filter_exponent));
      EXPECT_GT(bounds.filter_signal_bound, full_scale(image.filter_exponent - 1));
      EXPECT_GT(bounds.filter_l1_gain, 1.0);  // a Butterworth low-pass overshoots
    }
  }
}

// The worst case of state i at tick N: u_j(k) = U_j sign(h_ij(N - 1 - k)), h from the
// firmware's own double controller (impulse on input j, state read back).
TEST(FixedPointScaling, TheWorstCaseInputReachesTheBoundAndQ31DoesNotSaturate) {
  for (const host::StrategyModel& model : thesis_strategies()) {
    const CoefficientImage& image = model.image;
    if (image.controller_order == 0) continue;
    SCOPED_TRACE(model.name);
    const host::FixedPointBounds bounds = host::fixed_point_bounds(image);
    constexpr int kTicks = 8192;
    const double input_scale[2] = {full_scale(image.input_exponent[0]), full_scale(image.input_exponent[1])};
    for (int i = 0; i < image.controller_order; ++i) {
      // h_ij(m): state i, m + 1 ticks after a unit impulse on input j.
      std::vector<double> impulse[2];
      for (int j = 0; j < 2; ++j) {
        DoubleController controller;
        controller.configure(image);
        for (int k = 0; k < kTicks; ++k) {
          controller.commit(j == 0 && k == 0 ? 1.0 : 0.0, j == 1 && k == 0 ? 1.0 : 0.0);
          impulse[j].push_back(controller.state(i));
        }
      }
      DoubleController reference;
      Q31StateSpaceController fixed;
      reference.configure(image);
      fixed.configure(image);
      // Slightly inside full scale: exactly 2^e is one LSB beyond what Q31 holds.
      const double inside = 1.0 - 1e-9;
      for (int k = 0; k < kTicks; ++k) {
        const double u0 = inside * input_scale[0] * (impulse[0][kTicks - 1 - k] >= 0 ? 1 : -1);
        const double u1 = inside * input_scale[1] * (impulse[1][kTicks - 1 - k] >= 0 ? 1 : -1);
        reference.commit(u0, u1);
        fixed.commit(u0, u1);
      }
      const double reached = std::fabs(reference.state(i));
      EXPECT_GT(reached, 0.999 * bounds.state_bounds[i]) << "state " << i << ": the l1 bound is not reached";
      EXPECT_LE(reached, bounds.state_bounds[i] * (1 + 1e-9)) << "state " << i << ": the l1 bound is exceeded";
      EXPECT_EQ(fixed.saturations(), 0u) << "state " << i;
      EXPECT_NEAR(fixed.state(i), reference.state(i), 1e-6 * full_scale(image.state_exponent[i])) << "state " << i;
    }
  }
}

TEST(FixedPointScaling, RandomFullRangeInputsNeverSaturate) {
  std::mt19937 random(20261212);
  for (const host::StrategyModel& model : thesis_strategies()) {
    SCOPED_TRACE(model.name);
    const CoefficientImage& image = model.image;
    std::uniform_real_distribution<double> u0(-full_scale(image.input_exponent[0]) * 0.999999,
                                              full_scale(image.input_exponent[0]) * 0.999999);
    std::uniform_real_distribution<double> u1(-full_scale(image.input_exponent[1]) * 0.999999,
                                              full_scale(image.input_exponent[1]) * 0.999999);
    std::vector<double> desired, measured;
    for (int k = 0; k < 20000; ++k) {
      desired.push_back(u0(random));
      measured.push_back(u1(random));
    }
    Q31StateSpaceController fixed;
    controller_response(fixed, image, desired, measured);
    EXPECT_EQ(fixed.saturations(), 0u);
  }
}

TEST(FixedPointScaling, BeyondTheRangeTheQ31ControllerSaturatesInsteadOfWrapping) {
  const CoefficientImage image = make_inner_loop_only_image(kThesisTickRateHz);  // x_c = x_d, +-4 in
  Q31StateSpaceController fixed;
  fixed.configure(image);
  EXPECT_NEAR(fixed.output(3.5, 0.0), 3.5, 1e-8);
  EXPECT_NEAR(fixed.output(1e6, 0.0), 4.0, 1e-8);
  EXPECT_NEAR(fixed.output(-1e6, 0.0), -4.0, 1e-8);
  EXPECT_EQ(fixed.output(NAN, 0.0), 0.0);
}

TEST(FixedPointScaling, BumplessPresetRoundTripsThroughQ31) {
  for (const host::StrategyModel& model : thesis_strategies()) {
    const CoefficientImage& image = model.image;
    SCOPED_TRACE(model.name);
    Q31StateSpaceController fixed;
    fixed.configure(image);
    real state[kMaxControllerOrder];
    for (int i = 0; i < image.controller_order; ++i) state[i] = 0.3 * full_scale(image.state_exponent[i]) * (i % 2 ? -1 : 1);
    fixed.preset_state(state);
    for (int i = 0; i < image.controller_order; ++i)
      EXPECT_NEAR(fixed.state(i), state[i], full_scale(image.state_exponent[i] - 31)) << "state " << i;
  }
}

CoefficientImage scaled_h_infinity() {
  for (const host::StrategyModel& model : thesis_strategies())
    if (model.image.strategy == static_cast<std::uint16_t>(TrackingStrategy::h_infinity)) return model.image;
  ADD_FAILURE() << "no H-infinity strategy";
  return {};
}

TEST(FixedPointScaling, AnImageWithUnusableScalingIsRefused) {
  CoefficientImage image = scaled_h_infinity();
  ASSERT_EQ(check_coefficient_image(image, kThesisTickRateHz), Status::ok);
  CoefficientImage out_of_range = image;
  out_of_range.state_exponent[0] = 40;
  seal_coefficient_image(out_of_range);
  EXPECT_EQ(check_coefficient_image(out_of_range, kThesisTickRateHz), Status::bad_fixed_point_scaling);
  // One state scaled 2^-25 of the others: its row's coefficients a'_0j = a_0j 2^(e_j - e_0)
  // no longer fit 31 bits.
  CoefficientImage unrepresentable = image;
  unrepresentable.state_exponent[0] = static_cast<std::int8_t>(image.state_exponent[0] - 25);
  seal_coefficient_image(unrepresentable);
  EXPECT_EQ(check_coefficient_image(unrepresentable, kThesisTickRateHz), Status::bad_fixed_point_scaling);
  // The host tool refuses to write what the firmware would refuse, and says why.
  try {
    host::write_coefficient_image(::testing::TempDir() + "unrepresentable.bin", unrepresentable);
    FAIL() << "an image with unusable scaling was written";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("fixed-point scaling"), std::string::npos) << e.what();
  }
}

TEST(FixedPointScaling, ASetWhoseRangeExceedsQ31IsRefusedByTheHostTool) {
  CoefficientImage image = make_inner_loop_only_image(kThesisTickRateHz);
  image.d[0] = 1e10;  // 4e10 in of command for 4 in of input
  try {
    host::scale_for_fixed_point(image);
    FAIL() << "scaled a set whose output cannot be represented";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("controller output"), std::string::npos) << e.what();
  }
}

TEST(FixedPointScaling, TheExponentsSurviveTheImageFile) {
  const CoefficientImage image = scaled_h_infinity();
  const std::string path = ::testing::TempDir() + "scaled.bin";
  host::write_coefficient_image(path, image);
  const CoefficientImage back = host::read_coefficient_image(path);
  EXPECT_NE(back.flags & kFlagFixedPointScaled, 0u);
  for (int i = 0; i < image.controller_order; ++i) EXPECT_EQ(back.state_exponent[i], image.state_exponent[i]);
  EXPECT_EQ(back.output_exponent, image.output_exponent);
  EXPECT_EQ(back.filter_exponent, image.filter_exponent);
}

}  // namespace
}  // namespace rths::fixed_point_test
