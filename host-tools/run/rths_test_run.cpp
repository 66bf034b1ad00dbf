#include "host-tools/run/rths_test_run.hpp"

#include "host-tools/command_line/build_identity.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <unistd.h>

#include "host-tools/analysis/adaptive_equilibrium.hpp"
#include "host-tools/analysis/rig_plant.hpp"
#include "host-tools/design/reference_prefilter.hpp"
#include "host-tools/run/rths_error_prediction.hpp"
#include "host-tools/report/atomic_file.hpp"
#include "host-tools/report/gnuplot_plot.hpp"
#include "host-tools/run/mdof_reference_solution.hpp"
#include "host-tools/run/reference_solution.hpp"

namespace rths::host {
namespace {

void print_progress(std::uint32_t tick, std::uint32_t ticks, void*) {
  const int width = 40;
  const int filled = ticks ? static_cast<int>(width * static_cast<double>(tick) / ticks) : width;
  std::fprintf(stderr, "\r[%-*s] %5.1f%%", width, std::string(filled, '#').c_str(),
               ticks ? 100.0 * tick / ticks : 100.0);
  std::fflush(stderr);
}

bool finite(double value) { return std::isfinite(value); }

// The tick at k computes x(k+1): the structure's displacement at step k came from tick k-1.
std::vector<double> structure_displacements(const std::vector<TickRecord>& history) {
  std::vector<double> rths(history.size(), 0.0);
  for (std::size_t k = 1; k < history.size(); ++k) rths[k] = double(history[k - 1].desired_displacement);
  return rths;
}

// A trip's verdict names the supervisor's first cause and when it latched, so that a run (and
// each case of a sweep, whose "reason" column this is) says why it stopped without a second look
// at the history: "force_limit" and "divergence" call for different fixes.
void name_the_trip(StabilityVerdict& verdict, const EmulationResult& emulation, double period) {
  char text[120];
  if (emulation.first_trip_tick >= 0)
    std::snprintf(text, sizeof text, " (%s at t = %.3f s)", cause_name(emulation.trip_cause), double(emulation.first_trip_tick) * period);
  else
    std::snprintf(text, sizeof text, " (%s)", cause_name(emulation.trip_cause));
  verdict.reason += text;
}

// Where the first non-finite value of a run arose, or "" when every result is finite: the
// simulated plant, the numerical substructure, the reference solution, or a metric.
std::string non_finite_origin(const TestSetup& setup, const TestOutcome& outcome) {
  const double period = 1.0 / double(setup.rate_hz());
  char text[320];
  if (outcome.emulation.plant_diverged_tick >= 0) {
    std::snprintf(text, sizeof text,
                  "the simulated plant diverged at t = %.4f s (tick %lld): the %s actuator model's state is not finite "
                  "(check the rig's parameters and their units); its sensors then read as broken and the safety "
                  "supervisor tripped",
                  outcome.emulation.plant_diverged_tick * period, static_cast<long long>(outcome.emulation.plant_diverged_tick),
                  setup.rig.emulated.actuator_model == ActuatorModel::servo_hydraulic ? "servo-hydraulic" : "transfer-function");
    return text;
  }
  const std::vector<TickRecord>& history = outcome.emulation.history;
  for (std::size_t k = 0; k < history.size(); ++k) {
    if (!finite(double(history[k].desired_displacement))) {
      std::snprintf(text, sizeof text,
                    "the numerical substructure's displacement is not finite from t = %.4f s (tick %zu): check the "
                    "structure's mass, damping and stiffness",
                    k * period, k);
      return text;
    }
  }
  for (std::size_t k = 0; k < outcome.reference.size(); ++k) {
    if (!finite(outcome.reference[k])) {
      std::snprintf(text, sizeof text,
                    "the reference solution is not finite from t = %.4f s (tick %zu): check the structure's "
                    "parameters and the ground motion's scale",
                    k * period, k);
      return text;
    }
  }
  const RthsMetrics& m = outcome.metrics;
  const std::pair<const char*, double> metrics[] = {
      {"reference peak displacement", m.reference_peak},
      {"RTHS peak displacement", m.rths_peak},
      {"normalised RMS RTHS error", m.normalised_rms_rths_error},
      {"normalised peak RTHS error", m.normalised_peak_rths_error},
      {"RMS tracking error", m.rms_tracking_error},
      {"peak tracking error", m.peak_tracking_error},
      {"normalised RMS tracking error", m.normalised_rms_tracking_error},
      {"delay", m.delay_s},
  };
  for (const auto& [name, value] : metrics) {
    if (!finite(value)) {
      std::snprintf(text, sizeof text, "the %s is not finite (%g)", name, value);
      return text;
    }
  }
  return "";
}

std::string checksum_text(std::uint64_t checksum) {
  char text[24];
  std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(checksum));
  return text;
}

}  // namespace

