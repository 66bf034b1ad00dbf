#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "host-tools/analysis/analysis_file.hpp"
#include "host-tools/config/config_error.hpp"
#include "host-tools/config/test_file.hpp"
#include "host-tools/design/design_file.hpp"
#include "host-tools/run/rths_test_run.hpp"
#include "host-tools/sweep/sweep_file.hpp"
#include "tests/bad-input/bad_input_support.hpp"

// The generated sweep of the issue: every numeric field of the example test, rig, design,
// analysis and sweep files set in turn to NaN, +-Inf, +-1e308, 1e-300, -1, 0, 2^64-1 and
// 4294967298. Each case must end in one of two ways:
//  - refused, by the reader or by the run, with a message that names the field (or, for a
//    value that is fine where it is read but breaks the run, says where the run broke);
//  - accepted, and then the run's results are all finite (a non-finite value is never a result).
// NaN and the infinities are never accepted. The tally is printed for the README.
namespace rths::bad_input {
namespace {

struct Tally {
  int cases = 0;
  int refused_naming_the_field = 0;
  int refused_by_the_run_saying_where = 0;
  int accepted_with_finite_results = 0;
  std::vector<std::string> problems;  // refusals naming nothing, non-finite results, NaN accepted

  void print(const std::string& family) const {
    std::printf("bad-input sweep %s: %d cases: %d refused naming the field, %d refused by the run saying where, "
                "%d accepted with finite results; %zu problems (0 hangs: the test ran to its end)\n",
                family.c_str(), cases, refused_naming_the_field, refused_by_the_run_saying_where,
                accepted_with_finite_results, problems.size());
  }
  void expect_clean() const {
    EXPECT_EQ(cases, refused_naming_the_field + refused_by_the_run_saying_where + accepted_with_finite_results);
    EXPECT_TRUE(problems.empty());
    for (std::size_t i = 0; i < problems.size() && i < 40; ++i) ADD_FAILURE() << problems[i];
  }
};

bool metrics_finite(const host::RthsMetrics& m) {
  for (double value : {m.reference_peak, m.rths_peak, m.normalised_rms_rths_error, m.normalised_peak_rths_error,
                       m.rms_tracking_error, m.peak_tracking_error, m.normalised_rms_tracking_error, m.delay_s})
    if (!std::isfinite(value)) return false;
  return true;
}

// One mutated test file: read it, and if it is accepted, run it.
void judge_test(const nlohmann::json& test, const std::string& path, const std::string& pointer, const BadValue& bad,
                Tally& tally) {
  ++tally.cases;
  const std::string where = pointer + " = " + bad.name + ": ";
  host::TestSetup setup;
  try {
    setup = host::parse_test(test, path);
  } catch (const host::ConfigError& error) {
    if (names_field(error.what(), error.field(), pointer)) ++tally.refused_naming_the_field;
    else tally.problems.push_back(where + "refused without naming the field: " + error.what());
    return;
  } catch (const std::exception& error) {
    if (names_field(error.what(), "", pointer)) ++tally.refused_naming_the_field;
    else tally.problems.push_back(where + "refused without naming the field: " + error.what());
    return;
  }
  if (bad.never_valid) {
    tally.problems.push_back(where + "accepted");
    return;
  }
  host::TestRunOptions options;
  options.keep_history = false;
  try {
    const host::TestOutcome outcome = host::run_test(setup, options);
    if (metrics_finite(outcome.metrics)) ++tally.accepted_with_finite_results;
    else tally.problems.push_back(where + "accepted, and the run's metrics are not finite");
  } catch (const std::exception& error) {
    // The run stopped: it must say where ("no result: the simulated plant diverged ...").
    const std::string message = error.what();
    if (message.find("no result: ") != std::string::npos) ++tally.refused_by_the_run_saying_where;
    else if (names_field(message, "", pointer)) ++tally.refused_naming_the_field;
    else tally.problems.push_back(where + "the run failed without saying where: " + message);
  }
}

void sweep_test_file(const std::string& test_example, const std::string& rig_example, bool mutate_rig) {
  const std::string path = example(test_example);
  nlohmann::json base = read_json(path);
  base["rig"] = read_json(example(rig_example));
  std::vector<std::string> fields;
  numeric_fields(base, "", fields);
  Tally tally;
  for (const std::string& pointer : fields) {
    if (!mutate_rig && pointer.rfind("/rig/", 0) == 0) continue;
    for (const BadValue& bad : bad_values()) {
      nlohmann::json test = base;
      test[nlohmann::json::json_pointer(pointer)] = bad.value;
      judge_test(test, path, pointer, bad, tally);
    }
  }
  tally.print(test_example + (mutate_rig ? " with " + rig_example : std::string()));
  tally.expect_clean();
}

TEST(NumericFieldSweep, WorstCaseTestAndTransferFunctionRig) {
  sweep_test_file("tests/thesis-worst-case-5hz.json", "rigs/thesis-rig.json", true);
}

TEST(NumericFieldSweep, PhysicalTestAndServoHydraulicRig) {
  sweep_test_file("tests/thesis-physical-6hz.json", "rigs/thesis-rig-physical.json", true);
}

TEST(NumericFieldSweep, LinearInverseAndQ31Tests) {
  sweep_test_file("tests/thesis-linear-inverse-5hz.json", "rigs/thesis-rig.json", false);
  sweep_test_file("tests/thesis-worst-case-5hz-q31.json", "rigs/thesis-rig.json", false);
}

// Design and analysis files are read from disk (their paths resolve beside the examples).
// `only_under`: sweep just the fields under this JSON pointer ("": all).
template <class Read>
void sweep_file(const std::string& relative, const std::string& family, Read read, const std::string& only_under = "") {
  const std::string source = example(relative);
  const nlohmann::json base = read_json(source);
  std::vector<std::string> fields;
  numeric_fields(base, "", fields);
  if (!only_under.empty())
    fields.erase(std::remove_if(fields.begin(), fields.end(),
                                [&](const std::string& f) { return f.rfind(only_under + "/", 0) != 0; }),
                 fields.end());
  const std::string path = source + ".rths-bad-input.json";  // beside it: relative paths still resolve
  Tally tally;
  for (const std::string& pointer : fields) {
    for (const BadValue& bad : bad_values()) {
      ++tally.cases;
      const std::string where = pointer + " = " + bad.name + ": ";
      nlohmann::json mutated = base;
      mutated[nlohmann::json::json_pointer(pointer)] = bad.value;
      // A file cannot hold NaN or an infinity: they arrive as null (what a JSON writer makes of
      // them) or as an overflowing literal; the in-memory value is written as 1e400 here.
      std::string text = mutated.dump();
      if (!std::isfinite(bad.value.is_number_float() ? bad.value.get<double>() : 0.0)) {
        const std::string placeholder = "987654321.123456789";
        nlohmann::json marked = base;
        marked[nlohmann::json::json_pointer(pointer)] = 987654321.123456789;
        text = marked.dump();
        const std::string literal = std::isnan(bad.value.get<double>()) ? "null" : (bad.value.get<double>() > 0 ? "1e400" : "-1e400");
        const std::size_t at = text.find("987654321.1234");
        const std::size_t end = text.find_first_of(",]}", at);
        text.replace(at, end - at, literal);
      }
      write_text(path, text);
      try {
        read(path);
      } catch (const host::ConfigError& error) {
        // A whole-file refusal (1e400) must name the file; anything else the field.
        const bool file_level = error.field() == "(file)" && std::string(error.what()).find(path) != std::string::npos;
        if (file_level || names_field(error.what(), error.field(), pointer)) ++tally.refused_naming_the_field;
        else tally.problems.push_back(where + "refused without naming the field: " + error.what());
        continue;
      } catch (const std::exception& error) {
        if (names_field(error.what(), "", pointer)) ++tally.refused_naming_the_field;
        else tally.problems.push_back(where + "refused without naming the field: " + error.what());
        continue;
      }
      if (bad.never_valid) tally.problems.push_back(where + "accepted");
      else ++tally.accepted_with_finite_results;
    }
  }
  std::remove(path.c_str());
  tally.print(family);
  tally.expect_clean();
}

TEST(NumericFieldSweep, DesignFile) {
  // Accepted designs must give a valid image with finite margins (design_h_infinity_from_file
  // throws otherwise, naming the field or "(design)").
  sweep_file("designs/thesis-hinf.json", "designs/thesis-hinf.json", [](const std::string& path) {
    const host::HInfinityDesign design = host::design_h_infinity_from_file(path);
    if (check_coefficient_image(design.image, design.image.sample_rate_hz) != Status::ok)
      throw std::runtime_error("the designed image fails its own check");
    if (!std::isfinite(design.ncf.gamma) || !std::isfinite(design.discrete_margins.phase_margin_deg))
      throw std::runtime_error("non-finite design result");
  });
}

// The adaptive stage's four fields (issue 14); the rest of that file is thesis-hinf.json's.
TEST(NumericFieldSweep, DesignFileAdaptation) {
  sweep_file("designs/thesis-hinf-adaptive.json", "designs/thesis-hinf-adaptive.json /adaptation",
             [](const std::string& path) {
               const host::HInfinityDesign design = host::design_h_infinity_from_file(path);
               if (check_coefficient_image(design.image, design.image.sample_rate_hz) != Status::ok)
                 throw std::runtime_error("the designed image fails its own check");
             },
             "/adaptation");
}

TEST(NumericFieldSweep, AnalysisFile) {
  sweep_file("designs/thesis-analysis.json", "designs/thesis-analysis.json",
             [](const std::string& path) { host::read_analysis_file(path); });
}

TEST(NumericFieldSweep, SweepFiles) {
  // Every case of the mutated sweep is built and read as `rths sweep` does before it runs any.
  for (const char* sweep : {"sweeps/lvdt-noise.json", "sweeps/damping-correction.json", "sweeps/robustness-p-gain.json"}) {
    sweep_file(sweep, sweep, [](const std::string& path) {
      const host::SweepPlan plan = host::read_sweep_file(path);
      const std::size_t first = plan.axes[0].values.size();
      const std::size_t second = plan.axes.size() > 1 ? plan.axes[1].values.size() : 1;
      for (std::size_t j = 0; j < second; ++j)
        for (std::size_t i = 0; i < first; ++i) {
          const std::vector<std::size_t> indices = plan.axes.size() > 1 ? std::vector<std::size_t>{i, j}
                                                                         : std::vector<std::size_t>{i};
          host::parse_sweep_case(plan, indices);
        }
    });
  }
}

}  // namespace
}  // namespace rths::bad_input
