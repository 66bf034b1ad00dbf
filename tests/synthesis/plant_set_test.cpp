// Robustness over a plant set (issue 13, host-tools/design/plant_set.hpp): the inner-loop gain
// rescaling against its defining formula, the worst case against the cases themselves, the
// thesis's P = 2.5 / 3.0 / 3.5 printed by one design, seeded draws that repeat, and bad sets
// each refused with the field named and nothing written.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "host-tools/config/config_error.hpp"
#include "host-tools/design/design_command.hpp"
#include "host-tools/design/design_file.hpp"
#include "host-tools/analysis/rths_loop_model.hpp"
#include "tests/synthesis/thesis_design.hpp"

namespace rths::host {
namespace {

using synthesis_test::kThesisDesign;
using synthesis_test::thesis_design;

nlohmann::json thesis_json() {
  std::ifstream stream(kThesisDesign);
  return nlohmann::json::parse(stream);
}

std::string write(const std::string& name, const nlohmann::json& j) {
  const std::string path = (std::filesystem::temp_directory_path() / ("rths-plant-set-" + name + ".json")).string();
  std::ofstream(path) << j.dump(2);
  return path;
}

int run_design(const std::vector<std::string>& arguments, std::string& printed) {
  testing::internal::CaptureStdout();
  testing::internal::CaptureStderr();
  int status = 1;
  try {
    status = design_command(arguments);
  } catch (const std::exception& e) {
    std::cerr << e.what() << "\n";
  }
  printed = testing::internal::GetCapturedStdout();
  printed += testing::internal::GetCapturedStderr();
  return status;
}

// G' = r G / (1 - G + r G): the closed P loop at r times the gain, evaluated from G's response
// directly (not from the polynomials the set builds).
TEST(PlantSet, InnerLoopGainRescalesTheClosedInnerLoop) {
  const HInfinityDesignParameters p = read_design_file(kThesisDesign);
  const PlantSetSpecification set = read_plant_set(kThesisDesign);
  const std::vector<PlantCase> cases = expand_plant_set(set, p.plant_numerator, p.plant_denominator, 1.0 / 1024);
  ASSERT_EQ(cases.size(), 4u);  // nominal, then P 2.5, 3, 3.5
  EXPECT_EQ(cases[2].numerator, p.plant_numerator);  // P = nominal: the plant itself
  EXPECT_EQ(cases[2].denominator, p.plant_denominator);
  for (std::size_t i = 1; i < cases.size(); ++i) {
    const double r = set.inner_loop_gain.values[i - 1] / set.inner_loop_gain.nominal;
    for (double hz : {0.0, 1.0, 10.0, 40.0, 100.0}) {
      const std::complex<double> s(0, 2 * M_PI * hz);
      const std::complex<double> g = evaluate(p.plant_numerator, s) / evaluate(p.plant_denominator, s);
      const std::complex<double> expected = r * g / (1.0 - g + r * g);
      const std::complex<double> got = evaluate(cases[i].numerator, s) / evaluate(cases[i].denominator, s);
      EXPECT_LT(std::abs(got - expected), 1e-12 * std::abs(expected)) << cases[i].name << " at " << hz << " Hz";
    }
  }
}

TEST(PlantSet, ThesisInnerLoopGainsWorstCaseIsTheWorstOfTheCases) {
  const Robustness r = assess_robustness(thesis_design(), read_plant_set(kThesisDesign));
  ASSERT_EQ(r.cases.size(), 4u);
  // The nominal case is the design's own real loop.
  EXPECT_EQ(r.cases[0].loop.margins.gain_margin_db, thesis_design().real_loop.margins.gain_margin_db);
  EXPECT_EQ(r.cases[2].loop.margins.gain_margin_db, r.cases[0].loop.margins.gain_margin_db);
  double gm = INFINITY, pm = INFINITY, limit = INFINITY;
  for (const PlantCaseResult& c : r.cases) {
    EXPECT_TRUE(c.loop.stable()) << c.plant.name;
    EXPECT_EQ(c.loop.unstable_poles_nyquist, 0) << c.plant.name;
    gm = std::min(gm, c.loop.margins.gain_margin_db);
    pm = std::min(pm, c.loop.margins.phase_margin_deg);
    limit = std::min(limit, c.limit.refined_hz);
  }
  EXPECT_EQ(r.cases[r.worst_gain_margin].loop.margins.gain_margin_db, gm);
  EXPECT_EQ(r.cases[r.worst_phase_margin].loop.margins.phase_margin_deg, pm);
  EXPECT_EQ(r.cases[r.worst_limit].limit.refined_hz, limit);
  // More inner-loop gain, more loop gain at the outer crossover: the gain margin shrinks with P.
  EXPECT_LT(r.cases[3].loop.margins.gain_margin_db, r.cases[2].loop.margins.gain_margin_db);
  EXPECT_LT(r.cases[2].loop.margins.gain_margin_db, r.cases[1].loop.margins.gain_margin_db);
  // The nominal RTHS limit is the analysis's (docs/synthesis.md: 35.86 Hz), within the bisection.
  EXPECT_NEAR(r.cases[0].limit.refined_hz, 35.86, 0.05);
}

TEST(PlantSet, OneDesignPrintsTheWorstCaseOverTheThesisGains) {
  const auto directory = std::filesystem::temp_directory_path();
  std::string printed;
  ASSERT_EQ(run_design({kThesisDesign, "--image", (directory / "rths-plant-set.rthsc").string(), "--report",
                        (directory / "rths-plant-set-report.json").string()},
                       printed),
            0)
      << printed;
  for (const char* expected : {"P 2.5", "P 3", "P 3.5", "worst case: GM", "RTHS stability limit", "nominal"})
    EXPECT_NE(printed.find(expected), std::string::npos) << expected << "\n" << printed;
  std::ifstream report(directory / "rths-plant-set-report.json");
  const nlohmann::json j = nlohmann::json::parse(report);
  EXPECT_EQ(j["robustness"]["plants"].get<int>(), 4);
  EXPECT_TRUE(j["robustness"]["worst"].contains("rths_stable_to_hz"));
}

TEST(PlantSet, SeededDrawsRepeatAndStayInTheirRanges) {
  nlohmann::json j = thesis_json();
  j["plant_set"] = {{"inner_loop_gain", {{"nominal", 3.0}, {"min", 2.5}, {"max", 3.5}}},
                    {"extra_latency_ticks", {{"min", 0}, {"max", 1}}},
                    {"draws", 25},
                    {"seed", 7}};
  const std::string path = write("draws", j);
  const HInfinityDesignParameters p = read_design_file(path);
  const auto a = expand_plant_set(read_plant_set(path), p.plant_numerator, p.plant_denominator, 1.0 / 1024);
  const auto b = expand_plant_set(read_plant_set(path), p.plant_numerator, p.plant_denominator, 1.0 / 1024);
  ASSERT_EQ(a.size(), 26u);
  bool saw_latency = false, saw_none = false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].numerator, b[i].numerator);
    EXPECT_EQ(a[i].extra_latency_ticks, b[i].extra_latency_ticks);
    EXPECT_GE(a[i].extra_latency_ticks, 0);
    EXPECT_LE(a[i].extra_latency_ticks, 1);
    (a[i].extra_latency_ticks ? saw_latency : saw_none) = true;
    const double dc = a[i].numerator.back() / a[i].denominator.back();
    const double g = p.plant_numerator.back() / p.plant_denominator.back();
    // DC gain of r G / (1 - G + r G) is monotonic in r: between r = 2.5/3 and 3.5/3.
    const auto at = [&](double r) { return r * g / (1 - g + r * g); };
    EXPECT_GE(dc, at(2.5 / 3) - 1e-12);
    EXPECT_LE(dc, at(3.5 / 3) + 1e-12);
  }
  EXPECT_TRUE(saw_latency && saw_none);
}

