#include "host-tools/run/run_command.hpp"

#include <cstdlib>
#include <filesystem>
#include <iostream>

#include "bsp/host-emu/realtime_pacer.hpp"
#include "host-tools/config/test_file.hpp"
#include "host-tools/report/output_directory.hpp"
#include "host-tools/run/rths_test_run.hpp"

namespace rths::host {

int run_command(const std::vector<std::string>& arguments) {
  std::string test_file, out_directory;
  bool plots = true;
  bool force = false;  // --force: clear an output folder holding an earlier run's results
  bool realtime = false;  // --realtime: pace the ticks at 1024 Hz of wall-clock time
  RealtimePacingSettings pacing;
  for (std::size_t i = 0; i < arguments.size(); ++i) {
    const std::string& argument = arguments[i];
    if (argument == "--out" && i + 1 < arguments.size()) {
      out_directory = arguments[++i];
    } else if (argument == "--no-plots") {
      plots = false;
    } else if (argument == "--force") {
      force = true;
    } else if (argument == "--realtime") {
      realtime = true;
    } else if (argument == "--realtime-priority" && i + 1 < arguments.size()) {
      realtime = true;
      const std::string& value = arguments[++i];
      char* end = nullptr;
      const long priority = std::strtol(value.c_str(), &end, 10);
      if (value.empty() || *end != '\0' || priority < 1 || priority > 99) {
        std::cerr << "rths run: --realtime-priority must be 1 to 99, found '" << value << "'\n";
        return 2;
      }
      pacing.fifo_priority = static_cast<int>(priority);
    } else if (argument == "--allow-degraded-pacing") {
      realtime = true;
      pacing.allow_degraded = true;
    } else if (!argument.empty() && argument[0] == '-') {
      std::cerr << "rths run: unknown option '" << argument << "'\n";
      return 2;
    } else if (test_file.empty()) {
      test_file = argument;
    } else {
      std::cerr << "rths run: one test file only\n";
      return 2;
    }
  }
  if (test_file.empty()) {
    std::cerr << "usage: rths run TEST.json [--out DIR [--force]] [--no-plots] [--realtime [--realtime-priority N]"
                 " [--allow-degraded-pacing]]\n";
    return 2;
  }
  if (out_directory.empty()) out_directory = "out/" + std::filesystem::path(test_file).stem().string();

  // Everything is read and checked before anything runs, the output folder included.
  const TestSetup setup = read_test_file(test_file);
  prepare_output_directory(out_directory, force);
  TestRunOptions options;
  options.show_progress = true;
  // Real-time pacing (docs/hydraulics.md): SCHED_FIFO and locked memory, or a clear refusal.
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
  if (realtime) {
    pacer.stop();
    std::cout << pacer.describe();
  }
  std::cout << summary_text(setup, outcome);
  const std::vector<std::string> written = write_test_outputs(setup, outcome, out_directory, plots);
  std::cout << "results: " << out_directory << "/history.csv, " << out_directory << "/summary.json\n";
  for (const std::string& path : written) std::cout << "plot: " << path << "\n";
  if (!written.empty()) std::cout << "report: " << out_directory << "/report.md\n";
  return 0;
}

}  // namespace rths::host
