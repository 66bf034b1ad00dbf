#include "host-tools/identify/identify_command.hpp"

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

#include "host-tools/command_line/out_directory.hpp"
#include "host-tools/command_line/usage_error.hpp"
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

namespace {

void print_fit(const FitResult& fit, std::FILE* text) {
  std::fprintf(text, "numerator:  ");
  for (double c : fit.numerator) std::fprintf(text, " %.6g", c);
  std::fprintf(text, "\ndenominator:");
  for (double c : fit.denominator) std::fprintf(text, " %.6g", c);
  std::fprintf(text, "\nDC gain %.4f, relative fit error %.3e over the band, %d iterations\n",
              fit.numerator.back() / fit.denominator.back(), fit.relative_error, fit.iterations);
  std::fprintf(text, "fit error per band:");
  for (const BandError& b : fit.band_errors) std::fprintf(text, "  %.3g-%.3g Hz %.2e", b.low_hz, b.high_hz, b.relative_error);
  std::fprintf(text, "\npoles:");
  for (const auto& p : fit.poles) {
    if (p.imag() < 0) continue;
    const double w = std::abs(p);
    if (p.imag() == 0) std::fprintf(text, "  real %.4g (%.3f Hz)%s", p.real(), w / (2 * M_PI), p.real() < 0 ? "" : " UNSTABLE");
    else std::fprintf(text, "  %.3f Hz damping %.4f%s", w / (2 * M_PI), -p.real() / w, p.real() < 0 ? "" : " UNSTABLE");
  }
  std::fprintf(text, "\n");
}

struct IdentifyArguments {
  std::string path, out, command_column = "command", displacement_column = "displacement";
  FitOptions options;
  std::vector<double> band;
  std::vector<int> orders;
  double rate = 1024;
  bool poles_given = false;
  bool json = false;
};

int identify(IdentifyArguments arguments);

}  // namespace

SubcommandAction add_identify_subcommand(CLI::App& rths) {
  auto arguments = std::make_shared<IdentifyArguments>();
  arguments->options.frequencies = 600;
  CLI::App* identify_app = rths.add_subcommand("identify", "fit a transfer function to a command/displacement log (CSV)");
  identify_app->add_option("LOG.csv", arguments->path, "the log: a header row naming the columns, then one row per tick")->required();
  identify_app->add_option("--poles", arguments->options.poles, "poles of the fitted G(s); without it the order is chosen (--orders)")
      ->check(CLI::Range(1, 20));
  identify_app->add_option("--orders", arguments->orders, "pole counts to choose from by validation error: MIN MAX")
      ->expected(2)
      ->default_str("2 8");
  identify_app->add_option("--zeros", arguments->options.zeros, "zeros of the fitted G(s)")->check(CLI::NonNegativeNumber);
  identify_app->add_option("--frequencies", arguments->options.frequencies, "points of the fit's frequency grid")
      ->check(CLI::Range(8, 100000));
  identify_app->add_option("--band", arguments->band, "the fitted band, LOW HIGH in Hz")
      ->expected(2)
      ->default_str("where the command has energy");
  identify_app->add_option("--rate", arguments->rate, "sample rate (Hz) when the log has no time column")
      ->check(CLI::PositiveNumber);
  identify_app->add_option("--command", arguments->command_column, "the column the DAC sent");
  identify_app->add_option("--displacement", arguments->displacement_column,
                           "the column the LVDT read (\"measured_displacement\" is taken too)");
  add_out_option(*identify_app, arguments->out, "fit.json, the fit in the plant format of design files");
  identify_app->add_flag("--json", arguments->json, "print the fit as JSON (for scripts) instead of text");
  return [arguments, identify_app] {
    arguments->poles_given = identify_app->count("--poles") > 0;
    return identify(*arguments);
  };
}

int identify_command(const std::vector<std::string>& arguments) { return run_single_subcommand(add_identify_subcommand, arguments); }

