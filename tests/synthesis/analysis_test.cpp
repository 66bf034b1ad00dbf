// The RTHS analysis: delay bounds, the loop model's structure, and the thesis's qualitative
// results (PID alone unstable at 1 Hz; inverse compensation near 8-10 Hz; H-infinity >= 25 Hz).
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>

#include "host-tools/config/config_error.hpp"

#include "host-tools/analysis/analysis_command.hpp"
#include "host-tools/analysis/rths_analysis.hpp"
#include "host-tools/design/linear_inverse_compensation.hpp"

namespace rths::host {
namespace {

const std::string kThesisAnalysis = std::string(RTHS_SOURCE_DIR) + "/examples/designs/thesis-analysis.json";

TEST(DelayBound, ExactAndLinearisedAgreeWhereTheLinearisationHolds) {
  for (double hz : {1.0, 2.0, 5.0, 10.0}) {
    const PartitionedStructure s = thesis_table1(hz);
    EXPECT_NEAR(exact_delay_bound(s) / linearised_delay_bound(s), 1.0, 0.01) << hz;
  }
}

TEST(DelayBound, ExactBoundPutsARootOnTheImaginaryAxis) {
  const PartitionedStructure s = thesis_table1(8.0);
  const double dt = exact_delay_bound(s);
  // Characteristic function N(s) + P(s) e^(-s dt) has a zero at some s = jW: scan for it.
  double smallest = INFINITY;
  for (double w = 1; w < 2000; w += 0.001 * w) {
    const std::complex<double> sj(0, w);
    const auto n = s.numerical_mass * sj * sj + s.numerical_damping * sj + s.numerical_stiffness;
    const auto p = (s.physical_mass * sj * sj + s.physical_damping * sj + s.physical_stiffness) * std::exp(-sj * dt);
    smallest = std::min(smallest, std::abs(n + p) / std::abs(p));
  }
  EXPECT_LT(smallest, 2e-3);
}

TEST(LoopModel, PerfectTrackingGivesTheChenRiclesIntegrationOfTheWholeStructure) {
  // A plant with G = 1 at every tick is not realisable; instead check the RTHS loop with the
  // physical part moved into the numerical part (Me = Ce = Ke = 0): the loop then reduces to the
  // integrator alone, whose free response has the structure's own frequency.
  PartitionedStructure s = thesis_table1(5.0);
  s.numerical_mass += s.physical_mass;
  s.numerical_damping += s.physical_damping;
  s.numerical_stiffness += s.physical_stiffness;
  s.physical_mass = s.physical_damping = s.physical_stiffness = 0;
  StateSpace plant = realise({4.529e9}, {1, 577, 2.68e5, 6.28e7, 4.93e9});
  const StateSpace loop = discrete_rths_loop(s, plant, make_inner_loop_only_image(1024), 1.0 / 1024, 0);
  double closest = INFINITY;
  for (const Mode& m : modes_of_discrete(poles(loop), 1.0 / 1024)) closest = std::min(closest, std::abs(m.frequency_hz - 5.0));
  EXPECT_LT(closest, 0.01);
  EXPECT_LT(spectral_radius(loop.a), 1.0);
}

TEST(ThesisAnalysis, ReproducesTheThesisOrderingOfStrategies) {
  AnalysisSetup setup = read_analysis_file(kThesisAnalysis);
  setup.plots = false;
  const std::vector<StrategySweep> sweeps = run_analysis(setup);
  ASSERT_EQ(sweeps.size(), 5u);
  EXPECT_EQ(sweeps[0].name, "inner_loop_only");
  EXPECT_TRUE(sweeps[0].discrete_limit.unstable_at_first);  // PID alone: unstable at 1 Hz
  EXPECT_EQ(sweeps[1].name, "linear_inverse");
  EXPECT_GT(sweeps[1].discrete_limit.refined_hz, 7.0);  // thesis: about 8-9 Hz
  EXPECT_LT(sweeps[1].discrete_limit.refined_hz, 11.0);
  EXPECT_EQ(sweeps[2].name, "model_based_feedforward");
  EXPECT_GT(sweeps[2].discrete_limit.refined_hz, 7.0);  // thesis: about 8-9 Hz
  EXPECT_LT(sweeps[2].discrete_limit.refined_hz, 15.0);
  EXPECT_EQ(sweeps[4].name, "h_infinity");
  EXPECT_GE(sweeps[4].discrete_limit.refined_hz, 25.0);  // thesis: 25 Hz
  EXPECT_GE(sweeps[4].continuous_limit.refined_hz, 25.0);
}

}  // namespace
}  // namespace rths::host

namespace rths::host {
namespace {

TEST(BadAnalysis, EachProblemNamesItsField) {
  std::ifstream stream(kThesisAnalysis);
  const nlohmann::json thesis = nlohmann::json::parse(stream);
  const auto expect_refused = [&](const std::string& name, nlohmann::json j, const std::string& field) {
    // Written beside the example so that the relative design path still resolves.
    const std::string path = std::string(RTHS_SOURCE_DIR) + "/examples/designs/.rths-synthesis-test-" + name + ".json";
    std::ofstream(path) << j.dump();
    try {
      read_analysis_file(path);
      ADD_FAILURE() << name << ": accepted";
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << name << ": " << e.what();
    }
    std::remove(path.c_str());
  };
  nlohmann::json j = thesis;
  j["plant"]["denominator"] = {1, -2, 3, 4, 5};
  expect_refused("unstable-plant", j, "/plant/denominator");
  j = thesis;
  j["plant"]["numerator"] = {1, 2, 3};
  expect_refused("relative-degree", j, "/plant/numerator");
  j = thesis;
  j["strategies"][1]["strategy"] = "smith_predictor";
  expect_refused("strategy", j, "/strategies/1/strategy");
  j = thesis;
  j["strategies"][2]["low_pass_hz"] = 700;
  expect_refused("low-pass", j, "/strategies/2/low_pass_hz");
  j = thesis;
  j["structure"]["sweep_hz"]["to"] = 60;  // Mn = K/w^2 - Me < 0 there
  expect_refused("sweep", j, "/structure/sweep_hz/to");
  j = thesis;
  j["io_latency_ticks"] = -1;
  expect_refused("latency", j, "/io_latency_ticks");
}

}  // namespace
}  // namespace rths::host
