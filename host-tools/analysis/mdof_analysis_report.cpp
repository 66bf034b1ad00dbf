#include "host-tools/analysis/mdof_analysis_report.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

#include "host-tools/report/gnuplot_script.hpp"

namespace rths::host {
namespace {

// Es and the spectral radius over the swept parameter, one line per strategy, from mdof_sweep.csv
// (the table is the result; the figure only shows it, so a figure that cannot be drawn is
// reported and the analysis stands, as for the 1-DOF figures). An unstable point has no Es
// ("nan" in the table) and so no point in the upper panel; its radius above 1 is in the lower.
void plot_mdof_sweep(const AnalysisSetup& setup, const std::string& out) {
  const std::string x_label = setup.sweep_parameter == "frequency_scale" ? "frequency scale" : "specimen stiffness ratio";
  std::ostringstream script;
  script << analysis_figure_preamble(900, 700) << "set output 'mdof_es.png'\nset multiplot layout 2,1 title 'MDOF partition: Es and the loop''s spectral radius'\n"
         << "set ylabel 'Es (discrete, tick-exact)'\nset logscale y\nplot ";
  for (std::size_t i = 0; i < setup.strategies.size(); ++i)
    script << (i ? ", " : "") << "'mdof_sweep.csv' using 2:(strcol(1) eq '" << setup.strategies[i].model.name
           << "' ? $6 : NaN) with linespoints lt " << i + 1 << " title '" << setup.strategies[i].model.name << "'";
  script << "\nunset logscale y\nset xlabel '" << x_label << "'\nset ylabel 'spectral radius (stable below 1)'\nplot 1 with lines lc 'black' dt 2 title 'unit circle'";
  // The same line type per strategy in both panels.
  for (std::size_t i = 0; i < setup.strategies.size(); ++i)
    script << ", 'mdof_sweep.csv' using 2:(strcol(1) eq '" << setup.strategies[i].model.name << "' ? $5 : NaN) with linespoints lt "
           << i + 1 << " title '" << setup.strategies[i].model.name << "'";
  script << "\nunset multiplot\n";
  try {
    run_gnuplot_script(out + "/mdof_es.gp", script.str());
    std::printf("figures: %s/mdof_es.png\n", out.c_str());
  } catch (const std::runtime_error& problem) {
    std::printf("figures: %s\n", problem.what());
  }
}

}  // namespace

int mdof_analysis_report(const AnalysisSetup& setup, const std::string& out) {
  std::filesystem::create_directories(out);
  AnalysisSettings settings;
  settings.period = 1.0 / setup.sample_rate_hz;
  settings.io_latency_ticks = setup.io_latency_ticks;
  const MdofPartition& nominal = *setup.mdof;
  std::printf("analysis: %s (%s): %d-DOF partition, actuated DOF %d, modes", setup.file.c_str(), setup.name.c_str(),
              nominal.dofs, nominal.actuated_dof);
  for (double hz : nominal.mode_frequencies_hz) std::printf(" %.3f", hz);
  std::printf(" Hz; %g Hz tick; sweep of %s over %zu points\n", setup.sample_rate_hz, setup.sweep_parameter.c_str(),
              setup.sweep_values.size());
  std::ofstream csv(out + "/mdof_sweep.csv");
  if (!csv) throw std::runtime_error(out + "/mdof_sweep.csv: cannot write");
  csv << "strategy," << setup.sweep_parameter << ",first_mode_hz,stable,spectral_radius,es,peak_rths_hz,peak_reference_hz\n";
  nlohmann::json summary;
  summary["analysis"] = setup.file;
  summary["sweep_parameter"] = setup.sweep_parameter;
  for (const AnalysisStrategy& strategy : setup.strategies) {
    std::printf("%s\n  %-12s %-10s %-8s %-10s %s\n", strategy.model.name.c_str(), setup.sweep_parameter == "frequency_scale" ? "freq scale" : "k ratio",
                "mode 1 Hz", "stable", "radius", "Es");
    nlohmann::json points = nlohmann::json::array();
    int stable_points = 0;
    for (double value : setup.sweep_values) {
      MdofAnalysisPoint p = analyse_mdof_point(setup.mdof_at(value), setup.plant, strategy.model, settings);
      p.parameter = value;
      stable_points += p.stable;
      std::printf("  %-12.4g %-10.4f %-8s %-10.6f %.4f\n", value, p.first_mode_hz, p.stable ? "yes" : "NO", p.spectral_radius, p.es);
      char line[256];
      std::snprintf(line, sizeof line, "%s,%.9g,%.9g,%d,%.9g,%.9g,%.9g,%.9g\n", strategy.model.name.c_str(), value, p.first_mode_hz,
                    int(p.stable), p.spectral_radius, p.es, p.peak_rths_hz, p.peak_reference_hz);
      csv << line;
      points.push_back({{"value", value},
                        {"first_mode_hz", p.first_mode_hz},
                        {"stable", p.stable},
                        {"spectral_radius", p.spectral_radius},
                        {"es", std::isfinite(p.es) ? nlohmann::json(p.es) : nlohmann::json(nullptr)}});
    }
    std::printf("  stable at %d of %zu points\n", stable_points, setup.sweep_values.size());
    summary["strategies"][strategy.model.name] = points;
  }
  csv.close();
  std::ofstream(out + "/summary.json") << summary.dump(2) << "\n";
  std::printf("tables: %s/mdof_sweep.csv, %s/summary.json\n", out.c_str(), out.c_str());
  if (setup.plots) plot_mdof_sweep(setup, out);
  return 0;
}

}  // namespace rths::host
