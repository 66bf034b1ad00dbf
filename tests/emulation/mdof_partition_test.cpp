// MDOF partitions from test files: the reader against hand-checked matrices, bad input refused
// with the field named before anything runs, the independent reference solution checked
// against a second independent integration, a one-storey partition against the 1-DOF recipe,
// and the example 3-storey SI frame run in host emulation against its reference.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>

#include "host-tools/config/config_error.hpp"
#include "host-tools/config/test_file.hpp"
#include "host-tools/run/mdof_reference_solution.hpp"
#include "host-tools/run/reference_solution.hpp"
#include "host-tools/run/rths_test_run.hpp"

namespace {

using rths::host::ConfigError;

const std::string kExample = std::string(RTHS_SOURCE_DIR) + "/examples/tests/frame-3storey-si-4096.json";

nlohmann::json read(const std::string& path) {
  std::ifstream stream(path);
  return nlohmann::json::parse(stream);
}

// The example with its rig inlined and an absolute record path (so a test can edit both).
nlohmann::json example() {
  nlohmann::json test = read(kExample);
  test["rig"] = read(std::string(RTHS_SOURCE_DIR) + "/examples/rigs/csi-frame-4096.json");
  test["ground_motion"]["file"] = std::string(RTHS_GROUND_MOTION_DIR) + "/I-ELC180.AT2";
  test["controller"] = {{"strategy", "inner_loop_only"}};
  return test;
}

rths::host::TestSetup parse(const nlohmann::json& test) {
  return rths::host::parse_test(test, std::string(RTHS_SOURCE_DIR) + "/examples/tests/in-memory.json");
}

std::string refused_field(const nlohmann::json& test) {
  try {
    parse(test);
  } catch (const ConfigError& error) {
    return error.field() + " | " + error.what();
  }
  return "accepted";
}

TEST(MdofPartition, StoreysAssembleTheShearBuilding) {
  const rths::host::TestSetup setup = parse(example());
  ASSERT_TRUE(setup.mdof.has_value());
  const rths::host::MdofPartition& p = *setup.mdof;
  EXPECT_EQ(p.dofs, 3);
  EXPECT_EQ(setup.structure.dofs, 3);
  EXPECT_EQ(setup.structure.time_step, 1.0 / 4096);
  // Numerical stiffness: storey 1 is the specimen (0 here), storeys 2 and 3 numerical.
  const double k2 = 1.2e6, k3 = 0.9e6;
  EXPECT_EQ(setup.structure.stiffness[0][0], k2);
  EXPECT_EQ(setup.structure.stiffness[0][1], -k2);
  EXPECT_EQ(setup.structure.stiffness[1][1], k2 + k3);
  EXPECT_EQ(setup.structure.stiffness[2][2], k3);
  // The whole structure adds the specimen at the actuated DOF, and its modes satisfy
  // det(K - w^2 M) = 0.
  EXPECT_EQ(p.stiffness(0, 0), 1.5e6 + k2);  // the specimen column and storey 2
  EXPECT_EQ(p.mass(0, 0), 2050.0);
  for (double hz : p.mode_frequencies_hz) {
    const double w2 = std::pow(2 * M_PI * hz, 2);
    const Eigen::MatrixXd pencil = p.stiffness - w2 * p.mass;
    EXPECT_LT(std::abs(pencil.determinant()) / std::abs(p.stiffness.determinant()), 1e-8) << hz;
  }
  // Rayleigh: 2 % at modes 1 and 2 of the whole structure.
  const Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> modes(p.stiffness, p.mass);
  for (int i = 0; i < 2; ++i) {
    const Eigen::VectorXd phi = modes.eigenvectors().col(i);
    const double w = std::sqrt(modes.eigenvalues()(i));
    EXPECT_NEAR(phi.dot(p.damping * phi) / (2 * w * phi.dot(p.mass * phi)), 0.02, 1e-9);
  }
  // The numerical part's damping is the whole structure's less the specimen's own.
  EXPECT_NEAR(setup.structure.damping[0][0], p.damping(0, 0) - 3000.0, 1e-9 * p.damping(0, 0));
  // p = -earthquake_mass * xg'': the whole structure's mass times the influence vector.
  EXPECT_EQ(setup.structure.earthquake_mass[0], 2050.0);
  EXPECT_EQ(setup.structure.earthquake_mass[2], 1500.0);
  EXPECT_EQ(setup.structure.actuator_dof[0], 0);
  EXPECT_EQ(setup.structure.physical_stiffness_estimate[0], 1.5e6);
}

// Each bad input is refused by the reader, naming the field (a JSON pointer), before anything is run.
TEST(MdofPartition, BadInputIsRefusedWithTheFieldNamed) {
  struct Case {
    const char* what;
    std::function<void(nlohmann::json&)> change;
    const char* field;
  };
  const auto matrices = [](nlohmann::json& t, nlohmann::json mass) {
    t["structure"].erase("storeys");
    t["structure"].erase("rayleigh");
    t["structure"]["mass"] = mass;
    t["structure"]["stiffness"] = {{2e6, -1e6}, {-1e6, 1e6}};
    t["structure"]["influence"] = {1, 1};
  };
  const std::vector<Case> cases = {
      {"rate below 512 Hz", [](nlohmann::json& t) { t["rig"]["sample_rate_hz"] = 256; }, "/rig/sample_rate_hz"},
      {"rate above 8192 Hz", [](nlohmann::json& t) { t["rig"]["sample_rate_hz"] = 10000; }, "/rig/sample_rate_hz"},
      {"non-square mass", [&](nlohmann::json& t) { matrices(t, {{1000, 0}, {0, 1000}, {0, 0}}); }, "/structure/mass"},
      {"non-symmetric mass", [&](nlohmann::json& t) { matrices(t, {{1000, 10}, {20, 1000}}); }, "/structure/mass/0/1"},
      {"mass not positive definite", [&](nlohmann::json& t) { matrices(t, {{1000, 2000}, {2000, 1000}}); }, "/structure/mass"},
      {"time step against the rate", [](nlohmann::json& t) { t["structure"]["time_step"] = 1.0 / 1024; }, "/structure/time_step"},
      {"influence vector length", [](nlohmann::json& t) { t["structure"]["influence"] = {1, 1}; }, "/structure/influence"},
      {"actuated DOF outside", [](nlohmann::json& t) { t["structure"]["actuated_dof"] = 3; }, "/structure/actuated_dof"},
      {"more DOFs than the firmware holds",
       [](nlohmann::json& t) {
         t["structure"]["storeys"] = nlohmann::json::array();
         for (int i = 0; i < 11; ++i) t["structure"]["storeys"].push_back({{"mass", 1000}, {"stiffness", 1e6}});
         t["structure"]["influence"] = std::vector<double>(11, 1.0);
       },
       "/structure/storeys"},
      {"unknown spring law",
       [](nlohmann::json& t) { t["structure"]["storeys"][1]["spring"] = {{"law", "elastoplastic"}}; },
       "/structure/storeys/1/spring/law"},
  };
  for (const Case& c : cases) {
    nlohmann::json test = example();
    c.change(test);
    const std::string refusal = refused_field(test);
    EXPECT_EQ(refusal.substr(0, refusal.find(" | ")), c.field) << c.what << ": " << refusal;
  }
}

// The reference's two integrations agree: the matrix exponential (linear path) and the
// sub-stepped Runge-Kutta (the path for hysteretic springs), on a structure whose bilinear
// springs never yield.
TEST(MdofReference, ExactAndRungeKuttaIntegrationsAgree) {
  nlohmann::json test = example();
  rths::host::TestSetup linear = parse(test);
  test["structure"]["storeys"][1]["stiffness"] = 0.0;
  test["structure"]["storeys"][1]["spring"] = {
      {"law", "bilinear"}, {"stiffness", 1.2e6}, {"post_yield_stiffness", 1.2e5}, {"yield_deformation", 1.0}};
  rths::host::TestSetup springs = parse(test);
  ASSERT_FALSE(linear.mdof->nonlinear());
  ASSERT_TRUE(springs.mdof->nonlinear());
  const std::size_t ticks = 4 * 4096;
  const std::vector<double> exact = rths::host::reference_displacement(*linear.mdof, linear.ground_acceleration, 1.0 / 4096, ticks);
  const std::vector<double> stepped =
      rths::host::reference_displacement(*springs.mdof, springs.ground_acceleration, 1.0 / 4096, ticks);
  double peak = 0, worst = 0;
  for (std::size_t k = 0; k < ticks; ++k) {
    peak = std::max(peak, std::abs(exact[k]));
    worst = std::max(worst, std::abs(exact[k] - stepped[k]));
  }
  EXPECT_GT(peak, 1e-4);
  EXPECT_LT(worst, 1e-6 * peak) << "peak " << peak;
}

// One storey through the MDOF reader is the thesis's 1-DOF partition: the same firmware
// structure (to the last bits of the damping subtraction) and the same reference.
TEST(MdofPartition, OneStoreyIsTheOneDofRecipe) {
  nlohmann::json thesis = read(std::string(RTHS_SOURCE_DIR) + "/examples/tests/thesis-linear-inverse-5hz.json");
  thesis["rig"] = read(std::string(RTHS_SOURCE_DIR) + "/examples/rigs/thesis-rig.json");
  thesis["ground_motion"]["file"] = std::string(RTHS_GROUND_MOTION_DIR) + "/I-ELC180.AT2";
  const rths::host::TestSetup one = parse(thesis);
  const rths::host::PartitionedStructure& s = one.partition;
  nlohmann::json mdof = thesis;
  mdof["structure"] = {{"recipe", "mdof"},
                       {"mass", {{s.numerical_mass}}},
                       {"damping", {{s.numerical_damping}}},
                       {"stiffness", {{s.numerical_stiffness}}},
                       {"specimen", {{"mass", s.physical_mass}, {"damping", s.physical_damping}, {"stiffness", s.physical_stiffness}}}};
  const rths::host::TestSetup many = parse(mdof);
  EXPECT_EQ(many.structure.mass[0][0], one.structure.mass[0][0]);
  EXPECT_EQ(many.structure.stiffness[0][0], one.structure.stiffness[0][0]);
  EXPECT_NEAR(many.structure.damping[0][0], one.structure.damping[0][0], 1e-12);
  EXPECT_EQ(many.structure.earthquake_mass[0], one.structure.earthquake_mass[0]);
  EXPECT_NEAR(many.partition.reference_frequency_hz, 5.0, 1e-9);
  const std::vector<double> a = rths::host::reference_of(one), b = rths::host::reference_of(many);
  double worst = 0, peak = 0;
  for (std::size_t k = 0; k < a.size(); ++k) {
    worst = std::max(worst, std::abs(a[k] - b[k]));
    peak = std::max(peak, std::abs(a[k]));
  }
  EXPECT_LT(worst, 1e-9 * peak);
}

// The example runs in host emulation (CSI actuator, 4096 Hz, its H-infinity design): stable,
// not tripped, and close to the whole structure's reference.
TEST(MdofPartition, ExampleFrameRunsCloseToItsReference) {
  const rths::host::TestSetup setup = rths::host::read_test_file(kExample);
  const rths::host::TestOutcome outcome = rths::host::run_test(setup, {});
  EXPECT_TRUE(outcome.verdict.stable) << outcome.verdict.reason;
  EXPECT_EQ(outcome.emulation.summary.final_safety_state, rths::SafetyState::running);
  EXPECT_EQ(outcome.emulation.ticks_run, setup.ticks);
  EXPECT_GT(outcome.metrics.reference_peak, 1e-3);  // m: the test is not a trivial one
  EXPECT_LT(outcome.metrics.normalised_rms_rths_error, 0.15);  // measured 0.094
  std::printf("example frame: reference peak %.4g m, RTHS peak %.4g m, normalised RMS RTHS error %.4f, RMS tracking error %.3g m\n",
              outcome.metrics.reference_peak, outcome.metrics.rths_peak, outcome.metrics.normalised_rms_rths_error,
              outcome.metrics.rms_tracking_error);
}

}  // namespace

