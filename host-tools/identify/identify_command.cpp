#include "host-tools/identify/identify_command.hpp"

#include <CLI/CLI.hpp>
#include <cmath>
#include <filesystem>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

#include "host-tools/command_line/out_directory.hpp"
#include "host-tools/command_line/usage_error.hpp"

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

namespace {

struct IdentifyArguments {
  std::string path, out, command_column = "command", displacement_column = "displacement";
  FitOptions options;
  std::vector<double> band;
  double rate = 1024;
  bool json = false;
};

int identify(IdentifyArguments arguments);

}  // namespace

SubcommandAction add_identify_subcommand(CLI::App& rths) {
  auto arguments = std::make_shared<IdentifyArguments>();
  CLI::App* identify_app = rths.add_subcommand("identify", "fit a transfer function to a command/displacement log (CSV)");
  identify_app->add_option("LOG.csv", arguments->path, "the log: a header row naming the columns, then one row per tick")->required();
  identify_app->add_option("--poles", arguments->options.poles, "poles of the fitted G(s)")->check(CLI::PositiveNumber);
  identify_app->add_option("--zeros", arguments->options.zeros, "zeros of the fitted G(s)")->check(CLI::NonNegativeNumber);
  identify_app->add_option("--band", arguments->band, "the fitted band, LOW HIGH in Hz")
      ->expected(2)
      ->default_str(CLI::detail::to_string(arguments->options.band_low_hz) + " " +
                    CLI::detail::to_string(arguments->options.band_high_hz));
  identify_app->add_option("--rate", arguments->rate, "sample rate (Hz) when the log has no time column")
      ->check(CLI::PositiveNumber);
  identify_app->add_option("--command", arguments->command_column, "the column the DAC sent");
  identify_app->add_option("--displacement", arguments->displacement_column,
                           "the column the LVDT read (\"measured_displacement\" is taken too)");
  add_out_option(*identify_app, arguments->out, "fit.json, the fit in the plant format of design files");
  identify_app->add_flag("--json", arguments->json, "print the fit as JSON (for scripts) instead of text");
  return [arguments] { return identify(*arguments); };
}

int identify_command(const std::vector<std::string>& arguments) { return run_single_subcommand(add_identify_subcommand, arguments); }

namespace {

int identify(IdentifyArguments arguments) {
  if (arguments.band.size() == 2) {
    if (!(arguments.band[0] > 0 && arguments.band[1] > arguments.band[0]))
      throw UsageError("--band: LOW must be positive and below HIGH, found " + CLI::detail::to_string(arguments.band[0]) + " " +
                       CLI::detail::to_string(arguments.band[1]));
    arguments.options.band_low_hz = arguments.band[0];
    arguments.options.band_high_hz = arguments.band[1];
  }
  if (arguments.options.zeros > arguments.options.poles)
    throw UsageError("--zeros: at most as many as --poles (" + std::to_string(arguments.options.poles) + "), found " +
                     std::to_string(arguments.options.zeros));
  const std::string& path = arguments.path;
  const std::string& command_column = arguments.command_column;
  const std::string& displacement_column = arguments.displacement_column;
  const double rate = arguments.rate;
  FitOptions& options = arguments.options;
  const CommandLog log = read_command_log(path, command_column, displacement_column, rate);
  const FitResult fit = fit_transfer_function(log.command, log.displacement, log.sample_rate_hz, options);
  const nlohmann::json fit_json{{"numerator", fit.numerator}, {"denominator", fit.denominator}};
  const std::string out = out_directory_for(arguments.out, path);
  std::filesystem::create_directories(out);
  {
    std::ofstream stream(out + "/fit.json");
    stream << fit_json.dump(2) << "\n";
    if (!stream) throw std::runtime_error(out + "/fit.json: cannot write");
  }
  if (arguments.json) {
    std::cout << nlohmann::json{{"log", path},
                                {"samples", log.command.size()},
                                {"sample_rate_hz", log.sample_rate_hz},
                                {"band_hz", {options.band_low_hz, options.band_high_hz}},
                                {"poles", options.poles},
                                {"zeros", options.zeros},
                                {"numerator", fit.numerator},
                                {"denominator", fit.denominator},
                                {"dc_gain", fit.numerator.back() / fit.denominator.back()},
                                {"relative_error", fit.relative_error},
                                {"iterations", fit.iterations},
                                {"fit_file", out + "/fit.json"}}
                     .dump(2)
              << "\n";
    return 0;
  }
  std::printf("identified from %s (%zu samples at %.4g Hz, band %.3g-%.3g Hz): %d poles, %d zeros\n", path.c_str(),
              log.command.size(), log.sample_rate_hz, options.band_low_hz, options.band_high_hz, options.poles, options.zeros);
  std::printf("numerator:  ");
  for (double c : fit.numerator) std::printf(" %.6g", c);
  std::printf("\ndenominator:");
  for (double c : fit.denominator) std::printf(" %.6g", c);
  std::printf("\nDC gain %.4f, relative fit error %.3e over the band, %d iterations\n",
              fit.numerator.back() / fit.denominator.back(), fit.relative_error, fit.iterations);
  std::printf("fit: %s/fit.json\n", out.c_str());
  return 0;
}

}  // namespace
}  // namespace rths::host
