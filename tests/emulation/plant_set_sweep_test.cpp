// `rths sweep` over a plant set (issue 13 item 2): the thesis design's set (P 2.5 / 3.0 / 3.5)
// and an inline set with a valve lag, a fractional delay and a specimen stiffness, each case the
// base test's rig with that plant: its actuator the set's transfer function (against the
// design tool's own expansion), its whole ticks of latency and its specimen; bad sweeps refused
// with the field named.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "host-tools/config/config_error.hpp"
#include "host-tools/design/design_file.hpp"
#include "host-tools/design/plant_set.hpp"
#include "host-tools/sweep/sweep_file.hpp"

namespace rths::host {
namespace {

const std::string kExamples = std::string(RTHS_SOURCE_DIR) + "/examples";

std::string write(const std::string& name, const nlohmann::json& j) {
  const std::string path = (std::filesystem::temp_directory_path() / ("rths-plant-sweep-" + name + ".json")).string();
  std::ofstream(path) << j.dump(2);
  return path;
}

TEST(PlantSetSweep, TheDesignsSetGivesOneCasePerPlantWithThatPlantAsTheRigsActuator) {
  const SweepPlan plan = read_sweep_file(kExamples + "/sweeps/plant-set-thesis.json");
  ASSERT_EQ(plan.axes.size(), 1u);
  const HInfinityDesignParameters p = read_design_file(kExamples + "/designs/thesis-hinf.json");
  const std::vector<PlantCase> cases =
      expand_plant_set(read_plant_set(kExamples + "/designs/thesis-hinf.json"), p.plant_numerator, p.plant_denominator, 1.0 / 1024);
  ASSERT_EQ(plan.axes[0].values.size(), cases.size());
  for (std::size_t i = 0; i < cases.size(); ++i) {
    SCOPED_TRACE(cases[i].name);
    EXPECT_EQ(plan.axes[0].descriptions[i], cases[i].name);
    const TestSetup setup = parse_sweep_case(plan, {i});
    const TransferFunction& actuator = setup.rig.emulated.actuator;
    ASSERT_EQ(std::size_t(actuator.denominator_degree + 1), cases[i].denominator.size());
    // As ratios to the leading coefficient (a reader may normalise it).
    for (std::size_t k = 0; k < cases[i].denominator.size(); ++k) {
      const double expected = cases[i].denominator[k] / cases[i].denominator[0];
      EXPECT_NEAR(actuator.denominator[k] / actuator.denominator[0], expected, 1e-12 * std::abs(expected));
    }
    EXPECT_EQ(setup.rig.emulated.sensors.io_latency_ticks, 0);
  }
}

TEST(PlantSetSweep, AnInlineSetPutsLatencyAndSpecimenStiffnessIntoTheRig) {
  const nlohmann::json sweep = {
      {"name", "inline plant set"},
      {"base_test", kExamples + "/tests/thesis-worst-case-5hz.json"},
      {"plant_set", {{"valve_time_constant_s", {{"values", {0.001}}}},
                     {"extra_delay_s", {{"values", {2.5 / 1024}}}},
                     {"specimen_stiffness", {{"values", {9000.0}}}}}},
      {"axes", {{{"name", "w"}, {"path", "structure.frequency_hz"}, {"values", {4.0, 5.0}}}}}};
  const SweepPlan plan = read_sweep_file(write("inline", sweep));
  ASSERT_EQ(plan.axes.size(), 2u);
  EXPECT_EQ(plan.axes[1].path, "rig");  // the plants are the series
  ASSERT_EQ(plan.axes[1].values.size(), 2u);  // nominal and the one grid case
  const TestSetup nominal = parse_sweep_case(plan, {1, 0});
  const TestSetup varied = parse_sweep_case(plan, {0, 1});
  EXPECT_EQ(nominal.rig.emulated.sensors.io_latency_ticks, 0);
  EXPECT_EQ(varied.rig.emulated.sensors.io_latency_ticks, 2);  // 2.5 ticks: 2 whole, the half as Pade
  EXPECT_EQ(varied.rig.emulated.specimen.stiffness, 9000.0);
  EXPECT_EQ(nominal.rig.emulated.specimen.stiffness, kThesisPhysicalStiffness);
  // The valve lag and the Pade pair: three more poles than the nominal plant.
  EXPECT_EQ(varied.rig.emulated.actuator.denominator_degree, nominal.rig.emulated.actuator.denominator_degree + 3);
  EXPECT_EQ(varied.partition.reference_frequency_hz, 4.0);  // the axis inside the test is kept
}

TEST(PlantSetSweep, BadPlantSetSweepsAreRefusedWithTheFieldNamed) {
  const auto refused = [](const std::string& name, const nlohmann::json& sweep, const std::string& field) {
    try {
      read_sweep_file(write(name, sweep));
      ADD_FAILURE() << name << ": accepted";
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << name << ": " << e.what();
    }
  };
  const std::string base = kExamples + "/tests/thesis-worst-case-5hz.json";
  refused("empty-set", {{"base_test", base}, {"plant_set", nlohmann::json::object()}}, "/plant_set/plants");
  refused("zero-draws", {{"base_test", base}, {"plant_set", {{"inner_loop_gain", {{"nominal", 3}, {"min", 2}, {"max", 4}}}, {"draws", 0}}}},
          "/plant_set/draws");
  refused("with-monte-carlo", {{"base_test", base}, {"plant_set", kExamples + "/designs/thesis-hinf.json"},
                               {"monte_carlo", {{"draws", 2}, {"parameters", nlohmann::json::array()}}}}, "monte_carlo");
  refused("design-without-set", {{"base_test", base}, {"plant_set", kExamples + "/designs/csi-frame-hinf-4096.json"}}, "/plant_set");
  refused("not-a-transfer-function", {{"base_test", kExamples + "/tests/frame-3storey-si-4096.json"},
                                      {"plant_set", kExamples + "/designs/thesis-hinf.json"}}, "transfer function");
}

}  // namespace
}  // namespace rths::host
