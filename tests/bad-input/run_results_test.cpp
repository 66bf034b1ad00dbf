#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "drivers/emulated/emulated_converters.hpp"
#include "host-tools/config/test_file.hpp"
#include "host-tools/run/rths_test_run.hpp"
#include "tests/bad-input/bad_input_support.hpp"

// What a run gives back for input that reads well but carries no answer: a plant that diverges
// (a units mistake), too little signal for a verdict; and where its results go: never beside an
// earlier run's, never half-written, never lost unnoticed.
namespace rths::bad_input {
namespace {

host::TestSetup setup_of(nlohmann::json test, const std::string& example_test) {
  return host::parse_test(test, example(example_test));
}

nlohmann::json worst_case() {
  nlohmann::json test = read_json(example("tests/thesis-worst-case-5hz.json"));
  test["rig"] = read_json(example("rigs/thesis-rig.json"));
  return test;
}

// ---- non-finite plant state ----------------------------------------------------------------

TEST(NonFinite, ANaNSensorReadsAsABrokenWire) {
  // The bottom end code, which the supervisor's range check sees; it used to read as 0 V.
  EXPECT_EQ(emulated_adc_convert(std::nan("")), -(std::int32_t(1) << (kAdcBits - 1)));
  EXPECT_EQ(emulated_adc_convert(INFINITY), (std::int32_t(1) << (kAdcBits - 1)) - 1);
}

TEST(NonFinite, ABulkModulusInPascalsInAPsiRigIsReportedAsThePlantDiverging) {
  nlohmann::json test = read_json(example("tests/thesis-physical-6hz.json"));
  test["rig"] = read_json(example("rigs/thesis-rig-physical.json"));
  test["rig"]["actuator"]["bulk_modulus"] = 1.4e9;  // 1.4 GPa written into a psi rig (~2e5 psi)
  const host::TestSetup setup = setup_of(test, "tests/thesis-physical-6hz.json");
  host::TestRunOptions options;
  options.keep_history = false;
  try {
    host::run_test(setup, options);
    FAIL() << "the run gave a result";
  } catch (const std::runtime_error& error) {
    const std::string message = error.what();
    EXPECT_NE(message.find("no result: the simulated plant diverged at t = "), std::string::npos) << message;
    EXPECT_NE(message.find("servo-hydraulic actuator model's state is not finite"), std::string::npos) << message;
    EXPECT_NE(message.find("units"), std::string::npos) << message;
  }
}

TEST(NonFinite, TheRunCommandWritesNoResultsForIt) {
  const std::string folder = scratch("diverged-run");
  nlohmann::json test = read_json(example("tests/thesis-physical-6hz.json"));
  test["rig"] = read_json(example("rigs/thesis-rig-physical.json"));
  test["rig"]["actuator"]["bulk_modulus"] = 1.4e9;
  test["ground_motion"]["file"] = std::string(RTHS_GROUND_MOTION_DIR) + "/I-ELC180.AT2";
  test["controller"] = {{"strategy", "linear_inverse"}, {"alpha", 15}};
  write_text(folder + "/test.json", test.dump());
  const CommandResult result = run_rths("run " + quoted(folder + "/test.json") + " --out " + quoted(folder + "/out") + " --no-plots");
  EXPECT_EQ(result.status, 1) << result.output;
  EXPECT_NE(result.output.find("the simulated plant diverged"), std::string::npos) << result.output;
  EXPECT_EQ(result.output.find("nan"), std::string::npos) << result.output;
  EXPECT_FALSE(std::filesystem::exists(folder + "/out/history.csv"));
  EXPECT_FALSE(std::filesystem::exists(folder + "/out/summary.json"));
}

// ---- not enough signal to judge ------------------------------------------------------------

TEST(Verdict, TooFewTicks) {
  nlohmann::json test = worst_case();
  test["duration_s"] = 1e-4;  // "ticks: 0 of 0, verdict: stable"
  const host::TestOutcome outcome = host::run_test(setup_of(test, "tests/thesis-worst-case-5hz.json"));
  EXPECT_FALSE(outcome.verdict.enough_signal);
  EXPECT_FALSE(outcome.verdict.stable);
  EXPECT_STREQ(host::verdict_word(outcome.verdict), "not enough signal to judge");
}

std::string zero_record(const std::string& folder, int points) {
  std::string text = "ZERO\nRECORD\nACCELERATION TIME HISTORY IN UNITS OF G\n" + std::to_string(points) + "  0.01  NPTS, DT\n";
  for (int i = 0; i < points; ++i) text += "0.0\n";
  write_text(folder + "/zero.AT2", text);
  return folder + "/zero.AT2";
}

TEST(Verdict, AZeroRecordAndAOneSampleRecord) {
  const std::string folder = scratch("verdict-records");
  nlohmann::json test = worst_case();
  test["ground_motion"]["file"] = zero_record(folder, 4000);
  host::TestOutcome outcome = host::run_test(setup_of(test, "tests/thesis-worst-case-5hz.json"));
  EXPECT_FALSE(outcome.verdict.enough_signal) << outcome.verdict.reason;
  EXPECT_NE(outcome.verdict.reason.find("does not move"), std::string::npos) << outcome.verdict.reason;

  write_text(folder + "/one.AT2", "ONE\nSAMPLE\nACCELERATION TIME HISTORY IN UNITS OF G\n1  0.01  NPTS, DT\n0.3\n");
  test["ground_motion"]["file"] = folder + "/one.AT2";
  outcome = host::run_test(setup_of(test, "tests/thesis-worst-case-5hz.json"));
  // An impulse of 0.3 g for one 10 ms sample: a response below the sensor noise, and no record
  // to speak of; either way no verdict.
  EXPECT_FALSE(outcome.verdict.enough_signal) << outcome.verdict.reason;
}

TEST(Verdict, AFreeVibrationTailAtTheNoiseFloor) {
  // The thesis's worst case at ground-motion scale 0.03: judged UNSTABLE ("free vibration
  // grows x2.13") because the sensor noise dominates the tail. Without the noise the same run
  // is stable, so the growth was the noise's.
  nlohmann::json test = worst_case();
  test["ground_motion"]["scale"] = 0.03;
  const host::TestOutcome noisy = host::run_test(setup_of(test, "tests/thesis-worst-case-5hz.json"));
  EXPECT_FALSE(noisy.verdict.enough_signal) << noisy.verdict.reason;
  EXPECT_NE(noisy.verdict.reason.find("sensor-noise floor"), std::string::npos) << noisy.verdict.reason;
  test["rig"]["sensors"]["lvdt_noise_rms"] = 0.0;
  test["rig"]["sensors"]["load_cell_noise_rms"] = 0.0;
  const host::TestOutcome quiet = host::run_test(setup_of(test, "tests/thesis-worst-case-5hz.json"));
  EXPECT_TRUE(quiet.verdict.enough_signal) << quiet.verdict.reason;
  EXPECT_TRUE(quiet.verdict.stable) << quiet.verdict.reason;
}

TEST(Verdict, ARealInstabilityIsStillJudgedUnstable) {
  // Noise or not, a loop past its limit (linear inverse at 12 Hz, limit ~9.4 Hz) diverges.
  nlohmann::json test = worst_case();
  test["structure"]["frequency_hz"] = 12.0;
  test["controller"] = {{"strategy", "linear_inverse"}, {"alpha", 15}};
  const host::TestOutcome outcome = host::run_test(setup_of(test, "tests/thesis-worst-case-5hz.json"));
  EXPECT_TRUE(outcome.verdict.enough_signal) << outcome.verdict.reason;
  EXPECT_FALSE(outcome.verdict.stable) << outcome.verdict.reason;
}

// ---- where results go ----------------------------------------------------------------------

std::string short_test(const std::string& folder) {
  nlohmann::json test = worst_case();
  test["ground_motion"]["file"] = std::string(RTHS_GROUND_MOTION_DIR) + "/I-ELC180.AT2";
  test["controller"] = {{"strategy", "linear_inverse"}, {"alpha", 15}};
  test["duration_s"] = 2.0;
  write_text(folder + "/test.json", test.dump());
  return folder + "/test.json";
}

TEST(Results, AFolderWithAnEarlierRunIsRefusedUnlessForced) {
  const std::string folder = scratch("results-force");
  const std::string test = short_test(folder);
  const std::string out = folder + "/out";
  std::filesystem::create_directories(out);
  write_text(out + "/report.md", "an earlier run's report");
  write_text(out + "/displacement.png", "an earlier run's plot");
  const CommandResult refused = run_rths("run " + quoted(test) + " --out " + quoted(out) + " --no-plots");
  EXPECT_EQ(refused.status, 1) << refused.output;
  EXPECT_NE(refused.output.find("holds the results of an earlier run"), std::string::npos) << refused.output;
  EXPECT_FALSE(std::filesystem::exists(out + "/history.csv"));  // nothing ran
  EXPECT_TRUE(std::filesystem::exists(out + "/report.md"));

  const CommandResult forced = run_rths("run " + quoted(test) + " --out " + quoted(out) + " --no-plots --force");
  EXPECT_EQ(forced.status, 0) << forced.output;
  EXPECT_FALSE(std::filesystem::exists(out + "/report.md"));  // the old report no longer sits beside new results
  EXPECT_FALSE(std::filesystem::exists(out + "/displacement.png"));
  EXPECT_TRUE(std::filesystem::exists(out + "/history.csv"));
  EXPECT_TRUE(std::filesystem::exists(out + "/summary.json"));
}

TEST(Results, ForceNeverEmptiesAFolderThatHoldsMoreThanResults) {
  const std::string folder = scratch("results-not-ours");
  const std::string test = short_test(folder);
  // A source folder given as --out by mistake: it holds a subfolder and a C++ file.
  const std::string out = folder + "/sources";
  std::filesystem::create_directories(out + "/firmware");
  write_text(out + "/main.cpp", "int main() {}\n");
  const CommandResult result = run_rths("run " + quoted(test) + " --out " + quoted(out) + " --no-plots --force");
  EXPECT_EQ(result.status, 1) << result.output;
  EXPECT_NE(result.output.find("--force refused"), std::string::npos) << result.output;
  EXPECT_TRUE(std::filesystem::exists(out + "/main.cpp"));
  EXPECT_TRUE(std::filesystem::exists(out + "/firmware"));
}

TEST(Results, AFailedWriteIsNoticedAndLeavesNoFile) {
  const std::string folder = scratch("results-write-fails");
  const std::string test = short_test(folder);
  const std::string out = folder + "/out";
  // A file-size limit of 32 KiB (SIGXFSZ ignored, so the write fails with EFBIG): the history
  // of 2 s, some 300 KB, cannot be written.
  const std::string command = "sh -c \"trap '' XFSZ; ulimit -f 64; exec " + std::string(RTHS_BINARY) + " run " +
                              quoted(test) + " --out " + quoted(out) + " --no-plots\" 2>&1";
  FILE* pipe = popen(command.c_str(), "r");
  ASSERT_NE(pipe, nullptr);
  std::string output;
  char buffer[4096];
  std::size_t count = 0;
  while ((count = std::fread(buffer, 1, sizeof buffer, pipe)) > 0) output.append(buffer, count);
  const int status = pclose(pipe);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 1) << output;
  EXPECT_NE(output.find("history.csv: write failed"), std::string::npos) << output;
  EXPECT_EQ(output.find("results: "), std::string::npos) << output;  // it used to print "results: ..." anyway
  EXPECT_FALSE(std::filesystem::exists(out + "/history.csv"));
  EXPECT_FALSE(std::filesystem::exists(out + "/summary.json"));
  for (const auto& entry : std::filesystem::directory_iterator(out))
    EXPECT_EQ(entry.path().filename().string().find(".partial"), std::string::npos) << entry.path();
}

}  // namespace
}  // namespace rths::bad_input
