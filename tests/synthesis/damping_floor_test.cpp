// The damping floor on W (precompensator.damping_floor, issue 13 item 3): a plant pole pair
// damped below the floor is inverted at the floor's damping with its own natural frequency, and
// every other pole exactly. Checked against figures computed here from the polynomials: W G
// equals gain Gd/R D_floor/D_light at every frequency, the light pair stays a pole of the shaped
// plant, a floor below every plant mode's damping changes nothing (the image bit for bit), and
// on the thesis knobs with a 67 Hz mode at damping 0.004 the floor turns the unstable real loop
// stable while the mode's closed-loop damping stays below the 0.05 requirement (refused).
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <cstdio>
#include <cstring>

#include "host-tools/design/design_file.hpp"
#include "tests/synthesis/thesis_design.hpp"

namespace rths::host {
namespace {

using synthesis_test::kThesisDesign;
constexpr double kLightModeHz = 67.0, kLightModeDamping = 0.004;

// The thesis knobs on the thesis plant times a unit-gain mode w^2 / (s^2 + 2 zeta w s + w^2),
// the minimum roll-off (the 5-pole plant).
HInfinityDesignParameters thesis_with_light_mode(double floor, double mode_hz = kLightModeHz) {
  HInfinityDesignParameters p = read_design_file(kThesisDesign);
  const double w = 2 * M_PI * mode_hz;
  p.plant_numerator = scale(p.plant_numerator, w * w);
  p.plant_denominator = multiply(p.plant_denominator, {1, 2 * kLightModeDamping * w, w * w});
  p.roll_off_poles = -1;
  p.damping_floor = floor;
  return p;
}

Polynomial pair(double hz, double damping) {
  const double w = 2 * M_PI * hz;
  return {1, 2 * damping * w, w * w};
}

TEST(DampingFloor, WInvertsTheLightModeAtTheFloorAndEveryOtherPoleExactly) {
  const double floor = 0.1;
  const HInfinityDesignParameters p = thesis_with_light_mode(floor);
  const HInfinityDesign d = design_h_infinity(p);
  ASSERT_EQ(d.floored_plant_modes.size(), 1u);
  EXPECT_NEAR(d.floored_plant_modes[0].frequency_hz, kLightModeHz, 1e-9 * kLightModeHz);
  EXPECT_NEAR(d.floored_plant_modes[0].damping_ratio, kLightModeDamping, 1e-9);
  const int roll_off_poles = 4;  // relative degree 6 (plant) - 2 (target)
  const Polynomial roll = roll_off(2 * M_PI * p.roll_off_hz, roll_off_poles);
  for (double hz : {0.5, 5.0, 30.0, 66.0, 67.0, 68.0, 150.0, 400.0}) {
    const std::complex<double> s(0, 2 * M_PI * hz);
    const std::complex<double> wg = siso_response(d.precompensator, s) * siso_response(d.plant, s);
    const std::complex<double> expected = p.shaping_gain * evaluate(p.target_numerator, s) / evaluate(p.target_denominator, s) /
                                          evaluate(roll, s) * evaluate(pair(kLightModeHz, floor), s) /
                                          evaluate(pair(kLightModeHz, kLightModeDamping), s);
    EXPECT_LT(std::abs(wg - expected), 1e-7 * std::abs(expected)) << hz << " Hz";
  }
  // The light pair is a pole of the shaped plant: the synthesis sees the mode.
  bool found = false;
  for (const std::complex<double>& pole : poles(d.shaped_plant)) {
    const double w = std::abs(pole);
    if (std::abs(w / (2 * M_PI) - kLightModeHz) < 1e-6 * kLightModeHz && std::abs(-pole.real() / w - kLightModeDamping) < 1e-6) found = true;
  }
  EXPECT_TRUE(found);
  // Without the floor W cancels it: no such pole in the shaped plant.
  const HInfinityDesign exact = design_h_infinity(thesis_with_light_mode(0));
  for (const std::complex<double>& pole : poles(exact.shaped_plant))
    EXPECT_GT(std::abs(std::abs(pole) / (2 * M_PI) - kLightModeHz), 1.0) << "a pole at " << std::abs(pole) / (2 * M_PI) << " Hz";
}

TEST(DampingFloor, AFloorBelowEveryPlantModesDampingChangesNothing) {
  const HInfinityDesign exact = design_h_infinity(thesis_with_light_mode(0));
  const HInfinityDesign low = design_h_infinity(thesis_with_light_mode(0.5 * kLightModeDamping));
  EXPECT_TRUE(low.floored_plant_modes.empty());
  EXPECT_EQ(std::memcmp(&exact.image, &low.image, sizeof exact.image), 0);
}

TEST(DampingFloor, StabilisesTheRealLoopButTheModeStaysBelowTheRequirement) {
  const HInfinityDesign exact = design_h_infinity(thesis_with_light_mode(0));
  const HInfinityDesign floored = design_h_infinity(thesis_with_light_mode(0.1));
  // Exact inverse: the ZOH plant against the Tustin controller does not cancel the mode.
  EXPECT_FALSE(exact.real_loop.stable());
  EXPECT_GT(exact.real_loop.spectral_radius, 1.0);
  EXPECT_EQ(exact.real_loop.unstable_poles_nyquist, exact.real_loop.unstable_poles);
  // With the floor: stable by the eigenvalues and by the Nyquist count, ...
  EXPECT_TRUE(floored.real_loop.stable());
  EXPECT_LT(floored.real_loop.spectral_radius, 1.0);
  EXPECT_EQ(floored.real_loop.unstable_poles_nyquist, 0);
  // ... the lightest mode is the plant's, near 67 Hz, damped more than the plant's 0.004 but
  // less than the requirement's 0.05: the design is refused with that mode named.
  const Mode lightest = floored.real_loop.lightest_mode;
  EXPECT_NEAR(lightest.frequency_hz, kLightModeHz, 5.0);
  EXPECT_GT(lightest.damping_ratio, kLightModeDamping);
  EXPECT_LT(lightest.damping_ratio, floored.parameters.requirements.minimum_closed_loop_damping);
  EXPECT_FALSE(floored.violations.empty());
}

// The side effect (docs/synthesis.md): a light mode far above the crossover (400 Hz) that the
// floor keeps out of W stays in the shaped plant, so the controller gets its own lightly damped
// copy; Tustin maps that copy to a lower frequency, f_d = (1/(pi T)) atan(tan(pi f_p T) f / f_p)
// with the pre-warp f_p, where the plant has no mode to meet it: a new closed-loop mode at
// about 289.6 Hz, damped less than the plant's 0.004. Without the floor it is not there.
TEST(DampingFloor, AModeFarAboveTheCrossoverLeavesALighterModeAtItsTustinImage) {
  const double mode_hz = 400.0;
  const HInfinityDesign exact = design_h_infinity(thesis_with_light_mode(0, mode_hz));
  const HInfinityDesign floored = design_h_infinity(thesis_with_light_mode(0.05, mode_hz));
  const double period = 1.0 / floored.parameters.sample_rate_hz, f_p = floored.prewarp_hz;
  ASSERT_GT(f_p, 0);
  const double image_hz = std::atan(std::tan(M_PI * f_p * period) * mode_hz / f_p) / (M_PI * period);
  const auto near_image = [&](const RealLoop& loop) {
    for (const Mode& m : loop.modes)
      if (std::abs(m.frequency_hz - image_hz) < 0.03 * image_hz && m.damping_ratio < kLightModeDamping) return m;
    return Mode{NAN, NAN};
  };
  EXPECT_TRUE(std::isnan(near_image(exact.real_loop).frequency_hz));
  const Mode side = near_image(floored.real_loop);
  ASSERT_FALSE(std::isnan(side.frequency_hz)) << "no light mode near " << image_hz << " Hz";
  std::printf("400 Hz plant mode, floor 0.05: closed-loop mode %.1f Hz at damping %.4f (Tustin image %.1f Hz)\n",
              side.frequency_hz, side.damping_ratio, image_hz);
  EXPECT_TRUE(floored.real_loop.stable());
  EXPECT_FALSE(floored.violations.empty());  // below the 0.05 closed-loop damping requirement
}

}  // namespace
}  // namespace rths::host
