#pragma once
#include <string>

#include "host-tools/analysis/analysis_file.hpp"
// `rths analyze` for an MDOF partition ("recipe": "mdof"): for each strategy and each value of
// the swept parameter, the tick-exact loop's stability (spectral radius) and the RTHS error Es
// around the first mode; printed, and written to OUT/mdof_sweep.csv and OUT/summary.json.
namespace rths::host {

int mdof_analysis_report(const AnalysisSetup& setup, const std::string& out);

}  // namespace rths::host