TEST(PlantSet, BadSetsAreRefusedWithTheFieldNamed) {
  const auto refused = [](const std::string& name, const nlohmann::json& set, const std::string& field) {
    nlohmann::json j = thesis_json();
    j["plant_set"] = set;
    const std::string path = write(name, j);
    try {
      design_h_infinity_from_file(path);
      ADD_FAILURE() << name << ": accepted";
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << name << ": " << e.what();
    }
    const std::string image = path + ".rthsc";
    std::filesystem::remove(image);
    std::string printed;
    EXPECT_NE(run_design({path, "--image", image, "--report", path + ".report.json"}, printed), 0) << name;
    EXPECT_NE(printed.find(field), std::string::npos) << name << ": " << printed;
    EXPECT_FALSE(std::filesystem::exists(image)) << name;
  };
  const nlohmann::json gain = {{"nominal", 3.0}, {"min", 2.5}, {"max", 3.5}};
  refused("no-plants", nlohmann::json::object(), "/plant_set/plants");
  refused("empty-plants", {{"plants", nlohmann::json::array()}}, "/plant_set/plants");
  refused("zero-draws", {{"inner_loop_gain", gain}, {"draws", 0}}, "/plant_set/draws");
  refused("huge-draws", {{"inner_loop_gain", gain}, {"draws", 1e9}}, "/plant_set/draws");
  refused("range-without-draws", {{"inner_loop_gain", gain}}, "/plant_set/draws");
  refused("min-above-max", {{"inner_loop_gain", {{"nominal", 3.0}, {"min", 3.5}, {"max", 2.5}}}, {"draws", 4}},
          "/plant_set/inner_loop_gain/min");
  refused("nan-value", {{"inner_loop_gain", {{"nominal", 3.0}, {"values", {2.5, "NaN"}}}}}, "/plant_set/inner_loop_gain/values/1");
  refused("nan-nominal", {{"inner_loop_gain", {{"nominal", "NaN"}, {"values", {2.5}}}}}, "/plant_set/inner_loop_gain/nominal");
  refused("nan-plant", {{"plants", {{{"numerator", {"NaN"}}, {"denominator", {1, 3, 3, 1}}}}}}, "/plant_set/plants/0/numerator/0");
  refused("unstable-plant", {{"plants", {{{"numerator", {1}}, {"denominator", {1, -3, 3, 1}}}}}}, "/plant_set/plants/0/denominator");
  refused("fractional-ticks", {{"extra_latency_ticks", {{"values", {0.5}}}}}, "/plant_set/extra_latency_ticks/values/0");
  refused("misspelt", {{"inner_loop_gains", gain}}, "inner_loop_gains");
  refused("negative-valve-lag", {{"valve_time_constant_s", {{"values", {-0.001}}}}}, "/plant_set/valve_time_constant_s/values/0");
  refused("zero-valve-gain", {{"valve_flow_gain", {{"values", {0.0}}}}}, "/plant_set/valve_flow_gain/values/0");
  refused("delay-min-above-max", {{"extra_delay_s", {{"min", 0.002}, {"max", 0.001}}}, {"draws", 4}}, "/plant_set/extra_delay_s/min");
  refused("nan-stiffness", {{"specimen_stiffness", {{"values", {"NaN"}}}}}, "/plant_set/specimen_stiffness/values/0");
  refused("stiffness-range-without-draws", {{"specimen_stiffness", {{"min", 7000}, {"max", 9000}}}}, "/plant_set/draws");
}

