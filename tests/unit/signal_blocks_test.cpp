#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "firmware/io/adc_scaling.hpp"
#include "firmware/io/dac_scaling.hpp"
#include "firmware/signal/biquad_cascade.hpp"
#include "firmware/signal/state_space_controller.hpp"

TEST(BiquadCascade, MatchesTheDirectDifferenceEquation) {
  rths::CoefficientImage image = rths::make_inner_loop_only_image(1024);
  image.filter_sections = 2;
  image.feedback_filter[0] = {0.2, 0.3, 0.1, -0.5, 0.2};
  image.feedback_filter[1] = {1.0, -0.4, 0.05, 0.3, 0.1};
  rths::BiquadCascade cascade;
  cascade.configure(image);
  // Independent route: each section as y = b0 x + b1 x1 + b2 x2 - a1 y1 - a2 y2 on stored histories.
  double x[2][3] = {}, y[2][3] = {};
  for (int k = 0; k < 200; ++k) {
    const double input = std::sin(0.07 * k) + (k % 17 == 0 ? 1.0 : 0.0);
    double signal = input;
    for (int s = 0; s < 2; ++s) {
      const rths::BiquadCoefficients& c = image.feedback_filter[s];
      x[s][2] = x[s][1]; x[s][1] = x[s][0]; x[s][0] = signal;
      y[s][2] = y[s][1]; y[s][1] = y[s][0];
      y[s][0] = c.b0 * x[s][0] + c.b1 * x[s][1] + c.b2 * x[s][2] - c.a1 * y[s][1] - c.a2 * y[s][2];
      signal = y[s][0];
    }
    ASSERT_NEAR(cascade.step(input), signal, 1e-12) << "tick " << k;
  }
}

TEST(BiquadCascade, SteadyStatePresetGivesNoTransient) {
  rths::CoefficientImage image = rths::make_inner_loop_only_image(1024);
  image.filter_sections = 1;
  image.feedback_filter[0] = {0.02, 0.04, 0.02, -1.56, 0.64};  // DC gain 0.08 / 0.08 = 1
  rths::BiquadCascade cascade;
  cascade.configure(image);
  cascade.preset_steady_state(0.7);
  for (int k = 0; k < 50; ++k) ASSERT_NEAR(cascade.step(0.7), 0.7, 1e-12);
}

TEST(StateSpaceController, LinearInverseIsAlphaTimesPresentMinusAlphaMinusOneTimesPrevious) {
  rths::CoefficientImage image = rths::make_inner_loop_only_image(1024);
  image.controller_order = 1;
  image.b[0][0] = 1.0;
  image.c[0] = -14.0;
  image.d[0] = 15.0;
  rths::StateSpaceController controller;
  controller.configure(image);
  double previous = 0.0;
  for (int k = 0; k < 20; ++k) {
    const double desired = 0.01 * k * k;
    EXPECT_DOUBLE_EQ(controller.output(desired, 0.0), 15.0 * desired - 14.0 * previous);
    controller.commit(desired, 0.0);
    previous = desired;
  }
}

TEST(DacScaling, SaturatesAtTheConverterEndsAndMapsNanToMidScale) {
  rths::DacChannelScaling dac;
  dac.configure({0.2, 0.0}, 16);  // 0.2 in/V: +-10 V is +-2 in
  EXPECT_EQ(dac.to_counts(0.0), 0);
  EXPECT_EQ(dac.to_counts(1.0), 16384);  // 5 V
  EXPECT_EQ(dac.to_counts(-1.0), -16384);
  EXPECT_EQ(dac.to_counts(2.5), 32767);
  EXPECT_EQ(dac.to_counts(-2.5), -32768);
  EXPECT_EQ(dac.to_counts(std::numeric_limits<double>::quiet_NaN()), 0);
  EXPECT_EQ(dac.to_counts(std::numeric_limits<double>::infinity()), 32767);
  EXPECT_NEAR(dac.to_units(dac.to_counts(0.123456)), 0.123456, 0.5 * 2.0 / 32768);
}

TEST(AdcScaling, CountsToUnitsThroughTheCalibration) {
  rths::AdcChannelScaling adc;
  adc.configure({220.0, 0.0});  // load cell, lb/V
  EXPECT_DOUBLE_EQ(adc.to_units(131071), 220.0 * 10.0 * 131071.0 / 131072.0);
  EXPECT_DOUBLE_EQ(adc.to_units(-131072), -2200.0);
}
