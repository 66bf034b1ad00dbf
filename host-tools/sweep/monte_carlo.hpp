#pragma once
#include <string>
#include <vector>

#include "host-tools/run/rths_metrics.hpp"
#include "host-tools/sweep/sweep_file.hpp"
// The report of a Monte Carlo sweep (sweep_file.hpp, "monte_carlo"): for each error metric the
// median, 5th and 95th percentiles and the worst over the stable draws (an unstable draw has no
// accuracy to speak of; it counts in the fraction stable), a CSV of every draw, the cumulative
// distributions as a plot, and a Markdown report.
namespace rths::host {

// Percentiles by linear interpolation between order statistics (Hyndman and Fan's type 7, the
// default of R and NumPy): p in [0, 1].
double percentile(std::vector<double> values, double p);

struct Distribution {
  std::size_t count = 0;
  double median = NAN, p5 = NAN, p95 = NAN, worst = NAN;  // worst: the largest
};
Distribution distribution_of(const std::vector<double>& values);

struct MonteCarloDraw {
  bool stable = false;
  std::string reason;
  RthsMetrics metrics;
};

struct MonteCarloSummary {
  std::size_t draws = 0, stable = 0;
  double fraction_stable = 0;
  std::vector<std::pair<std::string, Distribution>> metrics;  // name, distribution over stable draws
};

MonteCarloSummary summarise_monte_carlo(const std::vector<MonteCarloDraw>& draws);

// Writes draws.csv, distributions.csv, report.md (and cdf.png with plots) into `directory`;
// returns the report's text up to its table of draws.
std::string write_monte_carlo_outputs(const SweepPlan& plan, const std::vector<MonteCarloDraw>& draws,
                                      const std::string& directory, bool plots);

}  // namespace rths::host
