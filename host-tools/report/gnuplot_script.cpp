#include "host-tools/report/gnuplot_script.hpp"

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "host-tools/report/gnuplot_plot.hpp"  // gnuplot_available()

namespace rths::host {

void run_gnuplot_script(const std::string& script_path, const std::string& script) {
  {
    std::ofstream stream(script_path);
    stream << script;
    stream.close();
    if (!stream) throw std::runtime_error(script_path + ": cannot write the gnuplot script");
  }
  if (!gnuplot_available())
    throw std::runtime_error(script_path + ": written, but gnuplot not found (install gnuplot-nox: host-tools/setup-debian.sh); no PNG made");
  const std::filesystem::path path(script_path);
  const std::string command = "cd '" + path.parent_path().string() + "' && gnuplot '" + path.filename().string() + "' 2>&1";
  if (std::system(command.c_str()) != 0) throw std::runtime_error(script_path + ": gnuplot failed");
}

std::string analysis_figure_preamble(int width, int height) {
  return "set terminal pngcairo size " + std::to_string(width) + "," + std::to_string(height) +
         " noenhanced\nset datafile separator ','\nset key outside right\nset grid\n";
}

}  // namespace rths::host
