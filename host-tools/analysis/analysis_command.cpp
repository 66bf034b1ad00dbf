#include "host-tools/analysis/analysis_command.hpp"

#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>
#include <stdexcept>

#include "host-tools/analysis/mdof_analysis_report.hpp"
#include "host-tools/design/reference_prefilter.hpp"
#include "host-tools/run/reference_solution.hpp"
#include "host-tools/run/rths_error_prediction.hpp"
#include "host-tools/command_line/build_identity.hpp"
#include "host-tools/command_line/out_directory.hpp"
#include "host-tools/design/design_file.hpp"
#include "host-tools/report/gnuplot_script.hpp"

namespace rths::host {
namespace {

std::string number(double x) {
  if (std::isnan(x)) return "nan";
  if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
  std::ostringstream s;
  s.precision(8);
  s << x;
  return s.str();
}

nlohmann::json json_number(double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr); }

void write_text(const std::string& path, const std::string& text) {
  std::ofstream stream(path);
  if (!stream) throw std::runtime_error(path + ": cannot write");
  stream << text;
}

std::string limit_text(const StabilityLimit& l) {
  char buffer[160];
  if (l.unstable_at_first) {
    std::snprintf(buffer, sizeof buffer, "unstable already at %.2f Hz", l.first_unstable_hz);
  } else if (l.stable_everywhere) {
    std::snprintf(buffer, sizeof buffer, "stable over the whole sweep (to %.2f Hz)", l.last_stable_hz);
  } else {
    std::snprintf(buffer, sizeof buffer, "stable to %.2f Hz (last stable sweep point %.2f, first unstable %.2f)", l.refined_hz,
                  l.last_stable_hz, l.first_unstable_hz);
  }
  return buffer;
}

void write_figures(const AnalysisSetup& setup, const std::vector<StrategySweep>& sweeps, const std::string& out, std::FILE* text) {
  const double period = 1.0 / setup.sample_rate_hz;
  // Figure 9: RTHS and reference transfer functions at one w.
  {
    const PartitionedStructure s = setup.structure_at(setup.transfer_plot_hz);
    std::ostringstream csv;
    csv << "frequency_hz,reference";
    std::vector<StateSpace> loops;
    std::vector<bool> stable;
    for (const auto& strategy : setup.strategies) {
      csv << "," << strategy.model.name;
      loops.push_back(discrete_rths_loop(s, setup.plant, strategy.model.image, period, setup.io_latency_ticks));
      stable.push_back(spectral_radius(loops.back().a) < 1);
    }
    csv << "\n";
    for (double hz : log_grid(0.5, 0.45 * setup.sample_rate_hz, 600)) {
      const std::complex<double> sj(0, 2 * M_PI * hz);
      csv << number(hz) << "," << number(std::abs(s.mass() / (s.mass() * sj * sj + s.damping() * sj + s.stiffness())));
      for (std::size_t i = 0; i < loops.size(); ++i)
        csv << "," << (stable[i] ? number(std::abs(siso_response(loops[i], std::polar(1.0, 2 * M_PI * hz * period)))) : "nan");
      csv << "\n";
    }
    write_text(out + "/fig9_transfer_functions.csv", csv.str());
  }
  // Figure 7: tracking x_m/x_d of each strategy (discrete), magnitude and phase.
  {
    const StateSpace plant_zoh = zero_order_hold(setup.plant, period);
    std::ostringstream csv;
    csv << "frequency_hz,plant_magnitude,plant_phase_deg";
    for (const auto& strategy : setup.strategies) csv << "," << strategy.model.name << "_magnitude," << strategy.model.name << "_phase_deg";
    csv << "\n";
    for (double hz : log_grid(0.1, 0.45 * setup.sample_rate_hz, 400)) {
      const std::complex<double> g = siso_response(setup.plant, {0.0, 2 * M_PI * hz});
      csv << number(hz) << "," << number(std::abs(g)) << "," << number(std::arg(g) * 180 / M_PI);
      for (const auto& strategy : setup.strategies) {
        const std::complex<double> t = discrete_tracking(plant_zoh, strategy.model.image, hz, period);
        csv << "," << number(std::abs(t)) << "," << number(std::arg(t) * 180 / M_PI);
      }
      csv << "\n";
    }
    write_text(out + "/fig7_tracking.csv", csv.str());
  }
  // Figure 5: target loop shape, loop, S and T of each designed H-infinity controller.
  bool have_design = false;
  for (const auto& strategy : setup.strategies) {
    if (!strategy.design) continue;
    have_design = true;
    const nlohmann::json report = design_report(*strategy.design);
    std::ostringstream csv;
    csv << "frequency_hz,target,loop,sensitivity,complementary,loop_discrete,sensitivity_discrete,complementary_discrete\n";
    for (const auto& row : report["frequency_responses"])
      csv << number(row["frequency_hz"]) << "," << number(row["target_magnitude"]) << "," << number(row["loop_magnitude"]) << ","
          << number(row["sensitivity_magnitude"]) << "," << number(row["complementary_magnitude"]) << ","
          << number(row["loop_magnitude_discrete"]) << "," << number(row["sensitivity_magnitude_discrete"]) << ","
          << number(row["complementary_magnitude_discrete"]) << "\n";
    write_text(out + "/fig5_loop_shape.csv", csv.str());
    break;
  }
  if (!setup.plots) return;
  const std::string common = analysis_figure_preamble(900, 600);
  std::ostringstream fig9;
  fig9 << common << "set output 'fig9_transfer_functions.png'\nset logscale xy\nset xlabel 'frequency (Hz)'\n"
       << "set ylabel '|x / xg''| (s^2)'\nset title 'RTHS and reference transfer functions at w = " << setup.transfer_plot_hz << " Hz'\n"
       << "plot 'fig9_transfer_functions.csv' using 1:2 with lines lw 3 title 'reference'";
  for (std::size_t i = 0; i < setup.strategies.size(); ++i)
    fig9 << ", '' using 1:" << i + 3 << " with lines lw 2 title '" << setup.strategies[i].model.name << "'";
  fig9 << "\n";
  std::ostringstream fig7;
  fig7 << common << "set output 'fig7_tracking.png'\nset multiplot layout 2,1\nset logscale x\nset xrange [0.1:100]\n"
       << "set ylabel '|x_m / x_d|'\nplot 'fig7_tracking.csv' using 1:2 with lines title 'plant G'";
  for (std::size_t i = 0; i < setup.strategies.size(); ++i)
    fig7 << ", '' using 1:" << 4 + 2 * i << " with lines title '" << setup.strategies[i].model.name << "'";
  fig7 << "\nset ylabel 'phase (deg)'\nset xlabel 'frequency (Hz)'\nplot 'fig7_tracking.csv' using 1:3 with lines title 'plant G'";
  for (std::size_t i = 0; i < setup.strategies.size(); ++i)
    fig7 << ", '' using 1:" << 5 + 2 * i << " with lines title '" << setup.strategies[i].model.name << "'";
  fig7 << "\nunset multiplot\n";
  std::ostringstream fig8, fig10;
  fig8 << common << "set output 'fig8_delay_bound.png'\nset xlabel 'w (Hz)'\nset ylabel 'delay (ms)'\nset logscale y\n"
       << "set title 'Tolerable delay and each strategy''s equivalent tracking delay'\n"
       << "plot 'sweep.csv' every ::0 using 1:(strcol(2) eq '" << sweeps[0].name
       << "' ? $16 : NaN) with lines lw 3 title 'C/(Ke - Me w^2)', '' using 1:(strcol(2) eq '" << sweeps[0].name
       << "' ? $17 : NaN) with lines lw 3 title 'exact pure-delay bound'";
  fig10 << common << "set output 'fig10_es.png'\nset xlabel 'w (Hz)'\nset ylabel 'Es'\nset logscale y\n"
        << "set title 'Normalised maximum-gain error Es (discrete, tick-exact)'\nplot ";
  for (std::size_t i = 0; i < sweeps.size(); ++i) {
    fig8 << ", '' using 1:(strcol(2) eq '" << sweeps[i].name << "' ? abs($12) : NaN) with linespoints title '|delay| "
         << sweeps[i].name << "'";
    fig10 << (i ? ", " : "") << "'sweep.csv' using 1:(strcol(2) eq '" << sweeps[i].name
          << "' ? $7 : NaN) with linespoints title '" << sweeps[i].name << "'";
  }
  fig8 << "\n";
  fig10 << "\n";
  // Figure 11 (issue 14): the predicted RTHS error of each strategy beside the floor of the tick.
  std::ostringstream fig11;
  const bool accuracy = !setup.accuracy_test_file.empty();
  if (accuracy) {
    fig11 << common << "set output 'fig11_predicted_error.png'\nset xlabel 'w (Hz)'\nset ylabel 'normalised RMS RTHS error'\n"
          << "set logscale y\nset title 'Predicted RTHS error (linear loop, noise-free) and the floor of the tick'\n"
          << "plot 'sweep.csv' using 1:(strcol(2) eq '" << sweeps[0].name << "' ? $20 : NaN) with lines lw 3 dt 2 title 'floor (one tick)'";
    for (const auto& sweep : sweeps)
      fig11 << ", '' using 1:(strcol(2) eq '" << sweep.name << "' ? $19 : NaN) with linespoints title '" << sweep.name << "'";
    fig11 << "\n";
  }
  // The CSV tables are the results and the figures only show them: a figure that cannot be
  // drawn is reported, and the analysis stands.
  try {
    run_gnuplot_script(out + "/fig9.gp", fig9.str());
    run_gnuplot_script(out + "/fig7.gp", fig7.str());
    run_gnuplot_script(out + "/fig8.gp", fig8.str());
    run_gnuplot_script(out + "/fig10.gp", fig10.str());
    if (have_design) {
      const std::string fig5 = common +
                               "set output 'fig5_loop_shape.png'\nset logscale xy\nset xlabel 'frequency (Hz)'\n"
                               "set title 'Loop shape: target Gd, loop G C F, S and T'\n"
                               "plot 'fig5_loop_shape.csv' using 1:2 with lines lw 3 title 'target Gd', '' using 1:3 with lines "
                               "title 'loop (continuous)', '' using 1:6 with lines title 'loop (discrete)', '' using 1:4 with lines "
                               "title 'S', '' using 1:5 with lines title 'T'\n";
      run_gnuplot_script(out + "/fig5.gp", fig5);
    }
    if (accuracy) run_gnuplot_script(out + "/fig11.gp", fig11.str());
    std::fprintf(text, "figures: %s/fig{5,7,8,9,10%s}*.png\n", out.c_str(), accuracy ? ",11" : "");
  } catch (const std::runtime_error& problem) {
    std::fprintf(text, "figures: %s\n", problem.what());
  }
}

}  // namespace

