// The loop that runs (issue 13, host-tools/design/real_loop.hpp): a design is judged on the
// plant as the tick runs it, not on the shaped plant. Each figure is cross-checked by a second
// route: the count of unstable poles from the eigenvalues against the Nyquist argument
// principle; the gain margin against the spectral radius of the loop with the controller scaled
// by it; the delay margin against whole ticks of added latency.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "host-tools/analysis/rths_loop_model.hpp"
#include "host-tools/config/config_error.hpp"
#include "host-tools/design/design_command.hpp"
#include "host-tools/design/design_file.hpp"
#include "tests/synthesis/thesis_design.hpp"

namespace rths::host {
namespace {

using synthesis_test::kThesisDesign;
using synthesis_test::thesis_design;

// The thesis's plant with one more lightly damped mode (unit DC gain) at `hz`: a servo-valve
// or a specimen mode that the thesis's 4-pole model does not have.
HInfinityDesignParameters thesis_with_mode(double hz, double damping) {
  HInfinityDesignParameters p = read_design_file(kThesisDesign);
  const double w = 2 * M_PI * hz;
  p.plant_numerator = scale(p.plant_numerator, w * w);
  p.plant_denominator = multiply(p.plant_denominator, {1, 2 * damping * w, w * w});
  p.roll_off_poles = -1;  // the minimum that keeps W proper (4 here)
  return p;
}

int run_design(const std::vector<std::string>& arguments, std::string* printed = nullptr) {
  testing::internal::CaptureStderr();
  testing::internal::CaptureStdout();
  int status = 1;
  try {
    status = design_command(arguments);
  } catch (const std::exception& e) {
    std::cerr << e.what();
  }
  const std::string out = testing::internal::GetCapturedStdout();
  const std::string err = testing::internal::GetCapturedStderr();
  if (printed) *printed = out + err;
  return status;
}

std::string write_design(const std::string& name, const HInfinityDesignParameters& p, const nlohmann::json& extra = {}) {
  std::ifstream stream(kThesisDesign);
  nlohmann::json j = nlohmann::json::parse(stream);
  j["plant"] = {{"numerator", p.plant_numerator}, {"denominator", p.plant_denominator}};
  j["precompensator"].erase("roll_off_poles");
  j.erase("plant_set");  // the thesis file's P study is for the thesis plant
  if (p.roll_off_poles >= 0) j["precompensator"]["roll_off_poles"] = p.roll_off_poles;
  for (auto it = extra.begin(); extra.is_object() && it != extra.end(); ++it) j[it.key()] = it.value();
  const std::string path = (std::filesystem::temp_directory_path() / ("rths-real-loop-" + name + ".json")).string();
  std::ofstream(path) << j.dump(2);
  return path;
}

double spectral_radius_with(const HInfinityDesign& d, double controller_gain, int latency) {
  CoefficientImage image = d.image;
  for (int i = 0; i < image.controller_order; ++i) image.c[i] *= controller_gain;
  image.d[0] *= controller_gain;
  image.d[1] *= controller_gain;
  return assess_real_loop(d.plant, image, latency).spectral_radius;
}

TEST(RealLoop, ThesisDesignPassesWithItsRealMarginsPrinted) {
  const HInfinityDesign& d = thesis_design();
  EXPECT_TRUE(d.violations.empty()) << d.violations.front();
  EXPECT_TRUE(d.real_loop.stable());
  EXPECT_EQ(d.real_loop.unstable_poles_nyquist, 0);
  EXPECT_GE(d.real_loop.margins.gain_margin_db, 4.0);
  EXPECT_GE(d.real_loop.margins.phase_margin_deg, 35.0);
  const auto directory = std::filesystem::temp_directory_path();
  std::string printed;
  ASSERT_EQ(run_design({kThesisDesign, "--image", (directory / "rths-real-loop-thesis.rthsc").string(), "--report",
                        (directory / "rths-real-loop-thesis.json").string()},
                       &printed),
            0)
      << printed;
  EXPECT_NE(printed.find("real loop (plant ZOH"), std::string::npos) << printed;
  char expected[64];
  std::snprintf(expected, sizeof expected, "GM %.2f dB", d.real_loop.margins.gain_margin_db);
  EXPECT_NE(printed.find(expected), std::string::npos) << printed;
  EXPECT_NE(printed.find("shaped plant Gs K"), std::string::npos) << printed;
  EXPECT_NE(printed.find(": met"), std::string::npos) << printed;
}

// With the ZOH plant and no extra latency the real loop L = G_zoh C F is what the design has
// always called its discrete loop: the two independent margin codes agree on it.
TEST(RealLoop, MarginsAgreeWithTheDesignsGridMargins) {
  const HInfinityDesign& d = thesis_design();
  EXPECT_NEAR(d.real_loop.margins.gain_margin_db, d.discrete_margins.gain_margin_db, 0.02);
  EXPECT_NEAR(d.real_loop.margins.phase_margin_deg, d.discrete_margins.phase_margin_deg, 0.05);
  EXPECT_NEAR(d.real_loop.margins.gain_crossover_hz, d.discrete_margins.gain_crossover_hz, 0.05);
  EXPECT_NEAR(d.real_loop.margins.peak_sensitivity, d.discrete_margins.peak_sensitivity, 0.01 * d.discrete_margins.peak_sensitivity);
}

// Gain margin, frequency domain, against the time domain: the controller scaled by the margin
// puts a closed-loop pole on the unit circle (1 % either side: inside, outside).
TEST(RealLoop, GainMarginIsWhereTheClosedLoopPolesLeaveTheUnitCircle) {
  const HInfinityDesign& d = thesis_design();
  const double k = std::pow(10.0, d.real_loop.margins.gain_margin_db / 20);
  EXPECT_LT(spectral_radius_with(d, 0.99 * k, 0), 1.0);
  EXPECT_GT(spectral_radius_with(d, 1.01 * k, 0), 1.0);
}

// Delay margin against whole ticks of latency: stable with floor(margin / T) ticks, unstable
// with one more (the thesis's margin is 3.6 ticks, away from a whole number).
TEST(RealLoop, DelayMarginIsWhereAddedTicksOfLatencyDestabilise) {
  const HInfinityDesign& d = thesis_design();
  const double ticks = d.real_loop.margins.delay_margin_s * 1024;
  ASSERT_GT(ticks - std::floor(ticks), 0.1);
  ASSERT_LT(ticks - std::floor(ticks), 0.9);
  const RealLoop below = assess_real_loop(d.plant, d.image, static_cast<int>(std::floor(ticks)));
  const RealLoop above = assess_real_loop(d.plant, d.image, static_cast<int>(std::ceil(ticks)));
  EXPECT_TRUE(below.stable());
  EXPECT_FALSE(above.stable());
  // and Nyquist counts the same poles as the eigenvalues, both ways
  EXPECT_EQ(below.unstable_poles_nyquist, below.unstable_poles);
  EXPECT_EQ(above.unstable_poles_nyquist, above.unstable_poles);
  EXPECT_GT(above.unstable_poles, 0);
}

// The shaped plant looks fine and the loop that runs is unstable: the thesis's knobs on its plant
// with a lightly damped 67 Hz mode (damping 0.004). W inverts the mode in continuous time; the
// tick runs the ZOH plant against the Tustin controller, the two do not cancel exactly, and the
// mode leaves the unit circle. Refused, with the real loop's figures printed.
TEST(RealLoop, ShapedPlantFineButRealLoopUnstableIsRefused) {
  const HInfinityDesign d = design_h_infinity(thesis_with_mode(67, 0.004));
  EXPECT_GT(d.continuous_margins.gain_margin_db, 4.0);  // the synthesis's loop Gs K
  EXPECT_GT(d.continuous_margins.phase_margin_deg, 35.0);
  EXPECT_FALSE(d.real_loop.stable());
  EXPECT_GT(d.real_loop.spectral_radius, 1.0);
  EXPECT_EQ(d.real_loop.unstable_poles_nyquist, d.real_loop.unstable_poles);  // frequency domain agrees
  EXPECT_NEAR(d.real_loop.lightest_mode.frequency_hz, 67, 2.0);
  EXPECT_LT(d.real_loop.lightest_mode.damping_ratio, 0);
  const std::string path = write_design("mode-67hz", thesis_with_mode(67, 0.004));
  const std::string image = path + ".rthsc";
  std::filesystem::remove(image);
  std::filesystem::remove(path + ".report.json");
  std::string printed;
  EXPECT_EQ(run_design({path, "--image", image, "--report", path + ".report.json"}, &printed), 3);
  EXPECT_FALSE(std::filesystem::exists(image));
  EXPECT_FALSE(std::filesystem::exists(path + ".report.json"));
  EXPECT_NE(printed.find("the real loop is UNSTABLE"), std::string::npos) << printed;
  EXPECT_NE(printed.find("spectral radius 1.00"), std::string::npos) << printed;
  EXPECT_NE(printed.find("refused, no image written"), std::string::npos) << printed;
  // --force writes it anyway.
  EXPECT_EQ(run_design({path, "--image", image, "--report", path + ".report.json", "--force"}, &printed), 0) << printed;
  EXPECT_TRUE(std::filesystem::exists(image));
}

// A lightly damped plant mode (400 Hz, damping 0.004) that W cancels: the loop is stable and
// its margins are those of the thesis design, but the mode stays in the closed loop with its own
// damping (W's zeros sit on the plant's poles). Refused with the mode printed; a floor the file
// lowers accepts it. (The file's gain-margin minimum is set to 3.5 dB so that the damping floor
// is the only requirement this plant misses: its gain margin is 3.96 dB.)
TEST(RealLoop, CancelledLightlyDampedPlantModeIsRefusedWithTheModePrinted) {
  HInfinityDesignParameters p = thesis_with_mode(400, 0.004);
  p.requirements.minimum_gain_margin_db = 3.5;
  const HInfinityDesign d = design_h_infinity(p);
  EXPECT_TRUE(d.real_loop.stable());
  EXPECT_EQ(d.real_loop.unstable_poles_nyquist, 0);
  EXPECT_GT(d.real_loop.margins.gain_margin_db, 3.5);  // the loop transfer function looks fine
  EXPECT_GT(d.real_loop.margins.phase_margin_deg, 35.0);
  EXPECT_NEAR(d.real_loop.lightest_mode.frequency_hz, 400, 1.0);
  EXPECT_NEAR(d.real_loop.lightest_mode.damping_ratio, 0.004, 0.001);  // the plant's own damping
  ASSERT_EQ(d.violations.size(), 1u);
  const nlohmann::json lowered_gain = {{"real_loop", {{"minimum_gain_margin_db", 3.5}}}};
  const std::string path = write_design("mode-400hz", thesis_with_mode(400, 0.004), lowered_gain);
  const std::string image = path + ".rthsc";
  std::filesystem::remove(image);
  std::string printed;
  EXPECT_EQ(run_design({path, "--image", image, "--report", path + ".report.json"}, &printed), 3);
  EXPECT_FALSE(std::filesystem::exists(image));
  EXPECT_NE(printed.find("closed-loop mode at 400."), std::string::npos) << printed;
  EXPECT_NE(printed.find("cancelled by the precompensator"), std::string::npos) << printed;
  EXPECT_NE(printed.find("refused, no image written"), std::string::npos) << printed;
  const std::string lowered = write_design("mode-400hz-floor", thesis_with_mode(400, 0.004),
                                           {{"real_loop", {{"minimum_gain_margin_db", 3.5}, {"minimum_closed_loop_damping", 0.002}}}});
  EXPECT_EQ(run_design({lowered, "--image", image, "--report", path + ".report.json"}, &printed), 0) << printed;
  EXPECT_TRUE(std::filesystem::exists(image));
}

// Bad requirements name their field.
TEST(RealLoop, BadRequirementsNameTheirField) {
  const auto refused = [](const nlohmann::json& loop, const std::string& field) {
    const std::string path = write_design("bad-requirements", read_design_file(kThesisDesign), {{"real_loop", loop}});
    try {
      design_h_infinity_from_file(path);
      ADD_FAILURE() << loop.dump() << ": accepted";
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  };
  refused({{"minimum_gain_margin_db", -1}}, "/real_loop/minimum_gain_margin_db");
  refused({{"minimum_phase_margin_deg", "NaN"}}, "/real_loop/minimum_phase_margin_deg");
  refused({{"minimum_closed_loop_damping", 1.5}}, "/real_loop/minimum_closed_loop_damping");
  refused({{"io_latency_ticks", -2}}, "/real_loop/io_latency_ticks");
  refused({{"io_latency", 1}}, "io_latency");
}

}  // namespace
}  // namespace rths::host