EmulationInputs emulation_inputs(const TestSetup& setup) {
  EmulationInputs inputs{};
  inputs.rig = setup.rig.firmware;
  inputs.emulated_rig = setup.rig.emulated;
  inputs.structure = setup.structure;
  inputs.coefficients = setup.coefficients;
  inputs.controller_arithmetic = setup.controller_arithmetic;
  inputs.ground_acceleration = setup.ground_acceleration.data();
  inputs.ground_samples = ground_samples_used(setup);
  inputs.ticks = setup.ticks;
  inputs.keep_history = false;
  return inputs;
}

std::vector<double> reference_of(const TestSetup& setup) {
  const double period = 1.0 / double(setup.rate_hz());
  return setup.mdof ? reference_displacement(*setup.mdof, setup.ground_acceleration, period, setup.ticks)
                    : reference_displacement(setup.partition, setup.ground_acceleration, period, setup.ticks);
}

SteppableTestRun::SteppableTestRun(const TestSetup& setup, const TestRunOptions& options)
    : setup_(setup), options_(options), inputs_(emulation_inputs(setup)) {
  reference_ = reference_of(setup);
  double reference_peak = 0;
  for (double value : reference_) reference_peak = std::max(reference_peak, std::fabs(value));

  inputs_.keep_history = true;
  inputs_.keep_storey_history = options.keep_storey_history;
  inputs_.abort_displacement = options.abort_ratio > 0 ? options.abort_ratio * reference_peak : 0.0;
  inputs_.stop_ticks_after_trip = 2 * setup.rate_hz();  // keep 2 s after a trip: the hold is visible
  inputs_.pacer = options.pacer;
  progress_ = options.show_progress && isatty(STDERR_FILENO);
  if (progress_) inputs_.progress = print_progress;
  const Status status = emulation_.configure(inputs_);
  if (status != Status::ok)
    throw std::runtime_error(setup.file + ": the firmware refused the configuration: " + describe(status));
}

SteppableTestRun::~SteppableTestRun() = default;

std::uint32_t SteppableTestRun::step(std::uint32_t ticks) { return emulation_.run(ticks); }

