#include "host-tools/sweep/monte_carlo.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "host-tools/report/gnuplot_plot.hpp"

namespace rths::host {
namespace {

std::string number_text(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.6g", value);
  return text;
}

struct Metric {
  const char* name;
  double (*of)(const RthsMetrics&);
};

const Metric kMetrics[] = {
    {"normalised_rms_rths_error", [](const RthsMetrics& m) { return m.normalised_rms_rths_error; }},
    {"normalised_peak_rths_error", [](const RthsMetrics& m) { return m.normalised_peak_rths_error; }},
    {"rms_tracking_error", [](const RthsMetrics& m) { return m.rms_tracking_error; }},
    {"normalised_rms_tracking_error", [](const RthsMetrics& m) { return m.normalised_rms_tracking_error; }},
    {"peak_tracking_error", [](const RthsMetrics& m) { return m.peak_tracking_error; }},
    {"delay_ms", [](const RthsMetrics& m) { return 1e3 * m.delay_s; }},
};

}  // namespace

double percentile(std::vector<double> values, double p) {
  if (values.empty()) return NAN;
  std::sort(values.begin(), values.end());
  const double position = p * double(values.size() - 1);
  const std::size_t below = static_cast<std::size_t>(std::floor(position));
  const std::size_t above = std::min(values.size() - 1, below + 1);
  return values[below] + (position - double(below)) * (values[above] - values[below]);
}

Distribution distribution_of(const std::vector<double>& values) {
  Distribution d;
  d.count = values.size();
  if (values.empty()) return d;
  d.median = percentile(values, 0.5);
  d.p5 = percentile(values, 0.05);
  d.p95 = percentile(values, 0.95);
  d.worst = *std::max_element(values.begin(), values.end());
  return d;
}

MonteCarloSummary summarise_monte_carlo(const std::vector<MonteCarloDraw>& draws) {
  MonteCarloSummary s;
  s.draws = draws.size();
  for (const MonteCarloDraw& d : draws) s.stable += d.stable ? 1 : 0;
  s.fraction_stable = draws.empty() ? 0.0 : double(s.stable) / double(draws.size());
  for (const Metric& metric : kMetrics) {
    std::vector<double> values;
    for (const MonteCarloDraw& d : draws)
      if (d.stable) values.push_back(metric.of(d.metrics));
    s.metrics.push_back({metric.name, distribution_of(values)});
  }
  return s;
}

std::string write_monte_carlo_outputs(const SweepPlan& plan, const std::vector<MonteCarloDraw>& draws,
                                      const std::string& directory, bool plots) {
  std::filesystem::create_directories(directory);
  const MonteCarloSummary s = summarise_monte_carlo(draws);
  const MonteCarloPlan& mc = plan.draws;
  {
    std::ofstream csv(directory + "/draws.csv");
    csv << "draw";
    for (const MonteCarloParameter& q : mc.parameters) csv << ",\"" << q.name << "\"";
    csv << ",stable,reason";
    for (const Metric& metric : kMetrics) csv << "," << metric.name;
    csv << "\n";
    for (std::size_t i = 0; i < draws.size(); ++i) {
      csv << i + 1;
      for (const nlohmann::json& value : mc.drawn[i]) csv << "," << (value.is_string() ? value.get<std::string>() : value.dump());
      csv << "," << (draws[i].stable ? 1 : 0) << ",\"" << draws[i].reason << "\"";
      for (const Metric& metric : kMetrics) csv << "," << number_text(metric.of(draws[i].metrics));
      csv << "\n";
    }
  }
  {
    std::ofstream csv(directory + "/distributions.csv");
    csv << "metric,stable_draws,median,p5,p95,worst\n";
    for (const auto& [name, d] : s.metrics)
      csv << name << "," << d.count << "," << number_text(d.median) << "," << number_text(d.p5) << "," << number_text(d.p95)
          << "," << number_text(d.worst) << "\n";
  }
  std::ostringstream report;
  report << "# " << plan.name << "\n\nSweep file: `" << plan.file << "`; base test: `" << plan.base_test_file << "`.\n";
  // What the plan's "set" changed in every draw's test: without it a reader of the report sees the
  // base test's controller or duration, not the ones that ran.
  for (auto it = plan.settings.begin(); it != plan.settings.end(); ++it)
    report << "Set for every draw: `" << it.key() << "` = `" << it.value().dump() << "`.\n";
  report << "Monte Carlo: " << mc.draws << " seeded draws (seed " << mc.seed << ") of:\n\n";
  for (const MonteCarloParameter& q : mc.parameters) {
    report << "- `" << q.path << "`: ";
    if (q.kind == MonteCarloParameter::Kind::uniform) report << "uniform " << number_text(q.minimum) << " .. " << number_text(q.maximum);
    if (q.kind == MonteCarloParameter::Kind::normal) report << "normal, mean " << number_text(q.mean) << ", std " << number_text(q.deviation);
    if (q.kind == MonteCarloParameter::Kind::values) report << "one of " << q.values.size() << " values";
    report << (q.integer ? " (rounded to whole numbers)" : "") << "\n";
  }
  char line[256];
  std::snprintf(line, sizeof line, "\n**Stable: %zu of %zu draws (%.1f %%).** Distributions over the stable draws:\n\n", s.stable,
                s.draws, 100 * s.fraction_stable);
  report << line << "| metric | median | 5th percentile | 95th percentile | worst |\n|---|---|---|---|---|\n";
  for (const auto& [name, d] : s.metrics)
    report << "| " << name << " | " << number_text(d.median) << " | " << number_text(d.p5) << " | " << number_text(d.p95) << " | "
           << number_text(d.worst) << " |\n";
  report << "\nPercentiles: linear interpolation between order statistics (type 7). Every draw: `draws.csv`.\n";
  if (plots) {
    // Cumulative distributions of the two normalised RMS errors.
    const std::string csv_path = directory + "/cdf.csv";
    std::vector<double> rths, tracking;
    for (const MonteCarloDraw& d : draws)
      if (d.stable) {
        rths.push_back(d.metrics.normalised_rms_rths_error);
        tracking.push_back(d.metrics.normalised_rms_tracking_error);
      }
    std::sort(rths.begin(), rths.end());
    std::sort(tracking.begin(), tracking.end());
    {
      std::ofstream csv(csv_path);
      csv << "fraction,normalised_rms_rths_error,normalised_rms_tracking_error\n";
      for (std::size_t i = 0; i < rths.size(); ++i)
        csv << number_text(double(i + 1) / double(draws.size())) << "," << number_text(rths[i]) << "," << number_text(tracking[i]) << "\n";
    }
    PlotRequest request{csv_path, directory + "/cdf.png", plan.name + ": cumulative distribution over the draws",
                        "normalised RMS error", "fraction of all draws (stable ones)", {}};
    request.series.push_back({2, 1, "RTHS error", "lines"});
    request.series.push_back({3, 1, "tracking error", "lines"});
    request.log_x = true;
    plot(request);
    report << "\n![cumulative distributions](cdf.png)\n";
  }
  std::ofstream(directory + "/report.md") << report.str();
  return report.str();
}

}  // namespace rths::host