std::vector<StrategySweep> run_analysis(const AnalysisSetup& setup) {
  AnalysisSettings settings;
  settings.period = 1.0 / setup.sample_rate_hz;
  settings.io_latency_ticks = setup.io_latency_ticks;
  // The plant as the tick sees it, for the responses above 50 Hz and the reference-path bound.
  const StateSpace plant_zoh = zero_order_hold(setup.plant, settings.period);
  std::vector<StrategySweep> result;
  for (const auto& strategy : setup.strategies) {
    StrategySweep sweep;
    sweep.name = strategy.model.name;
    sweep.adaptive = (strategy.model.image.flags & kFlagAdaptiveTracking) != 0;
    // An adaptive set: at each w the linear loop its stage settles to, fitted on the signal the
    // stage sees there (the accuracy test's reference displacement, else a free vibration at w).
    const StateSpace tracking =
        sweep.adaptive ? tracking_transfer(setup.plant, strategy.model.image, settings.io_latency_ticks) : StateSpace{};
    const auto equilibrium_at = [&](double hz) {
      const PartitionedStructure structure = setup.structure_at(hz);
      std::vector<double> desired;
      if (!setup.accuracy_test_file.empty()) {
        desired = reference_displacement(structure, setup.accuracy_ground_acceleration, settings.period, setup.accuracy_ticks + 1);
        desired.erase(desired.begin());  // x_d(k+1), given at tick k
      } else {
        desired = sinusoid(structure.reference_frequency_hz, setup.sample_rate_hz, 8192);
      }
      // The stage weights its fit at the reference structure's first mode (the test file's
      // structure: its natural frequency, which is w here).
      return adaptive_equilibrium(tracking, desired, strategy.model.image.adaptation,
                                  mode_weighting(structure.reference_frequency_hz, settings.period),
                                  mode_band_of(strategy.model.image, structure.reference_frequency_hz, settings.period));
    };
    const auto frozen_at = [&](double hz, const AdaptiveEquilibrium& e) {
      StrategyModel frozen = strategy.model;
      frozen.image = with_frozen_equilibrium(
          strategy.model.image, e,
          mode_band_of(strategy.model.image, setup.structure_at(hz).reference_frequency_hz, settings.period));
      return frozen;
    };
    const auto model_at = [&](double hz) { return sweep.adaptive ? frozen_at(hz, equilibrium_at(hz)) : strategy.model; };
    std::vector<bool> discrete_stable, continuous_stable;
    std::vector<CoefficientImage> frozen_images;  // an adaptive set's, at each sweep point
    for (double hz : setup.sweep_hz) {
      StrategyModel model = strategy.model;
      if (sweep.adaptive) {
        sweep.equilibria.push_back(equilibrium_at(hz));
        model = frozen_at(hz, sweep.equilibria.back());
        frozen_images.push_back(model.image);
      }
      sweep.points.push_back(analyse_point(setup.structure_at(hz), setup.plant, model, settings));
      AnalysisPoint& point = sweep.points.back();
      if (!setup.accuracy_test_file.empty()) {
        const PartitionedStructure structure = setup.structure_at(hz);
        point.floor_normalised_rms_rths_error =
            one_tick_floor_error(structure, setup.accuracy_ground_acceleration, settings.period, setup.accuracy_ticks);
        if (point.stable_discrete)
          point.predicted_normalised_rms_rths_error =
              predict_rths_error(structure, setup.plant, model.image, settings.io_latency_ticks,
                                 setup.accuracy_ground_acceleration, setup.accuracy_ticks)
                  .normalised_rms_rths_error;
      }
      discrete_stable.push_back(point.stable_discrete);
      continuous_stable.push_back(point.stable_continuous);
    }
    // The image's response above 50 Hz once; each equilibrium's stage multiplies it by its own
    // gain (the prefilter that with_frozen_adaptation merges into the image for the loop).
    const std::vector<TrackingSample> response =
        tracking_response_above(plant_zoh, strategy.model.image, 50, settings.period);
    sweep.tracking_peak_above_50_hz = tracking_peak(response, settings.period);
    sweep.reference_path_bound =
        least_reference_path_lag(plant_zoh, strategy.model.image, settings.period, kBoundBandHz, kBoundCapFromHz, kBoundCap,
                                 kBoundMaxGain, std::vector<double>(std::begin(kBoundAtHz), std::end(kBoundAtHz)));
    for (std::size_t i = 0; i < sweep.equilibria.size(); ++i) {
      const AdaptiveEquilibrium& e = sweep.equilibria[i];
      // A split stage's band-pass reaches above 50 Hz too: its frozen image's own response.
      const TrackingPeak peak =
          e.mode_band ? tracking_peak(tracking_response_above(plant_zoh, frozen_images[i], 50, settings.period),
                                      settings.period)
                      : tracking_peak(response, settings.period, e.amplitude, e.lead_ticks);
      if (peak.gain > sweep.tracking_peak_above_50_hz_with_stage.gain)
        sweep.tracking_peak_above_50_hz_with_stage = peak, sweep.tracking_peak_equilibrium_of_hz = sweep.points[i].frequency_hz;
    }
    if (setup.sweep) {
      sweep.discrete_limit = stability_limit(setup.sweep_hz, discrete_stable, [&](double hz) {
        return spectral_radius(discrete_rths_loop(setup.structure_at(hz), setup.plant, model_at(hz).image, settings.period,
                                                  settings.io_latency_ticks).a) < 1;
      });
      // The pole that leaves the unit circle: the loop's largest eigenvalue a little beyond the
      // refined limit (on the unstable side of the bisection), else at the first unstable point.
      if (!sweep.discrete_limit.stable_everywhere) {
        const auto largest = [&](double hz) {
          const Eigen::VectorXcd p = discrete_rths_loop(setup.structure_at(hz), setup.plant, model_at(hz).image,
                                                        settings.period, settings.io_latency_ticks).a.eigenvalues();
          Eigen::Index worst = 0;
          p.cwiseAbs().maxCoeff(&worst);
          return p(worst);
        };
        const double just_beyond = sweep.discrete_limit.unstable_at_first
                                       ? sweep.discrete_limit.first_unstable_hz
                                       : std::min(sweep.discrete_limit.refined_hz + 1e-3, sweep.discrete_limit.first_unstable_hz);
        std::complex<double> pole = largest(just_beyond);
        if (!(std::abs(pole) > 1)) pole = largest(sweep.discrete_limit.first_unstable_hz);
        sweep.escaping_pole_hz = std::abs(std::arg(pole)) / (2 * M_PI * settings.period);
        sweep.escaping_pole_radius = std::abs(pole);
      }
      sweep.continuous_limit = stability_limit(setup.sweep_hz, continuous_stable, [&](double hz) {
        return max_real_part(continuous_rths_loop(setup.structure_at(hz), setup.plant, strategy.model.continuous_controller,
                                                  strategy.model.continuous_filter).a) < 0;
      });
    }
    result.push_back(sweep);
  }
  return result;
}