TestOutcome SteppableTestRun::finish() {
  if (progress_) std::fprintf(stderr, "\r%*s\r", 50, "");
  const double period = 1.0 / double(setup_.rate_hz());
  TestOutcome outcome;
  outcome.emulation = emulation_.take_result();
  outcome.reference = std::move(reference_);
  const std::vector<TickRecord>& history = outcome.emulation.history;
  const std::size_t count = history.size();
  outcome.rths = structure_displacements(history);
  outcome.desired = outcome.rths;
  outcome.measured.assign(count, 0.0);
  for (std::size_t k = 0; k < count; ++k) outcome.measured[k] = double(history[k].measured_displacement);
  outcome.reference.resize(count);
  outcome.metrics = compute_rths_metrics(outcome.rths, outcome.reference, outcome.desired, outcome.measured, period);
  // A non-finite value is never a result: say where it arose instead.
  const std::string non_finite = non_finite_origin(setup_, outcome);
  if (!non_finite.empty()) throw std::runtime_error(setup_.file + ": no result: " + non_finite);
  const bool tripped = outcome.emulation.summary.final_safety_state != SafetyState::running;
  const SensorModel& sensors = setup_.rig.emulated.sensors;
  StabilityCriteria criteria;
  criteria.displacement_noise_rms = sensors.displacement_noise_rms;
  outcome.verdict = judge_stability(outcome.rths, outcome.reference, setup_.ground_acceleration.size(), period, tripped,
                                    outcome.emulation.aborted, criteria);
  if (tripped && outcome.emulation.trip_cause != TripCause::none) name_the_trip(outcome.verdict, outcome.emulation, period);
  if (growth_may_be_noise(outcome.verdict, criteria) && (sensors.displacement_noise_rms > 0 || sensors.force_noise_rms > 0)) {
    // The same test with the sensor noise alone (same seed, no ground motion): what the tail's
    // level would be without any response to the record.
    const std::vector<double> still(setup_.ground_acceleration.size(), 0.0);
    EmulationInputs noise_only = emulation_inputs(setup_);
    noise_only.ground_acceleration = still.data();
    noise_only.keep_history = true;
    noise_only.ticks = static_cast<std::uint32_t>(count);
    const EmulationResult noise_run = run_lockstep_emulation(noise_only);
    if (noise_run.status == Status::ok && noise_run.plant_diverged_tick < 0)
      judge_against_noise_floor(outcome.verdict, structure_displacements(noise_run.history), period, criteria);
  }
  if (!options_.keep_history) outcome.emulation.history.clear();
  if (!setup_.mdof && setup_.structure.integrator == Integrator::chen_ricles && count > 0) {
    outcome.has_floor = true;
    outcome.floor_normalised_rms_rths_error = one_tick_floor_error(setup_.partition, setup_.ground_acceleration, period, count);
    if (options_.predict_noise) predict_noise(outcome);
  }
  if (options_.noise_free_companion && (sensors.displacement_noise_rms > 0 || sensors.force_noise_rms > 0)) {
    TestSetup quiet = setup_;
    quiet.rig.emulated.sensors.displacement_noise_rms = 0;
    quiet.rig.emulated.sensors.force_noise_rms = 0;
    TestRunOptions quiet_options = options_;
    quiet_options.noise_free_companion = false;
    quiet_options.keep_history = false;
    quiet_options.show_progress = false;
    // The companion is analysis, not the test: it runs in lockstep virtual time. Paced, it
    // doubled a paced run's wall time, its start reset the pacer's statistics (rths run then
    // printed the companion's pacing as the test's), and a late wake-up of the shared machine
    // could trip it on missed_ticks and so report a noise-free error of a tripped run.
    quiet_options.pacer = nullptr;
    const TestOutcome companion = run_test(quiet, quiet_options);
    outcome.has_noise_free = true;
    outcome.has_noise_free_prediction = companion.has_noise_prediction;
    outcome.noise_free_prediction = companion.noise_prediction;
    outcome.noise_free_metrics = companion.metrics;
    outcome.noise_free_stable = companion.verdict.stable;
  }
  return outcome;
}