// Valve parameters (issue 13 item 2): a flow-gain factor and a first-order valve lag in the
// open inner loop, checked against the loop built from G's response: with G = P Go/(1 + P Go),
// P Go = G/(1 - G), and the new plant is k P Go V/(1 + k P Go V) with V = 1/(tau s + 1).
TEST(PlantSet, ValveGainAndLagActInTheOpenInnerLoop) {
  const HInfinityDesignParameters p = read_design_file(kThesisDesign);
  PlantSetSpecification set;
  set.given = true;
  set.valve_flow_gain.given = true;
  set.valve_flow_gain.values = {0.8, 1.25};
  set.valve_time_constant_s.given = true;
  set.valve_time_constant_s.values = {0.0, 0.002};
  const std::vector<PlantCase> cases = expand_plant_set(set, p.plant_numerator, p.plant_denominator, 1.0 / 1024);
  ASSERT_EQ(cases.size(), 5u);  // nominal, then the 2 x 2 grid (the lag varying fastest)
  const StateSpace nominal = realise(p.plant_numerator, p.plant_denominator);
  const double gains[] = {0.8, 0.8, 1.25, 1.25}, lags[] = {0.0, 0.002, 0.0, 0.002};
  for (std::size_t i = 1; i < cases.size(); ++i) {
    SCOPED_TRACE(cases[i].name);
    const StateSpace plant = realise(cases[i].numerator, cases[i].denominator);
    for (double hz : {0.0, 1.0, 10.0, 40.0, 100.0}) {
      const std::complex<double> s(0, 2 * M_PI * hz);
      const std::complex<double> g = siso_response(nominal, s);
      const std::complex<double> open = gains[i - 1] * g / (1.0 - g) / (lags[i - 1] * s + 1.0);
      const std::complex<double> expected = open / (1.0 + open);
      EXPECT_LT(std::abs(siso_response(plant, s) - expected), 1e-9 * std::abs(expected) + 1e-12) << hz << " Hz";
    }
  }
  EXPECT_NE(cases[2].name.find("valve tau 0.002 s"), std::string::npos) << cases[2].name;
}

