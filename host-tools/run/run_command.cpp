#include "host-tools/run/run_command.hpp"

#include <CLI/CLI.hpp>
#include <filesystem>
#include <iostream>
#include <memory>

#include "bsp/host-emu/realtime_pacer.hpp"
#include "host-tools/command_line/out_directory.hpp"
#include "host-tools/config/test_file.hpp"
#include "host-tools/report/output_directory.hpp"
#include "host-tools/run/rths_test_run.hpp"

namespace rths::host {

namespace {

struct RunArguments {
  std::string test_file, out_directory;
  bool plots = true;
  bool force = false;     // --force: clear an output folder holding an earlier run's results
  bool json = false;
  bool realtime = false;  // --realtime: pace the ticks at the rig's rate of wall-clock time
  RealtimePacingSettings pacing;
};

int run(const RunArguments& arguments);

}  // namespace

SubcommandAction add_run_subcommand(CLI::App& rths) {
  auto arguments = std::make_shared<RunArguments>();
  CLI::App* run_app = rths.add_subcommand("run", "one RTHS test on the host-emulation board (examples/tests/)");
  run_app->add_option("TEST.json", arguments->test_file, "the test file")->required();
  add_out_option(*run_app, arguments->out_directory, "the history, summary, plots and report");
  run_app->add_flag("--no-plots", "no PNG plots and no report.md (the CSV and JSON only)");
  run_app->add_flag("--force", arguments->force,
                    "clear an output folder that holds an earlier run's results (only results are ever removed)");
  run_app->add_flag("--json", arguments->json, "print the summary as JSON (summary.json's content, for scripts) instead of text");
  run_app->add_flag("--realtime", arguments->realtime, "pace the ticks in wall-clock time (SCHED_FIFO, locked memory)");
  run_app->add_option("--realtime-priority", arguments->pacing.fifo_priority, "SCHED_FIFO priority (implies --realtime)")
      ->check(CLI::Range(1, 99));
  run_app->add_flag("--allow-degraded-pacing", arguments->pacing.allow_degraded,
                    "run paced even without the real-time privileges (implies --realtime)");
  return [arguments, run_app] {
    arguments->plots = run_app->count("--no-plots") == 0;
    if (run_app->count("--realtime-priority") || run_app->count("--allow-degraded-pacing")) arguments->realtime = true;
    return run(*arguments);
  };
}

int run_command(const std::vector<std::string>& arguments) { return run_single_subcommand(add_run_subcommand, arguments); }

namespace {

int run(const RunArguments& arguments) {
  const std::string& test_file = arguments.test_file;
  const bool plots = arguments.plots, realtime = arguments.realtime;
  RealtimePacingSettings pacing = arguments.pacing;  // the rate is the rig's (below)
  const std::string out_directory = out_directory_for(arguments.out_directory, test_file);

  // Everything is read and checked before anything runs, the output folder included.
  const TestSetup setup = read_test_file(test_file);
  prepare_output_directory(out_directory, arguments.force);
  TestRunOptions options;
  options.show_progress = true;
  options.noise_free_companion = true;
  options.predict_noise = true;
  // Real-time pacing (docs/hydraulics.md): SCHED_FIFO and locked memory, or a clear refusal.
  pacing.tick_rate_hz = setup.rate_hz();
  RealtimePacer pacer(pacing);
  if (realtime) {
    const PacerStartReport report = pacer.start();
    if (!report.started) {
      std::cerr << "rths run: real-time pacing refused: " << report.problems
                << "\n(run as root or with CAP_SYS_NICE and CAP_IPC_LOCK, or add --allow-degraded-pacing)\n";
      return 1;
    }
    if (!report.problems.empty()) std::cerr << "rths run: degraded pacing: " << report.problems << "\n";
    options.pacer = &pacer;
  }
  const TestOutcome outcome = run_test(setup, options);
  if (realtime) pacer.stop();
  const std::vector<std::string> written = write_test_outputs(setup, outcome, out_directory, plots);
  if (arguments.json) {
    nlohmann::json summary = summary_json(setup, outcome);
    summary["out"] = out_directory;
    summary["plots"] = written;
    if (realtime) summary["pacing"] = pacer.describe();
    std::cout << summary.dump(2) << "\n";
    return 0;
  }
  if (realtime) std::cout << pacer.describe();
  std::cout << summary_text(setup, outcome);
  std::cout << "results: " << out_directory << "/history.csv, " << out_directory << "/summary.json\n";
  for (const std::string& path : written) std::cout << "plot: " << path << "\n";
  if (!written.empty()) std::cout << "report: " << out_directory << "/report.md\n";
  return 0;
}

}  // namespace
}  // namespace rths::host