void SteppableTestRun::predict_noise(TestOutcome& outcome) const {
  if (setup_.rig.emulated.actuator_model == ActuatorModel::csi) return;  // no linear model of it here
  const SensorModel& sensors = setup_.rig.emulated.sensors;
  const double period = 1.0 / double(setup_.rate_hz());
  try {
    const PlantPolynomials polynomials = rig_plant(setup_.rig, setup_.file);
    const StateSpace plant = realise(polynomials.numerator, polynomials.denominator);
    CoefficientImage image = setup_.coefficients;
    const AdaptationOutcome& stage = outcome.emulation.adaptation;
    const ModeWeighting band = mode_band_of(image, setup_.partition.reference_frequency_hz, period);
    if (stage.enabled && stage.min_amplitude == stage.max_amplitude && stage.min_lead_ticks == stage.max_lead_ticks &&
        stage.min_mode_amplitude == stage.max_mode_amplitude && stage.min_mode_lead_ticks == stage.max_mode_lead_ticks) {
      // The stage never stepped (the noise gate held it): it was this all along.
      image = stage.mode_band ? with_frozen_mode_band(image, stage.amplitude, stage.lead_ticks, stage.mode_amplitude,
                                                      stage.mode_lead_ticks, band)
                              : with_frozen_adaptation(image, stage.amplitude, stage.lead_ticks);
    } else if (image.flags & kFlagAdaptiveTracking) {
      // The stage at the equilibrium of its fit on this test's reference, as rths analyze takes
      // it (its final values in the run are those of the record's quiet tail, not of the test).
      const StateSpace tracking = tracking_transfer(plant, image, sensors.io_latency_ticks);
      const std::vector<double> desired(outcome.reference.begin() + 1, outcome.reference.end());  // x_d(k+1) at tick k
      const AdaptiveEquilibrium e = adaptive_equilibrium(
          tracking, desired, image.adaptation, mode_weighting(setup_.partition.reference_frequency_hz, period), band);
      image = with_frozen_equilibrium(image, e, band);
    }
    const LoopNoisePrediction p = predict_loop_noise(setup_.partition, plant, image, sensors.io_latency_ticks, sensors,
                                                     setup_.ground_acceleration, outcome.rths.size(),
                                                     outcome.metrics.reference_peak, setup_.rig.firmware.dac_noise_shaping);
    if (!std::isfinite(p.with_noise_normalised_rms_rths_error)) return;  // never a result
    outcome.noise_prediction = p;
    outcome.has_noise_prediction = true;
  } catch (const std::exception&) {
    // No prediction, and the run's own result stands: the linear loop is unstable (no steady
    // noise level to predict), or the rig's linear model is not finite (a rig the emulation
    // runs but whose linearisation overflows, e.g. a bulk modulus of 1e-300).
  }
}

TestOutcome run_test(const TestSetup& setup, const TestRunOptions& options) {
  SteppableTestRun run(setup, options);
  run.step(setup.ticks);
  return run.finish();
}

std::vector<std::string> write_test_outputs(const TestSetup& setup, const TestOutcome& outcome,
                                            const std::string& directory, bool plots) {
  std::filesystem::create_directories(directory);
  const std::string csv = directory + "/history.csv";
  {
    AtomicFile out(csv);
    out << "time_s,ground_acceleration,reference_displacement,rths_displacement,desired_displacement,"
           "measured_displacement,filtered_displacement,measured_force,command,dac_counts,safety_state,"
           "true_displacement,rths_error,tracking_error\n";
    const std::vector<TickRecord>& history = outcome.emulation.history;
    char line[512];
    for (std::size_t k = 0; k < history.size(); ++k) {
      const TickRecord& r = history[k];
      std::snprintf(line, sizeof line, "%.6f,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%d,%d,%.9g,%.9g,%.9g\n",
                    k / double(setup.rate_hz()), double(r.ground_acceleration), outcome.reference[k], outcome.rths[k],
                    outcome.desired[k], double(r.measured_displacement), double(r.filtered_displacement),
                    double(r.measured_force), double(r.command), static_cast<int>(r.dac_counts),
                    static_cast<int>(r.safety_state), outcome.emulation.true_displacement[k],
                    outcome.rths[k] - outcome.reference[k], outcome.measured[k] - outcome.desired[k]);
      out << line;
    }
    out.commit();
  }
  write_file_atomically(directory + "/summary.json", summary_json(setup, outcome).dump(2) + "\n");

  std::vector<std::string> written;
  if (!plots) return written;
  const std::string title = setup.name + " — " + setup.controller_description;
  PlotRequest displacement{csv, directory + "/displacement.png", title, "time (s)", "displacement",
                           {{1, 3, "reference"}, {1, 4, "RTHS"}, {1, 6, "measured (LVDT)"}}};
  PlotRequest error{csv, directory + "/errors.png", title, "time (s)", "error",
                    {{1, 13, "RTHS error (x - x_ref)"}, {1, 14, "tracking error (x_m - x_d)"}}};
  PlotRequest force{csv, directory + "/force.png", title, "measured displacement", "measured force",
                    {{6, 8, "load cell vs LVDT", "lines"}}};
  PlotRequest command{csv, directory + "/command.png", title, "time (s)", "actuator command",
                      {{1, 9, "command x_c"}, {1, 5, "desired x_d"}}};
  AtomicFile report(directory + "/report.md");
  report << "# " << setup.name << "\n\nTest file: `" << setup.file << "`. Run on the host-emulation board in lockstep "
         << "virtual time (`rths run`) by " << rths_version_line() << ".\n\n```\n" << summary_text(setup, outcome) << "```\n\n";
  for (const PlotRequest& request : {displacement, error, force, command}) {
    plot(request);
    written.push_back(request.png_path);
    const std::string file = std::filesystem::path(request.png_path).filename().string();
    report << "![" << file << "](" << file << ")\n\n";
  }
  report << "Time histories: `history.csv`; metrics: `summary.json`.\n";
  report.commit();
  return written;
}

