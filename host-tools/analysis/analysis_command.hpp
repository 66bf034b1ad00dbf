#pragma once
#include "host-tools/command_line/subcommand.hpp"
#include <string>
#include <vector>

#include "host-tools/analysis/adaptive_equilibrium.hpp"
#include "host-tools/analysis/analysis_file.hpp"
#include "host-tools/analysis/reference_path_bound.hpp"
// `rths analyze ANALYSIS.json [--out DIR]`: for each strategy over the sweep: stability
// (discrete, tick-exact; continuous), Es, tracking amplitude and delay, delay bounds, the
// stability limit; CSV tables, a JSON summary and PNG figures like the thesis's Figures 5, 7,
// 8, 9 and 10 in DIR (default: out/<stem>).
namespace rths::host {

struct StrategySweep {
  std::string name;
  std::vector<AnalysisPoint> points;
  StabilityLimit discrete_limit, continuous_limit;
  // Which pole ends the discrete range: the tick-exact loop's largest eigenvalue just beyond
  // the limit, its frequency |arg z| / (2 pi T) and its radius (NAN without a limit).
  double escaping_pole_hz = NAN, escaping_pole_radius = NAN;
  // An adaptive set (kFlagAdaptiveTracking) is analysed at every w as the linear loop its stage
  // settles to there (adaptive_equilibrium.hpp): the stage's amplitude and lead per point.
  bool adaptive = false;
  std::vector<AdaptiveEquilibrium> equilibria;
  // |x_m/x_d| above 50 Hz: the image as designed (for an adaptive set, the feedback alone, the
  // stage at (1, 0)), and for an adaptive set the worst over the stage's equilibria of the
  // sweep with the w whose equilibrium it is (its own gain |a + L (1 - z^-1)| multiplies the
  // feedback's: a + 2 L at Nyquist for a positive lead).
  TrackingPeak tracking_peak_above_50_hz;
  TrackingPeak tracking_peak_above_50_hz_with_stage;
  double tracking_peak_equilibrium_of_hz = NAN;
  // The least lag any reference path before this image's feedback can have with |x_m/x_d| held
  // to 1 up to kBoundBandHz and to 1.5 from 50 Hz (reference_path_bound.hpp), at kBoundAtHz.
  ReferencePathBound reference_path_bound;
};
inline constexpr double kBoundBandHz = 30, kBoundCapFromHz = 50, kBoundCap = 1.5, kBoundMaxGain = 10;
inline constexpr double kBoundAtHz[] = {5, 10, 20, 30};

std::vector<StrategySweep> run_analysis(const AnalysisSetup& setup);

SubcommandAction add_analyze_subcommand(CLI::App& rths);
int analysis_command(const std::vector<std::string>& arguments);  // the same, in-process (usage errors return 2)

}  // namespace rths::host
