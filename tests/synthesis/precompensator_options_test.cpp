// Issue 13, item 3: a target with integral action (a pole at s = 0) and a damping floor on the
// plant poles W inverts (host-tools/design/h_infinity_design.hpp). Each against an independent
// figure: the shaped plant's and W's poles where they must be, the static tracking gain of the
// tick-exact loop, the firmware's own image check, and the real loop of the same plant with and
// without the floor.
#include <gtest/gtest.h>

#include "firmware/coefficients/coefficient_image.hpp"
#include "host-tools/analysis/rths_analysis.hpp"
#include "host-tools/config/config_error.hpp"
#include "host-tools/design/design_file.hpp"
#include "tests/synthesis/thesis_design.hpp"

namespace rths::host {
namespace {

using synthesis_test::kThesisDesign;
constexpr double kPeriod = 1.0 / 1024;

// The thesis's target without its constant term: 239000 / (s^2 + 628.32 s), an integrator
// with the same high-frequency shape (the thesis's pole at -6.3 rad/s moves to 0).
HInfinityDesignParameters integrating_target() {
  HInfinityDesignParameters p = read_design_file(kThesisDesign);
  p.target_denominator = {1, 628.32, 0};
  return p;
}

double smallest_pole_magnitude(const StateSpace& s) { return poles(s).cwiseAbs().minCoeff(); }

// Static gain x_m/x_d of the tick-exact loop (z = 1).
double static_tracking(const HInfinityDesign& d) {
  return std::abs(discrete_tracking(zero_order_hold(d.plant, kPeriod), d.image, 0.0, kPeriod));
}

TEST(IntegratorTarget, IsSynthesisedWithTheExactIntegratorAndRunsWithALeakTheFirmwareAccepts) {
  const HInfinityDesign d = design_h_infinity(integrating_target());
  EXPECT_EQ(d.target_integrators, 1);
  EXPECT_LT(smallest_pole_magnitude(d.shaped_plant), 1e-9);  // the synthesis sees s = 0 itself
  EXPECT_LT(d.ncf.control.relative_residual, 1e-10);
  EXPECT_LT(d.ncf.filter.relative_residual, 1e-10);
  EXPECT_NEAR(smallest_pole_magnitude(d.precompensator), 1.0 / 600, 1e-9);  // W: 1/(s + 1/600)
  EXPECT_EQ(check_coefficient_image(d.image, 1024), Status::ok);  // the firmware's own check
  EXPECT_TRUE(d.real_loop.stable());
  EXPECT_EQ(d.real_loop.unstable_poles_nyquist, 0);
  EXPECT_TRUE(d.violations.empty()) << (d.violations.empty() ? "" : d.violations.front());
}

// Integral action: the static tracking gain is 1 to the leak's precision; the thesis's own
// target (a pole at -6.3 rad/s instead of 0) leaves a static error many times larger.
TEST(IntegratorTarget, RemovesTheStaticTrackingError) {
  const HInfinityDesign integrating = design_h_infinity(integrating_target());
  const HInfinityDesign thesis = design_h_infinity_from_file(kThesisDesign);
  const double with = std::abs(static_tracking(integrating) - 1), without = std::abs(static_tracking(thesis) - 1);
  EXPECT_LT(with, 1e-3);
  EXPECT_GT(without, 10 * with);
}

TEST(IntegratorTarget, BadTargetsAndLeaksNameTheirField) {
  HInfinityDesignParameters p = integrating_target();
  p.target_denominator = {1, 628.32, 0, 0};
  EXPECT_THROW(
      {
        try {
          design_h_infinity(p);
        } catch (const std::invalid_argument& e) {
          EXPECT_NE(std::string(e.what()).find("target.denominator"), std::string::npos) << e.what();
          throw;
        }
      },
      std::invalid_argument);
  p = integrating_target();
  p.integrator_leak_s = 5000;  // slower than the image check accepts
  EXPECT_THROW(
      {
        try {
          design_h_infinity(p);
        } catch (const std::invalid_argument& e) {
          EXPECT_NE(std::string(e.what()).find("precompensator.integrator_leak_s"), std::string::npos) << e.what();
          throw;
        }
      },
      std::invalid_argument);
  p = integrating_target();
  p.target_denominator = {1, -628.32, 0};  // the other pole unstable
  EXPECT_THROW(design_h_infinity(p), std::invalid_argument);
}

}  // namespace
}  // namespace rths::host
