#include "host-tools/sweep/sweep_command.hpp"

#include <algorithm>
#include <CLI/CLI.hpp>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <memory>
#include <sstream>
#include <thread>

#include "host-tools/command_line/build_identity.hpp"
#include "host-tools/command_line/out_directory.hpp"
#include "host-tools/config/test_file.hpp"
#include "host-tools/report/atomic_file.hpp"
#include "host-tools/report/csv_field.hpp"
#include "host-tools/run/rths_error_prediction.hpp"
#include "host-tools/report/gnuplot_plot.hpp"
#include "host-tools/report/output_directory.hpp"
#include "host-tools/run/reference_solution.hpp"
#include "host-tools/run/rths_test_run.hpp"
#include "host-tools/sweep/monte_carlo.hpp"
#include "host-tools/sweep/sweep_file.hpp"

namespace rths::host {
namespace {

struct CaseResult {
  std::vector<std::size_t> indices;
  TestSetup setup;
  TestOutcome outcome;
  std::string error;
};

// Scales a case's ground motion so the reference structure's peak spring force in the physical
// part equals the target, capped at max_scale.
void apply_intensity(const SweepPlan& plan, TestSetup& setup) {
  if (plan.reference_peak_force <= 0) return;
  const std::vector<double> reference =
      reference_of(setup);
  double peak = 0;
  for (double value : reference) peak = std::max(peak, std::fabs(value));
  const double peak_force = peak * setup.partition.physical_stiffness;
  if (!(peak_force > 0)) return;
  const double new_scale = std::min(plan.max_scale, setup.ground_motion_scale * plan.reference_peak_force / peak_force);
  const double factor = new_scale / setup.ground_motion_scale;
  for (double& value : setup.ground_acceleration) value *= factor;
  setup.ground_motion_scale = new_scale;
}

std::string number_text(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.6g", value);
  return text;
}

std::string optional_text(double value) { return std::isfinite(value) ? number_text(value) : std::string(); }

double metric_of(const CaseResult& result, const std::string& metric) {
  const RthsMetrics& m = result.outcome.metrics;
  // The floor and the noise-free companion do not depend on the noisy run's verdict.
  if (metric == "one_tick_floor") return result.outcome.has_floor ? result.outcome.floor_normalised_rms_rths_error : NAN;
  // The rounding and the error without noise: of the noise-free companion when there is one
  // (its stage may move where the noisy run's is gated); the noise's parts: of this run.
  const LoopNoisePrediction* quiet = result.outcome.prediction_without_noise();
  const LoopNoisePrediction& p = result.outcome.noise_prediction;
  const bool predicted = result.outcome.has_noise_prediction;
  if (metric == "converter_rounding") return quiet ? quiet->rounding_normalised_rms_rths_error : NAN;
  if (metric == "predicted_without_noise") return quiet ? quiet->without_noise_normalised_rms_rths_error : NAN;
  if (metric == "sensor_noise") return predicted ? p.sensor_noise_normalised_rms_rths_error : NAN;
  if (metric == "predicted_with_noise") return predicted ? p.with_noise_normalised_rms_rths_error : NAN;
  if (metric == "noise_free_normalised_rms_rths_error")
    return result.outcome.has_noise_free && result.outcome.noise_free_stable ? result.outcome.noise_free_metrics.normalised_rms_rths_error
                                                                             : NAN;
  if (!result.outcome.verdict.enough_signal) return NAN;  // neither stable nor unstable
  if (metric == "stable") return result.outcome.verdict.stable ? 1.0 : 0.0;
  if (!result.outcome.verdict.stable) return NAN;  // an unstable case has no accuracy to plot
  if (metric == "normalised_rms_rths_error") return m.normalised_rms_rths_error;
  if (metric == "normalised_rms_tracking_error") return m.normalised_rms_tracking_error;
  if (metric == "rms_tracking_error") return m.rms_tracking_error;
  if (metric == "delay_ms") return 1e3 * m.delay_s;
  return NAN;
}

// A Monte Carlo sweep: every draw's test is parsed (and so checked) before any runs, then parsed
// again and run on the worker threads, keeping only its metrics: N copies of the ground motion
// and the reference would cost N times their memory.
int run_monte_carlo(const SweepPlan& plan, const std::string& out_directory, bool plots) {
  const std::size_t count = plan.axes[0].values.size();
  std::vector<MonteCarloDraw> draws(count);
  std::vector<std::string> errors(count);
  const unsigned threads = std::max(1u, std::min(2u, std::thread::hardware_concurrency()));
  const auto parallel = [&](const std::function<void(std::size_t)>& job) {
    std::atomic<std::size_t> next{0};
    std::vector<std::thread> pool;
    for (unsigned t = 0; t < threads; ++t)
      pool.emplace_back([&] {
        for (std::size_t i = next++; i < count; i = next++) job(i);
      });
    for (std::thread& thread : pool) thread.join();
  };
  const auto setup_of = [&](std::size_t i) {
    TestSetup setup = parse_test(sweep_case(plan, {i}), plan.base_test_file);
    apply_intensity(plan, setup);
    return setup;
  };
  parallel([&](std::size_t i) {
    try {
      setup_of(i);
    } catch (const std::exception& error) {
      errors[i] = error.what();
    }
  });
  for (std::size_t i = 0; i < count; ++i)
    if (!errors[i].empty()) throw std::runtime_error(plan.file + " (draw " + std::to_string(i + 1) + "): " + errors[i]);
  parallel([&](std::size_t i) {
    try {
      TestRunOptions options;
      options.keep_history = false;
      const TestOutcome outcome = run_test(setup_of(i), options);
      draws[i] = {outcome.verdict.stable, outcome.verdict.reason, outcome.metrics};
    } catch (const std::exception& error) {
      errors[i] = error.what();
    }
  });
  for (std::size_t i = 0; i < count; ++i)
    if (!errors[i].empty()) throw std::runtime_error(plan.file + " (draw " + std::to_string(i + 1) + "): " + errors[i]);
  std::cout << write_monte_carlo_outputs(plan, draws, out_directory, plots);
  std::cout << "report: " << out_directory << "/report.md\ndraws: " << out_directory << "/draws.csv\n";
  return 0;
}

}  // namespace

namespace {

struct SweepArguments {
  std::string sweep_file, out_directory;
  bool plots = true;
  bool force = false;  // --force: clear an output folder holding an earlier sweep's results
  bool json = false;
};

int sweep(const SweepArguments& arguments);

}  // namespace

SubcommandAction add_sweep_subcommand(CLI::App& rths) {
  auto arguments = std::make_shared<SweepArguments>();
  CLI::App* sweep_app = rths.add_subcommand("sweep", "a matrix of RTHS tests in host emulation with a Markdown report (examples/sweeps/)");
  sweep_app->add_option("SWEEP.json", arguments->sweep_file, "the sweep file")->required();
  add_out_option(*sweep_app, arguments->out_directory, "the results, plots and report");
  sweep_app->add_flag("--no-plots", "no PNG plots");
  sweep_app->add_flag("--force", arguments->force,
                      "clear an output folder that holds an earlier sweep's results (only results are ever removed)");
  sweep_app->add_flag("--json", arguments->json, "print every case's verdict and metrics as JSON (for scripts) instead of text");
  return [arguments, sweep_app] {
    arguments->plots = sweep_app->count("--no-plots") == 0;
    return sweep(*arguments);
  };
}

int sweep_command(const std::vector<std::string>& arguments) { return run_single_subcommand(add_sweep_subcommand, arguments); }

namespace {

int sweep(const SweepArguments& arguments) {
  const std::string& sweep_file = arguments.sweep_file;
  const std::string out_directory = out_directory_for(arguments.out_directory, sweep_file);
  const bool plots = arguments.plots;
  const bool force = arguments.force;
  const SweepPlan plan = read_sweep_file(sweep_file);
  if (plan.monte_carlo) {
    if (arguments.json)
      throw std::runtime_error(sweep_file + ": --json is not available for a Monte Carlo sweep; its draws are in --out (draws.csv)");
    prepare_output_directory(out_directory, force);  // refused unless --force, as a matrix sweep's
    return run_monte_carlo(plan, out_directory, plots);
  }

  // Build and check every case before running any: a bad value in case 57 must not cost the
  // first 56 runs.
  std::vector<CaseResult> results;
  const std::size_t first_count = plan.axes[0].values.size();
  const std::size_t second_count = plan.axes.size() > 1 ? plan.axes[1].values.size() : 1;
  for (std::size_t j = 0; j < second_count; ++j) {
    for (std::size_t i = 0; i < first_count; ++i) {
      CaseResult result;
      result.indices = plan.axes.size() > 1 ? std::vector<std::size_t>{i, j} : std::vector<std::size_t>{i};
      result.setup = parse_sweep_case(plan, result.indices);
      apply_intensity(plan, result.setup);
      results.push_back(std::move(result));
    }
  }

  // The output folder is checked before any case runs too.
  prepare_output_directory(out_directory, force);

  std::atomic<std::size_t> next{0};
  auto worker = [&] {
    for (std::size_t index = next++; index < results.size(); index = next++) {
      TestRunOptions options;
      options.keep_history = false;
      options.noise_free_companion = plan.noise_free_companion;
      options.predict_noise = true;
      try {
        results[index].outcome = run_test(results[index].setup, options);
      } catch (const std::exception& error) {
        results[index].error = error.what();
      }
    }
  };
  const unsigned threads = std::max(1u, std::min(2u, std::thread::hardware_concurrency()));
  std::vector<std::thread> pool;
  for (unsigned t = 0; t < threads; ++t) pool.emplace_back(worker);
  for (std::thread& thread : pool) thread.join();
  for (const CaseResult& result : results)
    if (!result.error.empty()) throw std::runtime_error(result.setup.name + ": " + result.error);

  {
    AtomicFile csv(out_directory + "/results.csv");
    csv << csv_field(plan.axes[0].name);
    if (plan.axes.size() > 1) csv << "," << csv_field(plan.axes[1].name);
    csv << ",stable,reason,ground_motion_scale,reference_peak_displacement,normalised_rms_rths_error,"
           "normalised_peak_rths_error,rms_tracking_error,normalised_rms_tracking_error,delay_ms,peak_measured_force,"
           "noise_free_normalised_rms_rths_error,one_tick_floor,converter_rounding,sensor_noise,predicted_without_noise,"
           "predicted_with_noise\n";
    for (const CaseResult& r : results) {
      csv << csv_field(plan.axes[0].labels[r.indices[0]]);
      if (plan.axes.size() > 1) csv << "," << csv_field(plan.axes[1].labels[r.indices[1]]);
      const RthsMetrics& m = r.outcome.metrics;
      // stable: 1, 0, or empty when there was not enough signal to judge (the reason says so).
      csv << "," << (r.outcome.verdict.enough_signal ? (r.outcome.verdict.stable ? "1" : "0") : "") << ","
          << csv_field(r.outcome.verdict.reason) << ","
          << number_text(r.setup.ground_motion_scale) << "," << number_text(m.reference_peak) << ","
          << number_text(m.normalised_rms_rths_error) << "," << number_text(m.normalised_peak_rths_error) << ","
          << number_text(m.rms_tracking_error) << "," << number_text(m.normalised_rms_tracking_error) << ","
          << number_text(1e3 * m.delay_s) << "," << number_text(r.outcome.emulation.summary.peak_measured_force) << ","
          // empty: no noise-free companion (or it was unstable), or no floor (not a 1-DOF Chen-Ricles test)
          << optional_text(metric_of(r, "noise_free_normalised_rms_rths_error")) << ","
          << optional_text(metric_of(r, "one_tick_floor")) << ","
          // empty: no linear model of the loop (csi rig, MDOF, or the linear loop unstable)
          << optional_text(metric_of(r, "converter_rounding")) << "," << optional_text(metric_of(r, "sensor_noise")) << ","
          << optional_text(metric_of(r, "predicted_without_noise")) << ","
          << optional_text(metric_of(r, "predicted_with_noise")) << "\n";
    }
    csv.commit();
  }

  // Stability limit of each series: the last value of the first axis before the first unstable
  // case (the axis is taken in the order given, which for w is ascending).
  std::ostringstream report;
  report << "# " << plan.name << "\n\nSweep file: `" << plan.file << "`; base test: `" << plan.base_test_file
         << "`.\nAll cases run on the host-emulation board in lockstep virtual time (`rths sweep`) by "
         << rths_version_line() << ".\n";
  for (auto it = plan.settings.begin(); it != plan.settings.end(); ++it)
    report << "Set for every case: `" << it.key() << "` = `" << it.value().dump() << "`.\n";
  if (plan.reference_peak_force > 0)
    report << "Intensity: each case's record scaled so that the reference's peak spring force in the specimen is "
           << plan.reference_peak_force << ", scale at most " << plan.max_scale << ".\n";
  for (const SweepAxis& axis : plan.axes)
    if (!axis.descriptions.empty()) {
      report << "\nPlants (" << axis.origin << "):\n\n| " << axis.name << " | plant |\n|---|---|\n";
      for (std::size_t i = 0; i < axis.descriptions.size(); ++i)
        report << "| " << axis.labels[i] << " | " << axis.descriptions[i] << " |\n";
    }
  report << "\n";
  report << "## Stability\n\n| " << (plan.axes.size() > 1 ? plan.axes[1].name : std::string("series"))
         << " | last stable " << plan.axes[0].name << " before the first unstable case | first unstable (or not judged) |\n|---|---|---|\n";
  for (std::size_t j = 0; j < second_count; ++j) {
    std::string last_stable = "none", first_unstable = "none";
    for (std::size_t i = 0; i < first_count; ++i) {
      const CaseResult& r = results[j * first_count + i];
      if (!r.outcome.verdict.stable) {
        first_unstable = plan.axes[0].labels[i] + " (" +
                         (r.outcome.verdict.enough_signal ? "" : "not enough signal to judge: ") +
                         r.outcome.verdict.reason + ")";
        break;
      }
      last_stable = plan.axes[0].labels[i];
    }
    report << "| " << (plan.axes.size() > 1 ? plan.axes[1].labels[j] : plan.name) << " | " << last_stable << " | "
           << first_unstable << " |\n";
  }
  report << "\n## All cases\n\n| " << plan.axes[0].name << (plan.axes.size() > 1 ? " | " + plan.axes[1].name : "")
         << " | stable | scale | normalised RMS RTHS error |"
         << (plan.noise_free_companion ? " the same without sensor noise |" : "")
         << " floor of the tick | converters' rounding (predicted) | normalised RMS tracking error | delay (ms) |\n|---|"
         << (plan.axes.size() > 1 ? "---|" : "") << (plan.noise_free_companion ? "---|" : "") << "---|---|---|---|---|---|---|\n";
  for (const CaseResult& r : results) {
    const RthsMetrics& m = r.outcome.metrics;
    report << "| " << plan.axes[0].labels[r.indices[0]]
           << (plan.axes.size() > 1 ? " | " + plan.axes[1].labels[r.indices[1]] : "") << " | "
           << (r.outcome.verdict.stable ? "yes"
               : r.outcome.verdict.enough_signal ? "**no**: " + r.outcome.verdict.reason
                                                 : "not enough signal to judge: " + r.outcome.verdict.reason)
           << " | "
           << number_text(r.setup.ground_motion_scale) << " | " << number_text(m.normalised_rms_rths_error) << " | "
           << (plan.noise_free_companion ? optional_text(metric_of(r, "noise_free_normalised_rms_rths_error")) + " | " : "")
           << optional_text(metric_of(r, "one_tick_floor")) << " | " << optional_text(metric_of(r, "converter_rounding")) << " | "
           << number_text(m.normalised_rms_tracking_error) << " | " << number_text(1e3 * m.delay_s) << " |\n";
  }

  if (plots) {
    report << "\n## Plots\n\n";
    const std::vector<std::pair<std::string, std::string>> metrics = {
        {"normalised_rms_rths_error", "normalised RMS RTHS error"},
        {"normalised_rms_tracking_error", "normalised RMS tracking error"},
        {"delay_ms", "delay (ms, cross-correlation)"},
        {"stable", "stable (1) / unstable (0)"}};
    for (const auto& [metric, title] : metrics) {
      const std::string csv_path = out_directory + "/" + metric + ".csv";
      // The RTHS error's plot also carries, per series, the noise-free error (with the
      // companion runs) and the floor of the tick (of the first series: it depends on the test,
      // not on the controller).
      const bool rths_error = metric == "normalised_rms_rths_error";
      const bool with_noise_free = rths_error && plan.noise_free_companion;
      const bool with_floor = rths_error && results[0].outcome.has_floor;
      {
        AtomicFile csv(csv_path);
        csv << csv_field(plan.axes[0].name);
        for (std::size_t j = 0; j < second_count; ++j)
          csv << "," << csv_field(plan.axes.size() > 1 ? plan.axes[1].labels[j] : plan.name);
        if (with_noise_free)
          for (std::size_t j = 0; j < second_count; ++j)
            csv << "," << csv_field((plan.axes.size() > 1 ? plan.axes[1].labels[j] : plan.name) + ", without sensor noise");
        if (with_floor) csv << ",floor of the tick";
        csv << "\n";
        for (std::size_t i = 0; i < first_count; ++i) {
          csv << csv_field(plan.axes[0].labels[i]);
          for (std::size_t j = 0; j < second_count; ++j) {
            // An empty field: no value (an unstable or unjudged case has no accuracy to plot).
            const double value = metric_of(results[j * first_count + i], metric);
            csv << "," << (std::isfinite(value) ? number_text(value) : std::string());
          }
          if (with_noise_free)
            for (std::size_t j = 0; j < second_count; ++j)
              csv << "," << optional_text(metric_of(results[j * first_count + i], "noise_free_normalised_rms_rths_error"));
          // The floor over the whole test (a case that was aborted has it over its shorter run only).
          if (with_floor) {
            const TestSetup& setup = results[i].setup;
            csv << "," << number_text(one_tick_floor_error(setup.partition, setup.ground_acceleration, 1.0 / setup.rate_hz(), setup.ticks));
          }
          csv << "\n";
        }
        csv.commit();
      }
      PlotRequest request{csv_path, out_directory + "/" + metric + ".png", plan.name + ": " + title,
                          plan.axes[0].name, title, {}};
      for (std::size_t j = 0; j < second_count; ++j)
        request.series.push_back({1, static_cast<int>(j) + 2,
                                  plan.axes.size() > 1 ? plan.axes[1].labels[j] : plan.name, "linespoints"});
      if (with_noise_free)
        for (std::size_t j = 0; j < second_count; ++j)
          request.series.push_back({1, static_cast<int>(second_count + j) + 2,
                                    (plan.axes.size() > 1 ? plan.axes[1].labels[j] : plan.name) + ", without sensor noise",
                                    "lines"});
      if (with_floor)
        request.series.push_back({1, static_cast<int>((with_noise_free ? 2 : 1) * second_count) + 2, "floor of the tick", "lines"});
      request.log_y = metric == "normalised_rms_rths_error" || metric == "normalised_rms_tracking_error";
      // A first axis of names (controllers, rigs) has no numeric x: plot it by position.
      request.categorical_x = !std::all_of(plan.axes[0].labels.begin(), plan.axes[0].labels.end(), [](const std::string& label) {
        char* end = nullptr;
        std::strtod(label.c_str(), &end);
        return !label.empty() && end == label.c_str() + label.size();
      });
      plot(request);
      report << "![" << title << "](" << metric << ".png)\n\n";
    }
  }
  write_file_atomically(out_directory + "/report.md", report.str());
  if (arguments.json) {
    nlohmann::json cases = nlohmann::json::array();
    for (const CaseResult& r : results) {
      nlohmann::json entry = summary_json(r.setup, r.outcome);
      entry[plan.axes[0].name] = plan.axes[0].labels[r.indices[0]];
      if (plan.axes.size() > 1) entry[plan.axes[1].name] = plan.axes[1].labels[r.indices[1]];
      cases.push_back(entry);
    }
    std::cout << nlohmann::json{{"sweep", plan.file},
                                {"rths_version", rths_version()},
                                {"rths_commit", rths_commit()},
                                {"out", out_directory},
                                {"cases", cases}}
                     .dump(2)
              << "\n";
    return 0;
  }
  std::cout << report.str().substr(0, report.str().find("## All cases"));
  std::cout << "report: " << out_directory << "/report.md\nresults: " << out_directory << "/results.csv\n";
  return 0;
}

}  // namespace
}  // namespace rths::host
