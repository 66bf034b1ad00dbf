#pragma once
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "bsp/host-emu/lockstep_emulation.hpp"
#include "host-tools/config/test_file.hpp"
#include "host-tools/run/loop_noise_prediction.hpp"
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
  // When the rig has sensor noise, run the test a second time without it (same everything
  // else) and keep that run's metrics beside the noisy ones: what the noise costs.
  bool noise_free_companion = false;
  // Keep every storey's numerical displacement after each tick (storey_displacement()): the
  // dashboard's drawing of a multi-storey structure.
  bool keep_storey_history = false;
  // Predict the linear loop's own error, the converters' rounding and the sensors' noise for the
  // test (TestOutcome::noise_prediction): `rths run` and `rths sweep`'s matrix do; off by
  // default, since it simulates the linear loop over the record once more (a Monte Carlo draw
  // needs none).
  bool predict_noise = false;
};

struct TestOutcome {
  EmulationResult emulation;
  std::vector<double> reference;  // reference structure displacement, x_ref(k)
  std::vector<double> rths;       // the partitioned test's structural displacement, x(k)
  std::vector<double> desired;    // desired actuator displacement for tick k, x_d(k)
  std::vector<double> measured;   // measured actuator displacement, x_m(k)
  RthsMetrics metrics;
  StabilityVerdict verdict;
  bool has_noise_free = false;     // noise_free_companion ran (the rig has sensor noise)
  RthsMetrics noise_free_metrics;
  bool noise_free_stable = false;
  // The floor of the tick for this test (issue 14, run/rths_error_prediction.hpp): the
  // normalised RMS RTHS error of a perfect actuator that reaches x_d(k+1) exactly one tick
  // later. Computed for 1-DOF Chen-Ricles tests (the integrator the floor models).
  bool has_floor = false;
  double floor_normalised_rms_rths_error = 0;
  // The linear loop's error, the converters' rounding and the sensors' noise predicted
  // (run/loop_noise_prediction.hpp), a stage frozen as it stood when it never stepped (the noise
  // gate held it), else at its equilibrium for the test: for 1-DOF
  // Chen-Ricles tests on a rig whose actuator has a linear model, when that loop is stable.
  bool has_noise_prediction = false;
  LoopNoisePrediction noise_prediction;
  // The same for the noise-free companion (its stage moves where the noisy run's is gated).
  bool has_noise_free_prediction = false;
  LoopNoisePrediction noise_free_prediction;
  // The prediction of the run without sensor noise: the companion's when there is one.
  const LoopNoisePrediction* prediction_without_noise() const {
    if (has_noise_free) return has_noise_free_prediction ? &noise_free_prediction : nullptr;
    return has_noise_prediction ? &noise_prediction : nullptr;
  }
};

// The emulation's inputs for a test as read: its rig, structure, coefficients and record, all
// its ticks, no history kept. Callers change what they need (ticks, history, pacer, ...); the
// setup must outlive the inputs (they point into its record).
EmulationInputs emulation_inputs(const TestSetup& setup);

// The independent reference solution of a test's structure (1-DOF or MDOF, see
// reference_solution.hpp and mdof_reference_solution.hpp): the displacement that the RTHS
// result x(k) is compared with, over the test's ticks.
std::vector<double> reference_of(const TestSetup& setup);

// A test run that can be stepped: the reference solution first, then the lockstep emulation
// in as many pieces as the caller likes, with operator commands between them (the dashboard),
// then the metrics and the verdict. run_test() is this run in one piece.
class SteppableTestRun {
 public:
  // Throws std::runtime_error when the firmware refuses the configuration: nothing runs.
  // `setup` must outlive the run.
  SteppableTestRun(const TestSetup& setup, const TestRunOptions& options = {});
  ~SteppableTestRun();

  // Runs up to `ticks` more ticks; returns how many ran (0 once finished).
  std::uint32_t step(std::uint32_t ticks);
  bool finished() const { return emulation_.finished(); }
  std::uint32_t ticks_run() const { return emulation_.ticks_run(); }
  const TestSetup& setup() const { return setup_; }

  // The operator's controls, through the safety supervisor (they act at the next tick) and
  // the rig's E-stop chain (sampled at the next tick).
  void request_safety(SafetyCommand command) { emulation_.request_safety(command); }
  void set_emergency_stop(bool open) { emulation_.interlock_inputs().emergency_stop = open; }
  bool emergency_stop() const { return emulation_.interlock_inputs().emergency_stop; }
  const SafetySupervisor& safety() const { return emulation_.safety(); }
  const AdaptiveTracking& adaptation() const { return emulation_.adaptation(); }
  const InterlockOutputs& interlock_outputs() const { return emulation_.interlock_outputs(); }

  // What ran so far: the tick records and the reference solution x_ref(k) for every tick.
  const std::vector<TickRecord>& history() const { return emulation_.history(); }
  const std::vector<double>& reference() const { return reference_; }
  // The partitioned test's structural displacement at step k, x(k) (= x_d(k)): the tick at k-1
  // computed it.
  double rths_displacement(std::size_t k) const {
    return k ? double(emulation_.history()[k - 1].desired_displacement) : 0.0;
  }
  // Storey (DOF) j's numerical displacement at step k, x_j(k), with keep_storey_history; for the
  // actuated DOF it is rths_displacement(k).
  int storeys() const { return emulation_.storeys(); }
  double storey_displacement(std::size_t k, int storey) const {
    return k ? double(emulation_.storey_history()[(k - 1) * std::size_t(storeys()) + std::size_t(storey)]) : 0.0;
  }

  // The outcome of what ran (metrics, verdict); call once, when finished (or to cut it short).
  TestOutcome finish();

 private:
  // Fills outcome.noise_prediction (TestOutcome above) after the floor.
  void predict_noise(TestOutcome& outcome) const;

  const TestSetup& setup_;
  TestRunOptions options_;
  EmulationInputs inputs_;
  LockstepEmulation emulation_;
  std::vector<double> reference_;
  bool progress_ = false;
};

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
