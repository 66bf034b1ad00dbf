#pragma once
#include <string>
#include <vector>
// PNG plots from CSV files through gnuplot (Debian gnuplot-nox): a plotting program that
// already exists beats a rasteriser of our own, and the CSV stays the primary result, so a lab
// can re-plot it with anything.
namespace rths::host {

struct PlotSeries {
  int x_column;       // 1-based CSV column
  int y_column;
  std::string label;
  std::string style = "lines";  // gnuplot style: lines, points, linespoints
};

struct PlotRequest {
  std::string csv_path;
  std::string png_path;
  std::string title;
  std::string x_label;
  std::string y_label;
  std::vector<PlotSeries> series;
  bool log_x = false;
  bool log_y = false;
  // The x column holds names, not numbers (a sweep whose first axis is the controller): the
  // points go at 0, 1, 2, ... in the CSV's order, each tic named by its x field.
  bool categorical_x = false;
  int width = 1000;
  int height = 500;
};

// Writes PNG via gnuplot; throws std::runtime_error naming the plot when gnuplot is missing or
// fails. The gnuplot script is kept beside the PNG (.gp) so a plot can be reproduced by hand.
void plot(const PlotRequest& request);

bool gnuplot_available();

}  // namespace rths::host
