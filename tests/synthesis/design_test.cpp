// The H-infinity design on the thesis's data: Riccati residuals, gamma two ways, the NCF bound
// checked independently on a frequency grid, stability, discrete against continuous, the image.
// And bad design files: each names its field, and `rths design` writes nothing.
#include <gtest/gtest.h>

#include "host-tools/command_line/build_identity.hpp"

#include <filesystem>
#include <fstream>

#include "host-tools/config/config_error.hpp"
#include "host-tools/design/design_command.hpp"
#include "host-tools/design/design_file.hpp"
#include "tests/synthesis/thesis_design.hpp"

namespace rths::host {
namespace {

using synthesis_test::kThesisDesign;
using synthesis_test::thesis_design;

TEST(ThesisDesign, RiccatiResidualsAreSmallAndSolutionsStabilise) {
  const HInfinityDesign& d = thesis_design();
  EXPECT_LT(d.ncf.control.relative_residual, 1e-12);  // after Newton refinement
  EXPECT_LT(d.ncf.filter.relative_residual, 1e-12);
  EXPECT_LT(d.ncf.control.closed_loop_max_real, 0);
  EXPECT_LT(d.ncf.filter.closed_loop_max_real, 0);
}

TEST(ThesisDesign, GammaMinAgreesBetweenTheEigenvectorAndSignRoutes) {
  const HInfinityDesign& d = thesis_design();
  EXPECT_GT(d.ncf.gamma_min, 1.0);
  EXPECT_NEAR(d.ncf.gamma_min, d.sign_route_gamma_min, 1e-8 * d.ncf.gamma_min);
  EXPECT_NEAR(d.ncf.gamma, d.parameters.gamma_factor * d.ncf.gamma_min, 1e-12);
}

// The defining property of the central controller: ||[I; K](I - Gs K)^-1 [I, Gs]||_inf <= gamma
// (positive-feedback K), evaluated here directly on a dense grid, not from the formulas.
TEST(ThesisDesign, CentralControllerAchievesTheNcfBound) {
  const HInfinityDesign& d = thesis_design();
  double worst = 0;
  for (double hz : log_grid(0.01, 5000, 3000)) {
    const std::complex<double> s(0, 2 * M_PI * hz);
    const std::complex<double> g = siso_response(d.shaped_plant, s);
    const std::complex<double> k = -siso_response(d.ncf.controller, s);  // positive-feedback sign
    Eigen::Matrix2cd m;
    const std::complex<double> inverse = 1.0 / (1.0 - g * k);
    m << inverse, inverse * g, k * inverse, k * inverse * g;
    worst = std::max(worst, Eigen::JacobiSVD<Eigen::Matrix2cd>(m).singularValues()(0));
  }
  EXPECT_LE(worst, d.ncf.gamma * (1 + 1e-6));
  EXPECT_GE(worst, d.ncf.gamma_min * (1 - 1e-3));  // no controller does better than gamma_min
}

TEST(ThesisDesign, ClosedLoopsAreStableAndTheImageIsValid) {
  const HInfinityDesign& d = thesis_design();
  EXPECT_LT(d.closed_loop_poles_continuous.real().maxCoeff(), 0);
  EXPECT_LT(d.closed_loop_poles_discrete.cwiseAbs().maxCoeff(), 1);
  EXPECT_EQ(check_coefficient_image(d.image, 1024), Status::ok);
  EXPECT_EQ(d.image.controller_order, d.controller_discrete.states());
  EXPECT_LE(d.image.controller_order, kMaxControllerOrder);
  // x_c = C (x_d - F x_m): the two input columns are opposite.
  for (int i = 0; i < d.image.controller_order; ++i) EXPECT_EQ(d.image.b[i][1], -d.image.b[i][0]);
  EXPECT_EQ(d.image.d[1], -d.image.d[0]);
  EXPECT_GT(d.discrete_margins.gain_margin_db, 3.0);
  EXPECT_GT(d.discrete_margins.phase_margin_deg, 30.0);
}

// Tustin pre-warped at the crossover: C(z) follows C(s) within 2 % and 2 degrees below 50 Hz
// (exact at the pre-warp frequency); the tolerance is the frequency warping of the other poles.
TEST(ThesisDesign, DiscreteControllerFollowsTheContinuousOneBelowFiftyHertz) {
  const HInfinityDesign& d = thesis_design();
  for (double hz : log_grid(0.1, 50, 200)) {
    const auto c = siso_response(d.controller_continuous, {0.0, 2 * M_PI * hz});
    const auto z = siso_response(d.controller_discrete, std::polar(1.0, 2 * M_PI * hz / 1024));
    EXPECT_NEAR(std::abs(z / c), 1.0, 0.02) << hz;
    EXPECT_NEAR(std::arg(z / c) * 180 / M_PI, 0.0, 2.0) << hz;
  }
  const double w = d.prewarp_hz;
  const auto c = siso_response(d.controller_continuous, {0.0, 2 * M_PI * w});
  const auto z = siso_response(d.controller_discrete, std::polar(1.0, 2 * M_PI * w / 1024));
  EXPECT_LT(std::abs(z / c - 1.0), 0.02);
}

TEST(ThesisDesign, PrecompensatorShapesThePlantLikeTheTarget) {
  const HInfinityDesign& d = thesis_design();
  // G W = gain * Gd / R: below the roll-off, |G W| / (gain |Gd|) is 1.
  for (double hz : {0.1, 1.0, 5.0, 10.0}) {
    const std::complex<double> s(0, 2 * M_PI * hz);
    const auto ratio = siso_response(d.plant, s) * siso_response(d.precompensator, s) /
                       (d.parameters.shaping_gain * siso_response(d.target, s));
    EXPECT_NEAR(std::abs(ratio), 1.0, 0.01) << hz;
  }
}

TEST(Reduction, BalancedTruncationStaysWithinItsErrorBound) {
  HInfinityDesignParameters p = read_design_file(kThesisDesign);
  p.reduced_order = 6;
  const HInfinityDesign d = design_h_infinity(p);
  ASSERT_FALSE(d.reduction.hankel_singular_values.empty());
  const HInfinityDesign full = thesis_design();
  double worst = 0;
  for (double hz : log_grid(0.01, 2000, 2000)) {
    const std::complex<double> s(0, 2 * M_PI * hz);
    worst = std::max(worst, std::abs(siso_response(full.controller_continuous, s) - siso_response(d.controller_continuous, s)));
  }
  EXPECT_LE(worst, d.reduction.error_bound * (1 + 1e-6));
  EXPECT_EQ(d.controller_continuous.states(), 6);
}

// ---- bad input --------------------------------------------------------------------------

// As `rths` runs it: errors are exceptions that main() reports with exit status 1.
int run_design_command(const std::vector<std::string>& arguments) {
  try {
    return design_command(arguments);
  } catch (const std::exception&) {
    return 1;
  }
}


class BadDesign : public ::testing::Test {
 protected:
  std::string write(const std::string& name, const nlohmann::json& json) {
    const std::string path = (std::filesystem::temp_directory_path() / ("rths-synthesis-" + name + ".json")).string();
    std::ofstream(path) << json.dump();
    return path;
  }
  static nlohmann::json thesis() {
    std::ifstream stream(kThesisDesign);
    return nlohmann::json::parse(stream);
  }
  // The field named in the error, and `rths design` leaves no image behind.
  void expect_refused(const std::string& name, const nlohmann::json& json, const std::string& field) {
    const std::string path = write(name, json);
    try {
      design_h_infinity_from_file(path);
      ADD_FAILURE() << name << ": accepted";
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << name << ": " << e.what();
    }
    const std::string image = path + ".rthsc";
    std::filesystem::remove(image);
    EXPECT_NE(run_design_command({path, "--image", image, "--report", path + ".report.json"}), 0);
    EXPECT_FALSE(std::filesystem::exists(image)) << name;
    EXPECT_FALSE(std::filesystem::exists(path + ".report.json")) << name;
  }
};

TEST_F(BadDesign, EachProblemNamesItsField) {
  auto j = thesis();
  j["plant"]["numerator"] = {1, 2, 3, 4, 5, 6};
  expect_refused("improper", j, "/plant/numerator");
  j = thesis();
  j["plant"]["denominator"] = {1, -1, 4};
  j["plant"]["numerator"] = {4};
  expect_refused("unstable", j, "/plant/denominator");
  j = thesis();
  j["plant"]["numerator"] = {-1, 1e3};  // zero at s = +1000
  expect_refused("non-minimum-phase", j, "/plant/numerator");
  j = thesis();
  j["filter"]["cutoff_hz"] = 512;
  expect_refused("nyquist", j, "/filter/cutoff_hz");
  j = thesis();
  j["filter"]["order"] = 12;
  expect_refused("filter-order", j, "/filter/order");
  j = thesis();
  j["gamma_factor"] = 0.9;
  expect_refused("gamma", j, "/gamma_factor");
  j = thesis();
  j["plant"] = {{"a", {{-1, 0}, {0, -2}}}, {"b", {{1}, {1}, {1}}}, {"c", {{1, 1}}}};
  expect_refused("dimensions", j, "/plant/b");
  j = thesis();
  j["target"]["denominator"] = {1, "x", 3};
  expect_refused("not-a-number", j, "/target/denominator/1");
  j = thesis();
  j["discretisation"]["prewarp_hz"] = 600;
  expect_refused("prewarp", j, "/discretisation/prewarp_hz");
  j = thesis();
  j["precompensator"]["roll_off_poles"] = 1;
  expect_refused("roll-off", j, "/precompensator/roll_off_poles");
  j = thesis();
  j["filtre"] = j["filter"];
  expect_refused("misspelt", j, "/filtre");
}

TEST_F(BadDesign, NanInAFileIsRefused) {
  // JSON has no NaN literal; a NaN reaches us as a huge overflow or a string. 1e999 parses to inf.
  const std::string path = (std::filesystem::temp_directory_path() / "rths-synthesis-nan.json").string();
  std::string text = thesis().dump();
  const std::string needle = "577";
  text.replace(text.find(needle), needle.size(), "1e999");
  std::ofstream(path) << text;
  EXPECT_THROW(design_h_infinity_from_file(path), ConfigError);
}

TEST(DesignCommand, WritesAValidImageAndReport) {
  const auto directory = std::filesystem::temp_directory_path();
  const std::string image = (directory / "rths-synthesis-thesis.rthsc").string();
  const std::string report = (directory / "rths-synthesis-thesis-report.json").string();
  ASSERT_EQ(run_design_command({kThesisDesign, "--image", image, "--report", report}), 0);
  std::ifstream stream(image, std::ios::binary);
  CoefficientImage read{};
  stream.read(reinterpret_cast<char*>(&read), sizeof read);
  EXPECT_EQ(check_coefficient_image(read, 1024), Status::ok);
  // The file is the design's image with the producer stamped in (and so its own CRC).
  EXPECT_EQ(std::memcmp(&read, &thesis_design().image, offsetof(CoefficientImage, rths_version)), 0);
  EXPECT_STREQ(read.rths_commit, rths::host::rths_commit());
  std::ifstream report_stream(report);
  const nlohmann::json r = nlohmann::json::parse(report_stream);
  EXPECT_NEAR(r["ncf"]["gamma_min"].get<double>(), thesis_design().ncf.gamma_min, 1e-12);
}

}  // namespace
}  // namespace rths::host
