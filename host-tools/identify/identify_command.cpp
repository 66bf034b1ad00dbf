#include "host-tools/identify/identify_command.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

#include "host-tools/report/atomic_file.hpp"

namespace rths::host {
namespace {

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream stream(line);
  std::string cell;
  while (std::getline(stream, cell, ',')) {
    while (!cell.empty() && (cell.back() == '\r' || cell.back() == ' ')) cell.pop_back();
    while (!cell.empty() && cell.front() == ' ') cell.erase(cell.begin());
    cells.push_back(cell);
  }
  return cells;
}

}  // namespace

CommandLog read_command_log(const std::string& path, const std::string& command_column,
                            const std::string& displacement_column, double fallback_rate_hz) {
  std::ifstream stream(path);
  if (!stream) throw std::runtime_error(path + ": cannot open the log");
  std::string line;
  if (!std::getline(stream, line)) throw std::runtime_error(path + ": empty file (expected a header row)");
  const std::vector<std::string> header = split(line);
  const auto find = [&](const std::vector<std::string>& names) {
    for (const std::string& name : names)
      for (std::size_t i = 0; i < header.size(); ++i)
        if (header[i] == name) return static_cast<int>(i);
    return -1;
  };
  const int c = find({command_column});
  const int d = find(displacement_column == "displacement" ? std::vector<std::string>{"displacement", "measured_displacement"}
                                                           : std::vector<std::string>{displacement_column});
  const int t = find({"time", "time_s"});
  if (c < 0) throw std::runtime_error(path + ": no column '" + command_column + "' in the header");
  if (d < 0) throw std::runtime_error(path + ": no column '" + displacement_column + "' in the header");
  CommandLog log;
  std::vector<double> time;
  int row = 1;
  while (std::getline(stream, line)) {
    ++row;
    if (line.empty()) continue;
    const std::vector<std::string> cells = split(line);
    const auto value = [&](int column, const std::string& name) {
      if (column >= static_cast<int>(cells.size()))
        throw std::runtime_error(path + ": row " + std::to_string(row) + ": missing column '" + name + "'");
      char* end = nullptr;
      const double v = std::strtod(cells[column].c_str(), &end);
      if (end == cells[column].c_str() || *end != '\0' || !std::isfinite(v))
        throw std::runtime_error(path + ": row " + std::to_string(row) + ", column '" + name + "': not a finite number: '" +
                                 cells[column] + "'");
      return v;
    };
    log.command.push_back(value(c, command_column));
    log.displacement.push_back(value(d, header[d]));
    if (t >= 0) time.push_back(value(t, header[t]));
  }
  if (t >= 0 && time.size() >= 2) {
    const double step = (time.back() - time.front()) / double(time.size() - 1);
    if (!(step > 0)) throw std::runtime_error(path + ": column 'time' does not increase");
    log.sample_rate_hz = 1.0 / step;
  } else {
    log.sample_rate_hz = fallback_rate_hz;
  }
  return log;
}

int identify_command(const std::vector<std::string>& arguments) {
  const char* usage =
      "usage: rths identify LOG.csv [--poles N] [--zeros M] [--band LOW HIGH] [--rate HZ] [--command COL] "
      "[--displacement COL] [--out FIT.json]\n";
  std::string path, out, command_column = "command", displacement_column = "displacement";
  FitOptions options;
  double rate = 1024;
  try {
    for (std::size_t i = 0; i < arguments.size(); ++i) {
      const std::string& a = arguments[i];
      const auto next = [&]() -> const std::string& {
        if (i + 1 >= arguments.size()) throw std::invalid_argument(a + " needs a value");
        return arguments[++i];
      };
      if (a == "--poles") options.poles = std::stoi(next());
      else if (a == "--zeros") options.zeros = std::stoi(next());
      else if (a == "--band") { options.band_low_hz = std::stod(next()); options.band_high_hz = std::stod(next()); }
      else if (a == "--rate") rate = std::stod(next());
      else if (a == "--command") command_column = next();
      else if (a == "--displacement") displacement_column = next();
      else if (a == "--out") out = next();
      else if (path.empty() && a.rfind("--", 0) != 0) path = a;
      else throw std::invalid_argument("unknown argument '" + a + "'");
    }
  } catch (const std::exception& e) {
    std::cerr << "rths identify: " << e.what() << "\n" << usage;
    return 2;
  }
  if (path.empty()) {
    std::cerr << usage;
    return 2;
  }
  const CommandLog log = read_command_log(path, command_column, displacement_column, rate);
  const FitResult fit = fit_transfer_function(log.command, log.displacement, log.sample_rate_hz, options);
  if (!(fit.relative_error < kMostUsefulFitError)) {
    std::fprintf(stderr, "rths identify: %s: relative fit error %.3g over the band (limit %.2g): no model with %d poles and %d zeros fits\n",
                 path.c_str(), fit.relative_error, kMostUsefulFitError, options.poles, options.zeros);
    return 1;
  }
  std::printf("identified from %s (%zu samples at %.4g Hz, band %.3g-%.3g Hz): %d poles, %d zeros\n", path.c_str(),
              log.command.size(), log.sample_rate_hz, options.band_low_hz, options.band_high_hz, options.poles, options.zeros);
  std::printf("numerator:  ");
  for (double c : fit.numerator) std::printf(" %.6g", c);
  std::printf("\ndenominator:");
  for (double c : fit.denominator) std::printf(" %.6g", c);
  std::printf("\nDC gain %.4f, relative fit error %.3e over the band, %d iterations\n",
              fit.numerator.back() / fit.denominator.back(), fit.relative_error, fit.iterations);
  if (!out.empty()) {
    write_file_atomically(out, nlohmann::json{{"numerator", fit.numerator}, {"denominator", fit.denominator}}.dump(2) + "\n");
  }
  return 0;
}

}  // namespace rths::host
