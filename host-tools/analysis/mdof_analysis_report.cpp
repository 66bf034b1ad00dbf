#include "host-tools/analysis/mdof_analysis_report.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>

namespace rths::host {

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
  std::ofstream(out + "/summary.json") << summary.dump(2) << "\n";
  std::printf("tables: %s/mdof_sweep.csv, %s/summary.json\n", out.c_str(), out.c_str());
  return 0;
}

}  // namespace rths::host
