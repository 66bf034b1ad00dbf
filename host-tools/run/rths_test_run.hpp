#pragma once
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "bsp/host-emu/lockstep_emulation.hpp"
#include "host-tools/config/test_file.hpp"
#include "host-tools/run/rths_metrics.hpp"
#include "host-tools/run/stability_verdict.hpp"
// One RTHS test, start to finish, as a library call (used by `rths run` and `rths sweep`):
// the lockstep emulation, the independent reference solution, the metrics and the verdict;
// and the files a lab keeps of it.
namespace rths::host {

struct TestRunOptions {
  bool keep_history = true;
  bool show_progress = false;
  // Abort once the structure's displacement exceeds this many times the reference peak.
  double abort_ratio = 20.0;
  // Opt-in real-time pacing, start()ed by the caller (bsp/host-emu/realtime_pacer.hpp); null:
  // as fast as the host goes. The results are the same either way.
  RealtimePacer* pacer = nullptr;
};

struct TestOutcome {
  EmulationResult emulation;
  std::vector<double> reference;  // reference structure displacement, x_ref(k)
  std::vector<double> rths;       // the partitioned test's structural displacement, x(k)
  std::vector<double> desired;    // desired actuator displacement for tick k, x_d(k)
  std::vector<double> measured;   // measured actuator displacement, x_m(k)
  RthsMetrics metrics;
  StabilityVerdict verdict;
};

// The emulation's inputs for a test as read: its rig, structure, coefficients and record, all
// its ticks, no history kept. Callers change what they need (ticks, history, pacer, ...); the
// setup must outlive the inputs (they point into its record).
EmulationInputs emulation_inputs(const TestSetup& setup);

// Runs a test whose configuration has been read (and so checked). Throws std::runtime_error
// when the firmware refuses the configuration: nothing ran.
TestOutcome run_test(const TestSetup& setup, const TestRunOptions& options = {});

// Writes history.csv, summary.json and, with plots, PNG plots (gnuplot) and report.md into `directory`.
// Returns the paths of the plots written.
std::vector<std::string> write_test_outputs(const TestSetup& setup, const TestOutcome& outcome,
                                            const std::string& directory, bool plots);

// summary.json: the metrics, the verdict and the rths version and commit that made them.
nlohmann::json summary_json(const TestSetup& setup, const TestOutcome& outcome);

// The human summary `rths run` prints.
std::string summary_text(const TestSetup& setup, const TestOutcome& outcome);

}  // namespace rths::host