// The dashboard draws every storey from the numerical substructure's state after each tick
// (keep_storey_history). Checked against the independent reference of each storey (the whole
// structure integrated exactly, no partition), and the actuated storey against the tick records.
TEST(MdofPartition, EveryStoreysDisplacementFollowsItsOwnReference) {
  rths::host::TestSetup setup = rths::host::read_test_file(kExample);
  setup.ticks = 6 * setup.rate_hz();  // into the strong motion of El Centro
  rths::host::TestRunOptions options;
  options.keep_storey_history = true;
  rths::host::SteppableTestRun run(setup, options);
  run.step(setup.ticks);
  ASSERT_EQ(run.ticks_run(), setup.ticks);
  ASSERT_EQ(run.storeys(), 3);
  const int actuated = setup.structure.actuator_dof[0];
  for (std::size_t k = 0; k < setup.ticks; ++k)
    ASSERT_EQ(run.storey_displacement(k, actuated), float(run.rths_displacement(k))) << "tick " << k;
  std::vector<double> peak(3, 0.0);
  for (int storey = 0; storey < 3; ++storey) {
    const std::vector<double> reference = rths::host::reference_displacement(
        *setup.mdof, setup.ground_acceleration, 1.0 / setup.rate_hz(), setup.ticks, storey);
    double squares = 0;
    for (std::size_t k = 0; k < setup.ticks; ++k) {
      const double error = run.storey_displacement(k, storey) - reference[k];
      squares += error * error;
      peak[storey] = std::max(peak[storey], std::fabs(reference[k]));
    }
    const double nrms = std::sqrt(squares / double(setup.ticks)) / peak[storey];
    // The actuated storey's figure over the whole 15 s is 0.094 (ExampleFrameRunsCloseToItsReference).
    EXPECT_LT(nrms, 0.15) << "storey " << storey + 1 << ": NRMS error against its reference " << nrms;
    EXPECT_GT(peak[storey], 1e-3) << "storey " << storey + 1;
  }
  // A shear frame's first mode: the floors above move more than the first.
  EXPECT_GT(peak[2], peak[1]);
  EXPECT_GT(peak[1], peak[0]);
}
