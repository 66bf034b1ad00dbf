#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>

#include "host-tools/analysis/analysis_command.hpp"
#include "host-tools/analysis/analysis_file.hpp"
#include "host-tools/analysis/rig_plant.hpp"
#include "host-tools/config/config_error.hpp"
#include "host-tools/design/real_loop.hpp"
#include "tests/accuracy/accuracy_setup.hpp"
#include "tests/hydraulics/linearised_servo_hydraulic.hpp"

// `rths analyze` on the rig's own actuator ("plant": {"rig": ...}, rig_plant.hpp): the physical
// model linearised, so a design made on the identified G(s) is checked on the plant the
// emulation runs. Checked three ways: the polynomials against the hand-derived complex response
// (tests/hydraulics/linearised_servo_hydraulic.hpp, which the hydraulics tests check against
// the simulation), the analysed stability limit against where the nonlinear emulation diverges,
// and bad plants refused by name.
namespace physical_plant_analysis_test {

using namespace rths::host;
using rths::accuracy::physical_setup;
using rths::accuracy::source;

std::complex<double> polynomial_response(const PlantPolynomials& plant, double hz) {
  const std::complex<double> s(0, 2 * M_PI * hz);
  return evaluate(plant.numerator, s) / evaluate(plant.denominator, s);
}

TEST(PhysicalPlantAnalysis, LinearisedPolynomialsAreTheHandDerivedResponse) {
  const rths::SpecimenProperties specimen{8.55e-2, 5.47, 8.6e3};
  struct Gains {
    double p, i, d;
    int order;
  };
  for (const Gains g : {Gains{2.5, 0, 0, 5}, Gains{3.0, 0, 0, 5}, Gains{3.5, 0, 0, 5}, Gains{3.0, 4.0, 0, 6},
                        Gains{3.0, 0, 0.002, 6}, Gains{3.0, 4.0, 0.002, 6}}) {
    rths::ServoHydraulicParameters parameters = rths::thesis_servo_hydraulic_parameters();
    parameters.proportional_gain = g.p;
    parameters.integral_gain = g.i;
    parameters.derivative_gain = g.d;
    const PlantPolynomials plant = linearised_servo_hydraulic(parameters, specimen);
    EXPECT_EQ(degree(plant.denominator), g.order) << "P " << g.p << " I " << g.i << " D " << g.d;
    EXPECT_EQ(plant.denominator[0], 1.0);
    double worst = 0;
    for (double hz = 0.5; hz <= 400; hz *= 1.05) {
      const std::complex<double> hand = rths::test::linearised_servo_hydraulic(parameters, specimen, hz);
      worst = std::max(worst, std::abs(polynomial_response(plant, hz) / hand - 1.0));
    }
    EXPECT_LT(worst, 1e-9) << "P " << g.p << " I " << g.i << " D " << g.d;
  }
}

// An analysis file on the physical rig with the SC6000 P gain set, the thesis's feedback alone.
std::string analysis_file(const nlohmann::json& plant, const std::string& name, const std::string& design) {
  nlohmann::json analysis = {
      {"name", design + " on " + plant.dump()},
      {"plant", plant},
      {"structure", {{"recipe", "thesis_table1"}, {"physical_damping", 5.47}, {"sweep_hz", {{"from", 20}, {"to", 35}, {"points", 16}}}}},
      {"strategies", {{{"name", "h_infinity"}, {"strategy", "h_infinity"}, {"design", source("examples/designs/" + design)}}}}};
  const std::string path = ::testing::TempDir() + "/" + name;
  std::ofstream(path) << analysis.dump(1);
  return path;
}

std::string physical_analysis_file(double proportional_gain, const std::string& name,
                                   const std::string& design = "thesis-hinf.json") {
  return analysis_file({{"rig", source("examples/rigs/thesis-rig-physical.json")}, {"proportional_gain", proportional_gain}},
                       name, design);
}

// The linear analysis on the linearised physical model against the nonlinear emulation of the
// same rig (orifice law, chamber pressures, 16 substeps a tick; noise off, the test matrix's
// scaling, the rig's default rate limit), which shares no code with it. Measured: analysed
// 28.80 Hz at P 3.0 (a loop mode at 147.7 Hz leaves the unit circle), 27.66 Hz at P 3.5; the
// emulation is stable at 28.5 / 27.5 Hz and diverges at 29.0 / 28.0 Hz. The design kept robust
// on the physical model (thesis-hinf-robust.json): 32.80 Hz analysed (158.2 Hz), the emulation
// stable at 32.5 Hz and diverging at 33 Hz.
TEST(PhysicalPlantAnalysis, TheAnalysedLimitIsWhereTheEmulationDiverges) {
  struct Case {
    const char* design;
    double gain, stable_hz, unstable_hz;
  };
  for (const Case c : {Case{"thesis-hinf.json", 3.0, 28.5, 29.0}, Case{"thesis-hinf.json", 3.5, 27.5, 28.0},
                       Case{"thesis-hinf-robust.json", 3.0, 32.5, 33.0}}) {
    AnalysisSetup setup = read_analysis_file(physical_analysis_file(c.gain, "physical-limit.json", c.design));
    setup.plots = false;
    const std::vector<StrategySweep> sweeps = run_analysis(setup);
    ASSERT_EQ(sweeps.size(), 1u);
    const StrategySweep& feedback = sweeps[0];
    ASSERT_FALSE(feedback.discrete_limit.stable_everywhere);
    std::printf("%s, P gain %.1f: analysed limit %.2f Hz (pole leaving at %.1f Hz)\n", c.design, c.gain,
                feedback.discrete_limit.refined_hz, feedback.escaping_pole_hz);
    EXPECT_GT(feedback.discrete_limit.refined_hz, c.stable_hz) << c.design << ", P " << c.gain;
    EXPECT_LT(feedback.discrete_limit.refined_hz, c.unstable_hz) << c.design << ", P " << c.gain;
    EXPECT_GT(feedback.escaping_pole_hz, 100.0) << "a fast loop mode, not the structure's";
    const TestOutcome stable = run_test(physical_setup(c.design, c.stable_hz, c.gain));
    const TestOutcome unstable = run_test(physical_setup(c.design, c.unstable_hz, c.gain));
    EXPECT_TRUE(stable.verdict.stable) << c.design << ", P " << c.gain << ", " << c.stable_hz << " Hz: " << stable.verdict.reason;
    EXPECT_FALSE(unstable.verdict.stable) << c.design << ", P " << c.gain << ", " << c.unstable_hz << " Hz";
  }
}

// What the analysis shows that the identified plant hid: the thesis design keeps its 4 dB gain
// margin on G(s) (4.35 dB) but not on the physical model at the rig's own P 3.0 (2.94 dB at
// 84 Hz, where the model's valve and oil column give up to 20 degrees more phase than G).
TEST(PhysicalPlantAnalysis, TheThesisDesignsGainMarginOnThePhysicalModelIsBelowItsRequirement) {
  const AnalysisSetup setup = read_analysis_file(physical_analysis_file(3.0, "physical-margin.json"));
  const rths::CoefficientImage& image = setup.strategies[0].model.image;
  const RealLoop physical = assess_real_loop(setup.plant, image, 0);
  const AnalysisSetup identified =
      read_analysis_file(analysis_file({{"rig", source("examples/rigs/thesis-rig.json")}}, "identified-margin.json", "thesis-hinf.json"));
  const RealLoop on_g = assess_real_loop(identified.plant, identified.strategies[0].model.image, 0);
  std::printf("gain margin: %.2f dB at %.1f Hz on the physical model, %.2f dB at %.1f Hz on G(s)\n",
              physical.margins.gain_margin_db, physical.margins.phase_crossover_hz, on_g.margins.gain_margin_db,
              on_g.margins.phase_crossover_hz);
  EXPECT_TRUE(physical.stable());
  EXPECT_NEAR(on_g.margins.gain_margin_db, 4.35, 0.02);
  EXPECT_NEAR(physical.margins.gain_margin_db, 2.94, 0.05);
  EXPECT_GT(physical.margins.phase_crossover_hz, 80.0);
  EXPECT_LT(physical.margins.phase_crossover_hz, 90.0);
}

std::string refusal(const nlohmann::json& plant, const std::string& name) {
  const std::string path = analysis_file(plant, name, "thesis-hinf.json");
  try {
    read_analysis_file(path);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "(accepted)";
}

TEST(PhysicalPlantAnalysis, BadRigPlantsAreRefusedByName) {
  const std::string missing = refusal({{"rig", "no-such-rig.json"}}, "rig-missing.json");
  EXPECT_NE(missing.find("/plant/rig"), std::string::npos) << missing;
  EXPECT_NE(missing.find("no-such-rig.json"), std::string::npos) << missing;
  const std::string linear_gain =
      refusal({{"rig", source("examples/rigs/thesis-rig.json")}, {"proportional_gain", 2.5}}, "rig-linear-gain.json");
  EXPECT_NE(linear_gain.find("/plant/proportional_gain"), std::string::npos) << linear_gain;
  EXPECT_NE(linear_gain.find("servo_hydraulic"), std::string::npos) << linear_gain;
  const std::string csi = refusal({{"rig", source("examples/rigs/csi-frame-4096.json")}}, "rig-csi.json");
  EXPECT_NE(csi.find("/plant/rig"), std::string::npos) << csi;
  EXPECT_NE(csi.find("csi"), std::string::npos) << csi;
  const std::string negative_gain = refusal(
      {{"rig", source("examples/rigs/thesis-rig-physical.json")}, {"proportional_gain", -1}}, "rig-negative-gain.json");
  EXPECT_NE(negative_gain.find("/plant/proportional_gain"), std::string::npos) << negative_gain;
  const std::string unknown =
      refusal({{"rig", source("examples/rigs/thesis-rig-physical.json")}, {"numerator", {1}}}, "rig-and-numerator.json");
  EXPECT_NE(unknown.find("numerator"), std::string::npos) << unknown;
  // A transfer-function rig is its own G(s): the same plant as written out.
  const std::string ok = refusal({{"rig", source("examples/rigs/thesis-rig.json")}}, "rig-linear.json");
  EXPECT_EQ(ok, "(accepted)");
}

}  // namespace physical_plant_analysis_test