nlohmann::json summary_json(const TestSetup& setup, const TestOutcome& outcome) {
  const RthsMetrics& m = outcome.metrics;
  const RunSummary& s = outcome.emulation.summary;
  nlohmann::json summary = {
      {"rths_version", rths_version()},
      {"rths_commit", rths_commit()},
      {"test", setup.name},
      {"test_file", setup.file},
      {"controller", setup.controller_description},
      {"strategy", setup.coefficients.strategy},
      {"reference_frequency_hz", setup.partition.reference_frequency_hz},
      {"ground_motion", setup.ground_motion_file},
      {"ground_motion_scale", setup.ground_motion_scale},
      {"ticks_requested", setup.ticks},
      {"ticks_run", outcome.emulation.ticks_run},
      // null when there was not enough signal to judge ("verdict" says so).
      {"stable", outcome.verdict.enough_signal ? nlohmann::json(outcome.verdict.stable) : nlohmann::json(nullptr)},
      {"verdict", verdict_word(outcome.verdict)},
      {"instability_reason", outcome.verdict.reason},
      {"diverging_at_s", outcome.verdict.diverging_at_s},
      {"tail_growth_ratio", outcome.verdict.tail_growth_ratio},
      {"safety_state", s.final_safety_state == SafetyState::running ? "running" : "tripped"},
      {"trip_cause", cause_name(outcome.emulation.trip_cause)},  // "none" when the supervisor never tripped
      {"reference_peak_displacement", m.reference_peak},
      {"rths_peak_displacement", m.rths_peak},
      {"normalised_rms_rths_error", m.normalised_rms_rths_error},
      {"normalised_peak_rths_error", m.normalised_peak_rths_error},
      {"rms_tracking_error", m.rms_tracking_error},
      {"peak_tracking_error", m.peak_tracking_error},
      {"normalised_rms_tracking_error", m.normalised_rms_tracking_error},
      {"delay_s", m.delay_s},
      {"rms_rths_error_over_reference_std", m.rms_rths_error_over_reference_std},
      {"rms_tracking_error_over_desired_std", m.rms_tracking_error_over_desired_std},
      {"normalised_peak_tracking_error", m.normalised_peak_tracking_error},
      {"cross_spectrum_delay_s", m.cross_spectrum_delay_s},
      {"cross_spectrum_band_hz", {m.cross_spectrum_band_low_hz, m.cross_spectrum_band_high_hz}},
      {"peak_measured_force", s.peak_measured_force},
      {"peak_command", s.peak_command},
      {"history_checksum", checksum_text(s.checksum)},
  };
  if (outcome.has_noise_free) {
    const RthsMetrics& q = outcome.noise_free_metrics;
    summary["noise_free"] = {{"stable", outcome.noise_free_stable},
                             {"normalised_rms_rths_error", q.normalised_rms_rths_error},
                             {"normalised_peak_rths_error", q.normalised_peak_rths_error},
                             {"rms_rths_error_over_reference_std", q.rms_rths_error_over_reference_std},
                             {"rms_tracking_error", q.rms_tracking_error},
                             {"rms_tracking_error_over_desired_std", q.rms_tracking_error_over_desired_std},
                             {"peak_tracking_error", q.peak_tracking_error},
                             {"delay_s", q.delay_s},
                             {"cross_spectrum_delay_s", q.cross_spectrum_delay_s}};
    if (outcome.has_noise_free_prediction) {
      const LoopNoisePrediction& p = outcome.noise_free_prediction;
      summary["noise_free"]["predicted"] = {
          {"linear_loop_normalised_rms_rths_error", p.linear_normalised_rms_rths_error},
          {"converter_rounding_normalised_rms_rths_error", p.rounding_normalised_rms_rths_error},
          {"without_noise_normalised_rms_rths_error", p.without_noise_normalised_rms_rths_error}};
    }
  }
  const AdaptationOutcome& a = outcome.emulation.adaptation;
  if (a.enabled)
    summary["adaptation"] = {{"amplitude", a.amplitude},         {"lead_ticks", a.lead_ticks},
                             {"min_amplitude", a.min_amplitude}, {"max_amplitude", a.max_amplitude},
                             {"min_lead_ticks", a.min_lead_ticks}, {"max_lead_ticks", a.max_lead_ticks},
                             {"bound_hits", a.bound_hits},       {"fallen_back", a.fallen_back},
                             {"fit_weighted_at_mode_hz", a.mode_weighted_hz}};
  if (a.enabled && a.mode_band)
    summary["adaptation"]["mode_band"] = {{"amplitude", a.mode_amplitude},         {"lead_ticks", a.mode_lead_ticks},
                                          {"min_amplitude", a.min_mode_amplitude}, {"max_amplitude", a.max_mode_amplitude},
                                          {"min_lead_ticks", a.min_mode_lead_ticks}, {"max_lead_ticks", a.max_mode_lead_ticks},
                                          {"band_pass_damping", kModeBandDamping}};
  if (outcome.has_noise_prediction) {
    const LoopNoisePrediction& p = outcome.noise_prediction;
    // Of this run (with its sensor noise, if any); "noise_free" below has its companion's.
    summary["predicted"] = {
        {"linear_loop_normalised_rms_rths_error", p.linear_normalised_rms_rths_error},
        {"converter_rounding_normalised_rms_rths_error", p.rounding_normalised_rms_rths_error},
        {"sensor_noise_normalised_rms_rths_error", p.sensor_noise_normalised_rms_rths_error},
        {"without_noise_normalised_rms_rths_error", p.without_noise_normalised_rms_rths_error},
        {"with_noise_normalised_rms_rths_error", p.with_noise_normalised_rms_rths_error},
        {"rms_displacement_from", {{"command_dac_rounding", p.command_rounding_rms},
                                   {"displacement_adc_rounding", p.displacement_rounding_rms},
                                   {"force_adc_rounding", p.force_rounding_rms},
                                   {"displacement_sensor_noise", p.displacement_noise_rms},
                                   {"force_sensor_noise", p.force_noise_rms}}},
        {"what", "the tick-exact linear loop (a stage frozen as it stood if it never stepped, else at its equilibrium for "
                 "this test, as rths analyze takes it) "
                 "driven by the record, and each converter's rounding (one count, uniform) and each sensor's noise as white "
                 "noise through it; the parts add in quadrature"}};
  }
  if (outcome.has_floor)
    summary["one_tick_floor"] = {{"normalised_rms_rths_error", outcome.floor_normalised_rms_rths_error},
                                 {"what", "a perfect actuator reaching x_d(k+1) exactly one tick later (same test)"}};
  return summary;
}

