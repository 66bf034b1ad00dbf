#include "host-tools/report/gnuplot_plot.hpp"

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <stdexcept>

namespace rths::host {
namespace {

std::string quoted(const std::string& text) {
  std::string result = "'";
  for (char ch : text) result += ch == '\'' ? std::string("''") : std::string(1, ch);
  return result + "'";
}

}  // namespace

bool gnuplot_available() { return std::system("command -v gnuplot >/dev/null 2>&1") == 0; }

void plot(const PlotRequest& request) {
  if (!gnuplot_available())
    throw std::runtime_error(request.png_path + ": gnuplot not found (install gnuplot-nox: host-tools/setup-debian.sh)");
  const std::string script_path = request.png_path.substr(0, request.png_path.rfind('.')) + ".gp";
  // gnuplot draws under a temporary name, renamed into place only when it succeeded.
  const std::string partial = request.png_path + ".partial-plot";
  {
    std::ofstream script(script_path);
    script << "set terminal pngcairo size " << request.width << "," << request.height << " font 'sans,10'\n"
           << "set output " << quoted(partial) << "\n"
           << "set datafile separator ','\n"
           << "set key autotitle columnhead\n"
           << "set termoption noenhanced\n"
           << "set grid\n"
           << "set title " << quoted(request.title) << "\n"
           << "set xlabel " << quoted(request.x_label) << "\n"
           << "set ylabel " << quoted(request.y_label) << "\n";
    if (request.log_x && !request.categorical_x) script << "set logscale x\n";
    if (request.categorical_x) script << "set offsets 0.25, 0.25, 0, 0\nset xtics rotate by -20\n";
    if (request.log_y) script << "set logscale y\n";
    script << "plot ";
    for (std::size_t i = 0; i < request.series.size(); ++i) {
      const PlotSeries& s = request.series[i];
      script << (i ? ", \\\n     " : "") << quoted(request.csv_path) << " using ";
      if (request.categorical_x)
        script << "0:" << s.y_column << ":xtic(" << s.x_column << ")";
      else
        script << s.x_column << ":" << s.y_column;
      script << " with " << s.style << " title " << quoted(s.label);
    }
    script << "\n";
    script.close();
    if (!script) throw std::runtime_error(script_path + ": write failed");
  }
  const std::string command = "gnuplot " + quoted(script_path) + " 2>" + quoted(script_path + ".log");
  if (std::system(command.c_str()) != 0) {
    std::remove(partial.c_str());
    throw std::runtime_error(request.png_path + ": gnuplot failed (see " + script_path + ".log)");
  }
  if (std::rename(partial.c_str(), request.png_path.c_str()) != 0)
    throw std::runtime_error(request.png_path + ": cannot rename the plot into place");
}

}  // namespace rths::host
