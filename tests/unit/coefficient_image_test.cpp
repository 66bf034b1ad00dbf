#include "firmware/coefficients/coefficient_image.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "firmware/calibration/activation_check.hpp"
#include "host-tools/design/linear_inverse_compensation.hpp"

namespace {

rths::CoefficientImage stable_second_order() {
  rths::CoefficientImage image = rths::make_inner_loop_only_image(1024);
  image.controller_order = 2;
  image.a[0][0] = 0.9;
  image.a[0][1] = 0.5;
  image.a[1][1] = 0.8;  // eigenvalues 0.9 and 0.8 (upper triangular)
  image.b[0][0] = 1.0;
  image.c[1] = 1.0;
  rths::seal_coefficient_image(image);
  return image;
}

}  // namespace

TEST(CoefficientImage, DefaultAndLinearInverseImagesAreValid) {
  EXPECT_EQ(rths::check_coefficient_image(rths::make_inner_loop_only_image(1024), 1024), rths::Status::ok);
  EXPECT_EQ(rths::check_coefficient_image(rths::host::make_linear_inverse_image(15.0, 1024), 1024), rths::Status::ok);
  EXPECT_EQ(rths::check_coefficient_image(stable_second_order(), 1024), rths::Status::ok);
}

TEST(CoefficientImage, RefusesEachKindOfDamage) {
  rths::CoefficientImage image = stable_second_order();
  image.c[0] = 2.0;  // changed after sealing
  EXPECT_EQ(rths::check_coefficient_image(image, 1024), rths::Status::bad_crc);

  image = stable_second_order();
  image.magic ^= 1;
  rths::seal_coefficient_image(image);
  EXPECT_EQ(rths::check_coefficient_image(image, 1024), rths::Status::bad_magic);

  image = stable_second_order();
  image.layout_version = rths::kCoefficientLayoutVersion + 1;
  rths::seal_coefficient_image(image);
  EXPECT_EQ(rths::check_coefficient_image(image, 1024), rths::Status::bad_layout_version);

  EXPECT_EQ(rths::check_coefficient_image(stable_second_order(), 1000), rths::Status::bad_sample_rate);

  image = stable_second_order();
  image.controller_order = rths::kMaxControllerOrder + 1;
  rths::seal_coefficient_image(image);
  EXPECT_EQ(rths::check_coefficient_image(image, 1024), rths::Status::bad_dimension);

  image = stable_second_order();
  image.a[5][5] = std::numeric_limits<double>::quiet_NaN();  // outside the used order: still refused
  rths::seal_coefficient_image(image);
  EXPECT_EQ(rths::check_coefficient_image(image, 1024), rths::Status::not_finite);
}

TEST(CoefficientImage, RefusesUnstableAndMarginalControllers) {
  rths::CoefficientImage image = stable_second_order();
  image.a[1][1] = 1.0;  // a pole on the unit circle: an integrator
  rths::seal_coefficient_image(image);
  EXPECT_EQ(rths::check_coefficient_image(image, 1024), rths::Status::unstable_controller);

  image = stable_second_order();
  image.a[0][0] = -1.02;
  rths::seal_coefficient_image(image);
  EXPECT_EQ(rths::check_coefficient_image(image, 1024), rths::Status::unstable_controller);

  // A rotation with modulus 0.999 (a lightly damped mode near 1 Hz) is stable.
  image = stable_second_order();
  const double angle = 2.0 * M_PI * 1.0 / 1024.0;
  image.a[0][0] = 0.999 * std::cos(angle);
  image.a[0][1] = -0.999 * std::sin(angle);
  image.a[1][0] = 0.999 * std::sin(angle);
  image.a[1][1] = 0.999 * std::cos(angle);
  rths::seal_coefficient_image(image);
  EXPECT_EQ(rths::check_coefficient_image(image, 1024), rths::Status::ok);

  // An unstable feedback-filter section is refused too.
  image = stable_second_order();
  image.filter_sections = 1;
  image.feedback_filter[0] = {1.0, 0.0, 0.0, 0.0, 1.01};
  rths::seal_coefficient_image(image);
  EXPECT_EQ(rths::check_coefficient_image(image, 1024), rths::Status::unstable_controller);
}

// Every set the host tool designs carries the Q31 flag and must still activate; a flag this
// firmware does not know is refused (a set made for a newer firmware is not half-honoured).
TEST(CoefficientImage, ActivationTakesTheKnownFlagsAndRefusesAnUnknownOne) {
  rths::CoefficientImage image = rths::host::make_linear_inverse_image(15.0, 1024);
  ASSERT_NE(image.flags & rths::kFlagFixedPointScaled, 0u);
  EXPECT_EQ(rths::check_activation(image, 1024), rths::Status::ok);
  image.flags |= rths::kFlagBumpless;
  rths::seal_coefficient_image(image);
  EXPECT_EQ(rths::check_activation(image, 1024), rths::Status::ok);
  image.flags |= 1u << 7;
  rths::seal_coefficient_image(image);
  EXPECT_EQ(rths::check_activation(image, 1024), rths::Status::bad_dimension);
}

// The adaptive stage's four bytes (issue 14): meaningful only with kFlagAdaptiveTracking, each
// in its range; zero otherwise, so a stray value cannot hide in a set that looks linear.
TEST(CoefficientImage, AdaptationParametersAreCheckedWithTheirFlag) {
  auto with = [](std::uint32_t flag, rths::TrackingAdaptation adaptation) {
    rths::CoefficientImage image = rths::make_inner_loop_only_image(1024);
    image.flags |= flag;
    image.adaptation = adaptation;
    rths::seal_coefficient_image(image);
    return rths::check_coefficient_image(image, 1024);
  };
  const std::uint32_t on = rths::kFlagAdaptiveTracking;
  EXPECT_EQ(with(on, {8, 8, 20, 32}), rths::Status::ok);
  EXPECT_EQ(with(on, {7, 2, 1, 1}), rths::Status::ok) << "lower ends";
  EXPECT_EQ(with(on, {20, 16, 50, 64}), rths::Status::ok) << "upper ends";
  EXPECT_EQ(with(on, {0, 0, 0, 0}), rths::Status::bad_adaptation) << "flag without parameters";
  EXPECT_EQ(with(0, {8, 8, 20, 32}), rths::Status::bad_adaptation) << "parameters without the flag";
  EXPECT_EQ(with(0, {0, 0, 0, 1}), rths::Status::bad_adaptation);
  EXPECT_EQ(with(on, {6, 8, 20, 32}), rths::Status::bad_adaptation) << "step 2^-6 too fast";
  EXPECT_EQ(with(on, {21, 8, 20, 32}), rths::Status::bad_adaptation);
  EXPECT_EQ(with(on, {8, 1, 20, 32}), rths::Status::bad_adaptation);
  EXPECT_EQ(with(on, {8, 17, 20, 32}), rths::Status::bad_adaptation);
  EXPECT_EQ(with(on, {8, 8, 51, 32}), rths::Status::bad_adaptation) << "amplitude bound above 50 %";
  EXPECT_EQ(with(on, {8, 8, 0, 32}), rths::Status::bad_adaptation);
  EXPECT_EQ(with(on, {8, 8, 20, 65}), rths::Status::bad_adaptation) << "lead bound above 4 ticks";
  EXPECT_EQ(with(on, {8, 8, 20, 0}), rths::Status::bad_adaptation);
  EXPECT_NE(std::string(rths::describe(rths::Status::bad_adaptation)), "unknown status");
}