namespace {

struct AnalyzeArguments {
  std::string path, out;
  bool json = false;
};

int analyze(const AnalyzeArguments& arguments);

}  // namespace

SubcommandAction add_analyze_subcommand(CLI::App& rths) {
  auto arguments = std::make_shared<AnalyzeArguments>();
  CLI::App* analyze_app = rths.add_subcommand("analyze", "RTHS stability and accuracy of each strategy over a sweep (frequency domain)");
  analyze_app->add_option("ANALYSIS.json", arguments->path, "the analysis file")->required();
  add_out_option(*analyze_app, arguments->out, "the tables, summary and figures");
  analyze_app->add_flag("--json", arguments->json, "print summary.json's content (for scripts) instead of text");
  return [arguments] { return analyze(*arguments); };
}

int analysis_command(const std::vector<std::string>& arguments) { return run_single_subcommand(add_analyze_subcommand, arguments); }

namespace {

int analyze(const AnalyzeArguments& arguments) {
  const std::string& path = arguments.path;
  const std::string out = out_directory_for(arguments.out, path);
  // With --json, stdout holds the JSON alone and the text goes to stderr.
  std::FILE* const text = arguments.json ? stderr : stdout;
  const AnalysisSetup setup = read_analysis_file(path);
  if (setup.mdof) {
    if (arguments.json) throw std::runtime_error(path + ": --json is not available for an MDOF analysis (\"recipe\": \"mdof\"); its tables are in --out");
    return mdof_analysis_report(setup, out);
  }
  std::filesystem::create_directories(out);
  const std::vector<StrategySweep> sweeps = run_analysis(setup);

  std::fprintf(text, "analysis: %s (%s), %zu sweep points, %g Hz tick, I/O latency %d ticks\n", path.c_str(), setup.name.c_str(),
              setup.sweep_hz.size(), setup.sample_rate_hz, setup.io_latency_ticks);
  if (!setup.plant_source.empty()) {
    std::string gain;
    if (std::isfinite(setup.plant_proportional_gain)) gain = ", P gain " + number(setup.plant_proportional_gain);
    std::fprintf(text, "plant: the actuator of %s%s (linearised at the centred piston when physical), order %d\n",
                 setup.plant_source.c_str(), gain.c_str(), degree(setup.plant_denominator));
  }
  // Each strategy's tracking loop on this file's plant as the tick runs it (real_loop.hpp); a
  // designed strategy is held to its design file's requirements.
  bool refused = false;
  for (const auto& strategy : setup.strategies) {
    const RealLoop loop = assess_real_loop(setup.plant, strategy.model.image, setup.io_latency_ticks);
    std::fprintf(text, "%s real loop: %s\n", strategy.model.name.c_str(), real_loop_summary(loop).c_str());
    {
      const StrategySweep& sweep = sweeps[std::size_t(&strategy - &setup.strategies[0])];
      const TrackingPeak& peak = sweep.tracking_peak_above_50_hz;
      std::fprintf(text, "%s tracking |x_m/x_d| above 50 Hz: at most %.3f (at %.2f Hz)%s\n", strategy.model.name.c_str(), peak.gain,
                   peak.hz, sweep.adaptive ? " (the feedback alone; with the stage: below)" : "");
      const ReferencePathBound& b = sweep.reference_path_bound;
      if (!b.at.empty()) {
        std::string lags, where;
        for (const ReferencePathLag& l : b.at) {
          char value[48];
          std::snprintf(value, sizeof value, "%s%.3f", lags.empty() ? "" : " / ", l.least_lag_ms);
          lags += value;
          std::snprintf(value, sizeof value, "%s%.0f", where.empty() ? "" : " / ", l.hz);
          where += value;
        }
        std::fprintf(text,
                     "%s a reference path before it holding |x_m/x_d| to 1 up to %.0f Hz and to %.1f from %.0f Hz lags the "
                     "floor at least %s ms at %s Hz (negative: lead to spare; the minimum-phase bound, |R| at most %.0f: "
                     "reached from %.1f Hz)\n",
                     strategy.model.name.c_str(), b.band_hz, b.cap, b.cap_from_hz, lags.c_str(), where.c_str(), b.max_gain,
                     b.gain_ceiling_from_hz);
      }
    }
    if (!strategy.design) continue;
    const HInfinityDesign& d = *strategy.design;
    std::fprintf(text, "%s: gamma_min %.4f, gamma %.4f (epsilon %.4f), controller order %d; shaped plant, discrete controller: GM %.2f dB "
                "at %.1f Hz, PM %.1f deg at %.1f Hz; second closed-loop mode %.1f Hz (damping %.3f)\n",
                strategy.model.name.c_str(), d.ncf.gamma_min, d.ncf.gamma, 1 / d.ncf.gamma, d.controller_continuous.states(),
                d.discrete_margins.gain_margin_db, d.discrete_margins.phase_crossover_hz, d.discrete_margins.phase_margin_deg,
                d.discrete_margins.gain_crossover_hz, d.second_mode.frequency_hz, d.second_mode.damping_ratio);
    RealLoopRequirements requirements = d.parameters.requirements;
    requirements.io_latency_ticks = setup.io_latency_ticks;
    for (const std::string& v : real_loop_violations(loop, requirements, setup.plant)) {
      std::fprintf(stderr, "rths analyze: %s: %s\n", strategy.model.name.c_str(), v.c_str());
      refused = true;
    }
  }
  std::ostringstream csv;
  csv << "frequency_hz,strategy,stable_discrete,spectral_radius,stable_continuous,max_real_part,es_discrete,es_continuous,"
         "peak_rths_hz,peak_reference_hz,tracking_amplitude,tracking_delay_ms,tracking_amplitude_continuous,"
         "tracking_delay_continuous_ms,second_mode_hz,delay_bound_ms,exact_delay_bound_ms,second_mode_damping,"
         "predicted_normalised_rms_rths_error,floor_normalised_rms_rths_error\n";
  nlohmann::json summary;
  summary["analysis"] = path;
  summary["rths_version"] = rths_version();
  summary["rths_commit"] = rths_commit();
  for (const auto& sweep : sweeps) {
    for (const AnalysisPoint& p : sweep.points)
      csv << number(p.frequency_hz) << "," << sweep.name << "," << p.stable_discrete << "," << number(p.spectral_radius) << ","
          << p.stable_continuous << "," << number(p.max_real_part) << "," << number(p.es_discrete) << ","
          << number(p.es_continuous) << "," << number(p.peak_rths_discrete_hz) << "," << number(p.peak_reference_hz) << ","
          << number(p.tracking_amplitude) << "," << number(p.tracking_delay_ms) << ","
          << number(p.tracking_amplitude_continuous) << "," << number(p.tracking_delay_continuous_ms) << ","
          << number(p.second_mode_hz) << "," << number(p.delay_bound_ms) << "," << number(p.exact_delay_bound_ms) << ","
          << number(p.second_mode_damping) << "," << number(p.predicted_normalised_rms_rths_error) << ","
          << number(p.floor_normalised_rms_rths_error) << "\n";
    nlohmann::json entry;
    entry["tracking_peak_above_50_hz"] = {{"gain", sweep.tracking_peak_above_50_hz.gain}, {"hz", sweep.tracking_peak_above_50_hz.hz}};
    if (!sweep.reference_path_bound.at.empty()) {
      const ReferencePathBound& b = sweep.reference_path_bound;
      nlohmann::json lags = nlohmann::json::array();
      for (const ReferencePathLag& l : b.at)
        lags.push_back({{"hz", l.hz},
                        {"least_lag_ms", json_number(l.least_lag_ms)},
                        {"reference_path_gain", json_number(l.reference_path_gain)}});
      entry["reference_path_bound"] = {{"band_hz", b.band_hz},
                                       {"cap_from_hz", b.cap_from_hz},
                                       {"cap", b.cap},
                                       {"max_gain", b.max_gain},
                                       {"gain_ceiling_from_hz", json_number(b.gain_ceiling_from_hz)},
                                       {"at", lags}};
    }
    const auto limit_json = [](const StabilityLimit& l) {
      return nlohmann::json{{"stable_to_hz", json_number(l.refined_hz)},
                            {"last_stable_sweep_hz", json_number(l.last_stable_hz)},
                            {"first_unstable_sweep_hz", json_number(l.first_unstable_hz)},
                            {"stable_over_sweep", l.stable_everywhere},
                            {"unstable_at_first_point", l.unstable_at_first}};
    };
    if (setup.sweep) {
      entry["discrete_limit"] = limit_json(sweep.discrete_limit);
      entry["continuous_limit"] = limit_json(sweep.continuous_limit);
      std::string escaping;
      if (std::isfinite(sweep.escaping_pole_hz)) {
        char buffer[120];
        std::snprintf(buffer, sizeof buffer, "; the pole leaving the unit circle: %.1f Hz (radius %.6f)", sweep.escaping_pole_hz,
                      sweep.escaping_pole_radius);
        escaping = buffer;
        entry["discrete_limit"]["escaping_pole_hz"] = sweep.escaping_pole_hz;
      }
      // The continuous model has no reference path (it is designed in discrete time on the tick).
      const AnalysisStrategy& strategy = setup.strategies[std::size_t(&sweep - &sweeps[0])];
      const bool reference_path = strategy.design && strategy.design->parameters.reference_path.enabled;
      std::fprintf(text, "%-26s discrete (tick-exact): %s%s\n%-26s continuous (ideal%s):    %s\n", sweep.name.c_str(),
                  limit_text(sweep.discrete_limit).c_str(), escaping.c_str(), "",
                  reference_path ? ", feedback only: the reference path is discrete" : "",
                  limit_text(sweep.continuous_limit).c_str());
    } else {
      const AnalysisPoint& p = sweep.points[0];
      std::fprintf(text, "%-26s w = %.3f Hz: discrete %s (radius %.6f), continuous %s; Es %.4f\n", sweep.name.c_str(), p.frequency_hz,
                  p.stable_discrete ? "stable" : "UNSTABLE", p.spectral_radius, p.stable_continuous ? "stable" : "UNSTABLE",
                  p.es_discrete);
    }
    if (sweep.adaptive) {
      // Where the stage settles at each w (the loop analysed there); a clamped point is marked.
      std::fprintf(text, "%-26s adaptive stage at its equilibrium (amplitude, lead in ticks; * at a bound):", sweep.name.c_str());
      nlohmann::json rows = nlohmann::json::array();
      for (std::size_t i = 0; i < sweep.points.size(); ++i) {
        const AdaptiveEquilibrium& e = sweep.equilibria[i];
        std::fprintf(text, "%s %.4g Hz %.4f %+.3f", i ? "," : "", sweep.points[i].frequency_hz, e.amplitude, e.lead_ticks);
        if (e.mode_band) std::fprintf(text, " (mode band %.4f %+.3f)", e.mode_amplitude, e.mode_lead_ticks);
        std::fprintf(text, "%s", e.at_bound ? "*" : "");
        rows.push_back({{"frequency_hz", sweep.points[i].frequency_hz},
                        {"amplitude", e.amplitude},
                        {"lead_ticks", e.lead_ticks},
                        {"model_gain", e.model_gain},
                        {"model_difference_gain", e.model_difference_gain},
                        {"at_bound", e.at_bound}});
        if (e.mode_band)
          rows.back()["mode_band"] = {{"amplitude", e.mode_amplitude},
                                      {"lead_ticks", e.mode_lead_ticks},
                                      {"model_gain", e.mode_model_gain},
                                      {"model_difference_gain", e.mode_model_difference_gain}};
      }
      std::fprintf(text, "\n");
      entry["adaptive_equilibrium"] = rows;
      const TrackingPeak& worst = sweep.tracking_peak_above_50_hz_with_stage;
      const double worst_at_w = sweep.tracking_peak_equilibrium_of_hz;
      std::fprintf(text, "%-26s tracking |x_m/x_d| above 50 Hz with the stage at its equilibrium: at most %.3f (at %.2f Hz, the "
                   "equilibrium of w = %.4g Hz)\n", sweep.name.c_str(), worst.gain, worst.hz, worst_at_w);
      entry["tracking_peak_above_50_hz_with_stage"] = {{"gain", worst.gain}, {"hz", worst.hz}, {"equilibrium_of_w_hz", worst_at_w}};
    }
    if (!setup.accuracy_test_file.empty()) {
      nlohmann::json rows = nlohmann::json::array();
      for (const AnalysisPoint& p : sweep.points)
        rows.push_back({{"frequency_hz", p.frequency_hz},
                        {"predicted_normalised_rms_rths_error", json_number(p.predicted_normalised_rms_rths_error)},
                        {"floor_normalised_rms_rths_error", json_number(p.floor_normalised_rms_rths_error)}});
      entry["predicted_error"] = rows;
    }
    summary["strategies"][sweep.name] = entry;
  }
  if (!setup.accuracy_test_file.empty()) {
    summary["accuracy_test"] = setup.accuracy_test_file;
    // The predicted error beside the floor, one row per w (a column per strategy).
    std::fprintf(text, "predicted normalised RMS RTHS error (tick-exact linear loop, noise-free, the record of %s, %zu ticks) "
                       "beside the floor of the tick (a perfect actuator one tick late; '-': unstable):\n%8s %10s",
                 setup.accuracy_test_file.c_str(), setup.accuracy_ticks, "w (Hz)", "floor");
    const auto width = [](const StrategySweep& sweep) { return int(std::max<std::size_t>(10, sweep.name.size())); };
    for (const auto& sweep : sweeps) std::fprintf(text, " %*s", width(sweep), sweep.name.c_str());
    std::fprintf(text, "\n");
    for (std::size_t i = 0; i < setup.sweep_hz.size(); ++i) {
      std::fprintf(text, "%8.3f %10.3g", setup.sweep_hz[i], sweeps[0].points[i].floor_normalised_rms_rths_error);
      for (const auto& sweep : sweeps) {
        const double e = sweep.points[i].predicted_normalised_rms_rths_error;
        if (std::isfinite(e)) std::fprintf(text, " %*.4g", width(sweep), e);
        else std::fprintf(text, " %*s", width(sweep), "-");
      }
      std::fprintf(text, "\n");
    }
  }
  write_text(out + "/sweep.csv", csv.str());
  write_text(out + "/summary.json", summary.dump(2) + "\n");
  std::fprintf(text, "tables: %s/sweep.csv, %s/summary.json\n", out.c_str(), out.c_str());
  write_figures(setup, sweeps, out, text);
  if (arguments.json) {
    summary["out"] = out;
    summary["real_loop_requirements_met"] = !refused;
    std::cout << summary.dump(2) << "\n";
  }
  if (refused) {
    std::fprintf(stderr, "rths analyze: a designed controller's real loop does not meet its design file's requirements (exit 3)\n");
    return 3;
  }
  return 0;
}

}  // namespace
}  // namespace rths::host