namespace {

int identify(IdentifyArguments arguments) {
  const bool band_given = arguments.band.size() == 2;
  if (band_given) {
    if (!(arguments.band[0] > 0 && arguments.band[1] > arguments.band[0]))
      throw UsageError("--band: LOW must be positive and below HIGH, found " + CLI::detail::to_string(arguments.band[0]) + " " +
                       CLI::detail::to_string(arguments.band[1]));
    arguments.options.band_low_hz = arguments.band[0];
    arguments.options.band_high_hz = arguments.band[1];
  }
  int min_poles = 2, max_poles = 8;
  if (arguments.orders.size() == 2) {
    min_poles = arguments.orders[0];
    max_poles = arguments.orders[1];
    if (!(min_poles >= 1 && max_poles >= min_poles && max_poles <= 20))
      throw UsageError("--orders: MIN MAX with 1 <= MIN <= MAX <= 20, found " + std::to_string(min_poles) + " " +
                       std::to_string(max_poles));
  }
  const bool poles_given = arguments.poles_given;
  if (poles_given && arguments.options.zeros > arguments.options.poles)
    throw UsageError("--zeros: at most as many as --poles (" + std::to_string(arguments.options.poles) + "), found " +
                     std::to_string(arguments.options.zeros));
  const std::string& path = arguments.path;
  const std::string out = out_directory_for(arguments.out, arguments.path);
  // With --json, stdout holds the JSON alone and the text goes to stderr.
  std::FILE* const text = arguments.json ? stderr : stdout;
  const std::string& command_column = arguments.command_column;
  const std::string& displacement_column = arguments.displacement_column;
  const double rate = arguments.rate;
  FitOptions& options = arguments.options;
  const CommandLog log = read_command_log(path, command_column, displacement_column, rate);
  double command_range = 0;
  for (double value : log.command) command_range = std::max(command_range, std::fabs(value - log.command.front()));
  if (!(command_range > 0))
    throw std::runtime_error(path + ": the command is constant: nothing excites the actuator to identify");
  if (!band_given) {
    band_with_energy(log.command, log.sample_rate_hz, options.band_low_hz, options.band_high_hz);
    std::fprintf(text, "band from the log: %.3g-%.3g Hz (the command's spectrum within 30 dB of its peak)\n", options.band_low_hz,
                options.band_high_hz);
  }
  FitResult fit;
  if (poles_given) {
    fit = fit_transfer_function(log.command, log.displacement, log.sample_rate_hz, options);
  } else {
    const OrderSelection selection =
        select_model_order(log.command, log.displacement, log.sample_rate_hz, options, min_poles, max_poles);
    std::fprintf(text, "model order by validation error (fit on every other frequency, judged on the rest; the smallest stable "
                "order within 5 %% of the best):\n");
    for (std::size_t i = 0; i < selection.candidates.size(); ++i)
      std::fprintf(text, "  %d poles: validation error %.3e%s%s\n", selection.candidate_poles[i], selection.candidates[i].validation_error,
                  selection.candidates[i].stable ? "" : " (UNSTABLE fit, excluded)",
                  selection.candidate_poles[i] == selection.chosen_poles ? "  <- chosen" : "");
    fit = selection.chosen;
    options.poles = selection.chosen_poles;
  }
  std::fprintf(text, "identified from %s (%zu samples at %.4g Hz, band %.3g-%.3g Hz): %d poles, %d zeros\n", path.c_str(),
              log.command.size(), log.sample_rate_hz, options.band_low_hz, options.band_high_hz, options.poles, options.zeros);
  print_fit(fit, text);
  if (!fit.stable) {
    std::fprintf(stderr, "rths identify: %s: refused: the %d-pole fit is UNSTABLE (a pole on or right of the imaginary axis); "
                         "nothing written. Try another order (--orders MIN MAX picks one by validation error) or band.\n",
                 path.c_str(), options.poles);
    return 3;
  }
  if (!(fit.relative_error < kMostUsefulFitError)) {
    std::fprintf(stderr, "rths identify: %s: refused: relative fit error %.3g over the band (limit %.2g): no model with %d poles "
                         "and %d zeros fits; nothing written\n",
                 path.c_str(), fit.relative_error, kMostUsefulFitError, options.poles, options.zeros);
    return 3;
  }
  std::filesystem::create_directories(out);
  const std::string fit_file = out + "/fit.json";
  write_file_atomically(fit_file, nlohmann::json{{"numerator", fit.numerator}, {"denominator", fit.denominator}}.dump(2) + "\n");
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
                                {"fit_file", fit_file}}
                     .dump(2)
              << "\n";
  } else {
    std::printf("fit: %s\n", fit_file.c_str());
  }
  return 0;
}

}  // namespace

}  // namespace rths::host