std::string summary_text(const TestSetup& setup, const TestOutcome& outcome) {
  const RthsMetrics& m = outcome.metrics;
  const RunSummary& s = outcome.emulation.summary;
  char text[2048];
  std::snprintf(
      text, sizeof text,
      "test: %s\n"
      "structure: w = %.3f Hz, Mn = %.6g, Cn = %.6g, Kn = %.6g; Me = %.6g, Ce = %.6g, Ke = %.6g\n"
      "controller: %s\n"
      "ground motion: %s x %.4g\n"
      "ticks: %u of %u (%.3f s at %u Hz)\n"
      "verdict: %s%s%s\n"
      "reference peak displacement: %.6g\n"
      "RTHS peak displacement: %.6g\n"
      "normalised RMS RTHS error: %.4g\n"
      "normalised peak RTHS error: %.4g\n"
      "RMS tracking error: %.4g (normalised %.4g)\n"
      "peak tracking error: %.4g\n"
      "delay (cross-correlation): %.3f ms\n"
      "RMS errors over the signal's std: RTHS %.4g, tracking %.4g; peak tracking error / desired peak %.4g\n"
      "delay (in-band cross-spectrum phase, %.3g-%.3g Hz): %.3f ms\n"
      "peak measured force: %.4g\n"
      "peak command: %.6g\n"
      "safety: %s\n"
      "history checksum: %016llx\n",
      setup.name.c_str(), setup.partition.reference_frequency_hz, setup.partition.numerical_mass,
      setup.partition.numerical_damping, setup.partition.numerical_stiffness, setup.partition.physical_mass,
      setup.partition.physical_damping, setup.partition.physical_stiffness, setup.controller_description.c_str(),
      setup.ground_motion_file.c_str(), setup.ground_motion_scale, outcome.emulation.ticks_run, setup.ticks,
      outcome.emulation.ticks_run / double(setup.rate_hz()), setup.rate_hz(), verdict_word(outcome.verdict),
      outcome.verdict.reason.empty() ? "" : ": ", outcome.verdict.reason.c_str(), m.reference_peak, m.rths_peak,
      m.normalised_rms_rths_error, m.normalised_peak_rths_error, m.rms_tracking_error, m.normalised_rms_tracking_error,
      m.peak_tracking_error, 1e3 * m.delay_s, m.rms_rths_error_over_reference_std, m.rms_tracking_error_over_desired_std,
      m.normalised_peak_tracking_error, m.cross_spectrum_band_low_hz, m.cross_spectrum_band_high_hz, 1e3 * m.cross_spectrum_delay_s,
      s.peak_measured_force, s.peak_command,
      s.final_safety_state == SafetyState::running ? "running" : "tripped",
      static_cast<unsigned long long>(s.checksum));
  std::string result = text;
  if (outcome.has_noise_free) {
    const RthsMetrics& q = outcome.noise_free_metrics;
    std::snprintf(text, sizeof text,
                  "without sensor noise (same test, noise off): %s; normalised RMS RTHS error %.4g (noisy %.4g), "
                  "RMS tracking error %.4g (noisy %.4g), delay %.3f ms (noisy %.3f)\n",
                  outcome.noise_free_stable ? "stable" : "UNSTABLE", q.normalised_rms_rths_error, m.normalised_rms_rths_error,
                  q.rms_tracking_error, m.rms_tracking_error, 1e3 * q.cross_spectrum_delay_s, 1e3 * m.cross_spectrum_delay_s);
    result += text;
  }
  if (outcome.has_floor) {
    std::snprintf(text, sizeof text,
                  "floor of the tick (a perfect actuator reaching x_d(k+1) exactly one tick later, same test): "
                  "normalised RMS RTHS error %.4g (achieved %.4g%s)\n",
                  outcome.floor_normalised_rms_rths_error,
                  outcome.has_noise_free ? outcome.noise_free_metrics.normalised_rms_rths_error : m.normalised_rms_rths_error,
                  outcome.has_noise_free ? " without noise" : "");
    result += text;
  }
  const double peak = m.reference_peak;
  if (const LoopNoisePrediction* p = outcome.prediction_without_noise()) {
    const ConverterSteps steps = converter_steps(setup.rig.emulated.sensors);
    std::snprintf(text, sizeof text,
                  "predicted by the linear loop (white rounding of one count, white sensor noise; in quadrature): "
                  "the loop %.4g; the converters' rounding %.3g (DAC %.3g%s, displacement ADC %.3g, force ADC %.3g; the "
                  "reference peak is %.1f DAC counts); without noise %.4g (achieved %.4g)\n",
                  p->linear_normalised_rms_rths_error, p->rounding_normalised_rms_rths_error, p->command_rounding_rms / peak,
                  setup.rig.firmware.dac_noise_shaping ? " noise-shaped" : "",
                  p->displacement_rounding_rms / peak, p->force_rounding_rms / peak, peak / steps.command,
                  p->without_noise_normalised_rms_rths_error,
                  outcome.has_noise_free ? outcome.noise_free_metrics.normalised_rms_rths_error : m.normalised_rms_rths_error);
    result += text;
  }
  if (outcome.has_noise_prediction && outcome.noise_prediction.sensor_noise_normalised_rms_rths_error > 0) {
    const LoopNoisePrediction& p = outcome.noise_prediction;
    std::snprintf(text, sizeof text,
                  "  the sensors' noise %.3g (LVDT %.3g, load cell %.3g); with noise %.4g (achieved %.4g)\n",
                  p.sensor_noise_normalised_rms_rths_error, p.displacement_noise_rms / peak, p.force_noise_rms / peak,
                  p.with_noise_normalised_rms_rths_error, m.normalised_rms_rths_error);
    result += text;
  }
  const AdaptationOutcome& a = outcome.emulation.adaptation;
  if (a.enabled) {
    char mode_text[64];
    if (a.mode_band)
      std::snprintf(mode_text, sizeof mode_text, "split: plain fit, and the band at the mode, %.3g Hz", a.mode_weighted_hz);
    else if (a.mode_weighted_hz > 0)
      std::snprintf(mode_text, sizeof mode_text, "fit weighted at the structure's mode, %.3g Hz", a.mode_weighted_hz);
    else
      std::snprintf(mode_text, sizeof mode_text, "plain fit: no mode frequency given");
    std::snprintf(text, sizeof text,
                  "adaptive tracking: amplitude %.4f, lead %.3f ticks at the end (ranges %.4f..%.4f, %.3f..%.3f ticks; "
                  "%u steps clamped at a bound; %s)%s\n",
                  a.amplitude, a.lead_ticks, a.min_amplitude, a.max_amplitude, a.min_lead_ticks, a.max_lead_ticks,
                  a.bound_hits, mode_text, a.fallen_back ? "; FELL BACK to the linear design (one-tick error above half the signal)" : "");
    result += text;
    if (a.mode_band) {
      std::snprintf(text, sizeof text,
                    "  the mode band's pair: amplitude %.4f, lead %.3f ticks at the end (ranges %.4f..%.4f, %.3f..%.3f ticks)\n",
                    a.mode_amplitude, a.mode_lead_ticks, a.min_mode_amplitude, a.max_mode_amplitude, a.min_mode_lead_ticks,
                    a.max_mode_lead_ticks);
      result += text;
    }
  }
  return result;
}

}  // namespace rths::host
