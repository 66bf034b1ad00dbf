#pragma once
#include <string>
// A hand-written gnuplot script run as it is (the analysis figures: several plots, expressions
// on columns), beside plot() (gnuplot_plot.hpp) for the simple CSV plots. Both report a problem
// the same way: std::runtime_error naming the file. The script is written before gnuplot is
// looked for, so it can be run by hand where gnuplot is missing.
namespace rths::host {

// Writes `script` to script_path and runs gnuplot on it in that folder. Throws
// std::runtime_error naming script_path when the script cannot be written, gnuplot is missing
// (install gnuplot-nox: host-tools/setup-debian.sh) or gnuplot fails.
void run_gnuplot_script(const std::string& script_path, const std::string& script);

// The opening every analysis figure shares: a PNG of width x height, comma-separated tables, the
// key outside on the right, a grid.
std::string analysis_figure_preamble(int width, int height);

}  // namespace rths::host