// A delay in seconds, fractions of a tick included: the whole ticks as latency, the rest a
// (2,2) Pade approximant whose phase is -w t within 0.03 deg to 100 Hz and whose gain is 1.
TEST(PlantSet, AFractionalDelayIsWholeTicksAndAPadeApproximant) {
  const HInfinityDesignParameters p = read_design_file(kThesisDesign);
  const double period = 1.0 / 1024;
  PlantSetSpecification set;
  set.given = true;
  set.extra_delay_s.given = true;
  set.extra_delay_s.values = {0.0004, 2.5 * period};
  const std::vector<PlantCase> cases = expand_plant_set(set, p.plant_numerator, p.plant_denominator, period);
  ASSERT_EQ(cases.size(), 3u);
  EXPECT_EQ(cases[1].extra_latency_ticks, 0);
  EXPECT_EQ(cases[2].extra_latency_ticks, 2);
  const StateSpace nominal = realise(p.plant_numerator, p.plant_denominator);
  const double fraction[] = {0.0004, 0.5 * period};
  for (std::size_t i = 1; i < cases.size(); ++i) {
    const StateSpace plant = realise(cases[i].numerator, cases[i].denominator);
    for (double hz : {1.0, 10.0, 50.0, 100.0}) {
      const std::complex<double> s(0, 2 * M_PI * hz);
      const std::complex<double> ratio = siso_response(plant, s) / siso_response(nominal, s);
      EXPECT_NEAR(std::abs(ratio), 1.0, 1e-9) << hz << " Hz";
      EXPECT_NEAR(std::arg(ratio) * 180 / M_PI, -2 * M_PI * hz * fraction[i - 1] * 180 / M_PI, 0.03) << hz << " Hz";
    }
  }
}

// The specimen's stiffness in the structure sweep: the stability limit moves, and each case's
// limit is where the tick-exact loop of that partition turns unstable (checked either side).
TEST(PlantSet, SpecimenStiffnessMovesTheRthsStabilityLimit) {
  nlohmann::json j = thesis_json();
  j["plant_set"] = {{"specimen_stiffness", {{"values", {0.8 * kThesisPhysicalStiffness, 1.2 * kThesisPhysicalStiffness}}}},
                    {"structure", {{"sweep_hz", {{"from", 1}, {"to", 45}, {"points", 30}}}}}};
  const std::string path = write("specimen-stiffness", j);
  const HInfinityDesign& d = thesis_design();
  const Robustness r = assess_robustness(d, read_plant_set(path));
  ASSERT_EQ(r.cases.size(), 3u);
  const double period = 1.0 / d.parameters.sample_rate_hz;
  for (std::size_t i = 1; i < r.cases.size(); ++i) {
    const PlantCaseResult& c = r.cases[i];
    SCOPED_TRACE(c.plant.name);
    EXPECT_EQ(c.loop.spectral_radius, r.cases[0].loop.spectral_radius);  // no CSI in a transfer-function plant
    ASSERT_FALSE(c.limit.unstable_at_first);
    const auto radius_at = [&](double hz) {
      PartitionedStructure partition = thesis_table1(hz, kThesisPhysicalDamping);
      partition.physical_stiffness = c.plant.specimen_stiffness;
      return spectral_radius(discrete_rths_loop(partition, d.plant, d.image, period, 0).a);
    };
    if (!c.limit.stable_everywhere) {
      EXPECT_LT(radius_at(0.99 * c.limit.refined_hz), 1.0);
      EXPECT_GT(radius_at(1.01 * c.limit.refined_hz), 1.0);
    }
  }
  EXPECT_NE(r.cases[1].limit.refined_hz, r.cases[2].limit.refined_hz);
}

// A number that overflows a double: the JSON parser refuses the file, naming the number (JSON has
// no NaN or infinity; a "NaN" string is refused with its field above).
TEST(PlantSet, InfiniteNumberIsRefusedWithTheFieldNamed) {
  nlohmann::json j = thesis_json();
  j["plant_set"] = {{"inner_loop_gain", {{"nominal", 3.0}, {"values", {2.5, 12345.678}}}}};
  std::string text = j.dump();
  text.replace(text.find("12345.678"), 9, "1e999");
  const std::string path = (std::filesystem::temp_directory_path() / "rths-plant-set-inf.json").string();
  std::ofstream(path) << text;
  try {
    design_h_infinity_from_file(path);
    ADD_FAILURE() << "accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("1e999"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace rths::host
