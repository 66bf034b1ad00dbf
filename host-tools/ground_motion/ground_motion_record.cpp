#include "host-tools/ground_motion/ground_motion_record.hpp"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

namespace rths::host {
namespace {

// Parses a whole token as a finite number, or says why not.
bool parse_number(const std::string& token, double& value) {
  if (token.empty()) return false;
  errno = 0;
  char* end = nullptr;
  value = std::strtod(token.c_str(), &end);
  return end == token.c_str() + token.size() && errno == 0 && std::isfinite(value);
}

std::vector<std::string> split_tokens(const std::string& line) {
  std::vector<std::string> tokens;
  std::string current;
  for (char ch : line) {
    if (std::isspace(static_cast<unsigned char>(ch)) || ch == ',' || ch == '=') {
      if (!current.empty()) tokens.push_back(current);
      current.clear();
    } else {
      current += ch;
    }
  }
  if (!current.empty()) tokens.push_back(current);
  return tokens;
}

std::string upper(std::string text) {
  for (char& ch : text) ch = static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
  return text;
}

// Reads NPTS and DT from the AT2 header line, in either style.
void parse_at2_counts(const std::string& path, int line_number, const std::string& line, long& points,
                      double& time_step) {
  const std::vector<std::string> tokens = split_tokens(line);
  std::vector<double> numbers;
  bool named_style = false;
  points = -1;
  time_step = -1;
  for (std::size_t i = 0; i < tokens.size(); ++i) {
    const std::string token = upper(tokens[i]);
    if ((token == "NPTS" || token == "DT") && i + 1 < tokens.size()) {
      double value = 0;
      if (parse_number(tokens[i + 1], value)) {
        named_style = true;
        if (token == "NPTS") points = value > double(kMostRecordPoints) ? kMostRecordPoints + 1 : static_cast<long>(value);
        if (token == "DT") time_step = value;
        if (token == "NPTS" && value != std::floor(value))
          throw GroundMotionError(path, line_number, "NPTS is not a whole number: " + tokens[i + 1]);
      }
    }
  }
  if (!named_style) {  // "4000 0.0100 NPTS, DT": the first two numbers, in that order
    for (const std::string& token : tokens) {
      double value = 0;
      if (parse_number(token, value)) numbers.push_back(value);
    }
    if (numbers.size() < 2)
      throw GroundMotionError(path, line_number, "expected NPTS and DT on the fourth line, found: " + line);
    if (numbers[0] != std::floor(numbers[0]))
      throw GroundMotionError(path, line_number, "NPTS is not a whole number: " + line);
    points = numbers[0] > double(kMostRecordPoints) ? kMostRecordPoints + 1 : static_cast<long>(numbers[0]);
    time_step = numbers[1];
  }
  if (points <= 0) throw GroundMotionError(path, line_number, "NPTS missing or not positive: " + line);
  if (points > kMostRecordPoints)
    throw GroundMotionError(path, line_number, "NPTS must be 1 to " + std::to_string(kMostRecordPoints) + ": " + line);
  if (!(time_step > 0)) throw GroundMotionError(path, line_number, "DT missing or not positive: " + line);
  if (!(time_step >= kLeastTimeStep && time_step <= kMostTimeStep))
    throw GroundMotionError(path, line_number, "DT must be in [1e-05, 1] s: " + line);
}

std::ifstream open_or_throw(const std::string& path) {
  std::ifstream stream(path);
  if (!stream) throw GroundMotionError(path, 0, "cannot open the file");
  return stream;
}

}  // namespace

GroundMotionError::GroundMotionError(const std::string& file, int line, const std::string& problem)
    : std::runtime_error(file + (line > 0 ? ":" + std::to_string(line) : std::string()) + ": " + problem) {}

double GroundMotionRecord::peak_ground_acceleration() const {
  double peak = 0;
  for (double value : samples) peak = std::max(peak, std::fabs(value));
  return peak;
}

int GroundMotionRecord::peak_index() const {
  int index = 0;
  for (std::size_t i = 0; i < samples.size(); ++i)
    if (std::fabs(samples[i]) > std::fabs(samples[index])) index = static_cast<int>(i);
  return index;
}

GroundMotionRecord read_peer_at2(const std::string& path) {
  std::ifstream stream = open_or_throw(path);
  GroundMotionRecord record;
  record.source = path;
  std::string line;
  int line_number = 0;
  for (int header = 0; header < 3; ++header) {
    if (!std::getline(stream, line))
      throw GroundMotionError(path, line_number + 1, "file ends inside the AT2 header (expected 4 header lines)");
    ++line_number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    record.description += (header ? "\n" : "") + line;
  }
  if (!std::getline(stream, line)) throw GroundMotionError(path, 4, "file ends before the NPTS/DT line");
  ++line_number;
  long points = 0;
  parse_at2_counts(path, line_number, line, points, record.time_step);
  record.samples.reserve(static_cast<std::size_t>(points));
  while (std::getline(stream, line)) {
    ++line_number;
    for (const std::string& token : split_tokens(line)) {
      double value = 0;
      if (!parse_number(token, value))
        throw GroundMotionError(path, line_number, "not a number: '" + token + "'");
      if (static_cast<long>(record.samples.size()) == points)
        throw GroundMotionError(path, line_number,
                                "more values than NPTS = " + std::to_string(points) + " declares");
      record.samples.push_back(value);
    }
  }
  if (static_cast<long>(record.samples.size()) != points)
    throw GroundMotionError(path, line_number,
                            "file is truncated: NPTS = " + std::to_string(points) + " but only " +
                                std::to_string(record.samples.size()) + " values");
  return record;
}

GroundMotionRecord read_one_column(const std::string& path, double time_step) {
  if (!(time_step >= kLeastTimeStep && time_step <= kMostTimeStep))
    throw GroundMotionError(path, 0, "a one-column record needs a time step in [1e-05, 1] s");
  std::ifstream stream = open_or_throw(path);
  GroundMotionRecord record;
  record.source = path;
  record.time_step = time_step;
  std::string line;
  int line_number = 0;
  while (std::getline(stream, line)) {
    ++line_number;
    const std::vector<std::string> tokens = split_tokens(line);
    if (tokens.empty()) continue;
    if (tokens.size() != 1)
      throw GroundMotionError(path, line_number, "expected one value per line, found " + std::to_string(tokens.size()));
    double value = 0;
    if (!parse_number(tokens[0], value)) throw GroundMotionError(path, line_number, "not a number: '" + tokens[0] + "'");
    if (static_cast<long>(record.samples.size()) == kMostRecordPoints)
      throw GroundMotionError(path, line_number, "more than " + std::to_string(kMostRecordPoints) + " samples");
    record.samples.push_back(value);
  }
  if (record.samples.empty()) throw GroundMotionError(path, line_number, "no samples in the file");
  return record;
}

GroundMotionRecord read_ground_motion(const std::string& path, double time_step_for_one_column) {
  const std::string extension = path.size() >= 4 ? upper(path.substr(path.size() - 4)) : "";
  if (extension == ".AT2") return read_peer_at2(path);
  return read_one_column(path, time_step_for_one_column);
}

std::vector<double> resample_linear(const GroundMotionRecord& record, double tick_period) {
  std::vector<double> resampled;
  if (record.samples.empty() || !(tick_period > 0)) return resampled;
  const double duration = record.time_step * static_cast<double>(record.samples.size() - 1);
  const auto ticks = static_cast<std::size_t>(std::floor(duration / tick_period + 1e-9)) + 1;
  resampled.reserve(ticks);
  for (std::size_t k = 0; k < ticks; ++k) {
    const double position = static_cast<double>(k) * tick_period / record.time_step;
    // A tick that falls on an original sample (to round-off in the ratio of the periods) takes
    // that sample exactly, not an interpolation that is off in the last bits.
    const double nearest = std::round(position);
    if (std::fabs(position - nearest) <= 1e-9 * std::max(1.0, position) &&
        nearest < static_cast<double>(record.samples.size())) {
      resampled.push_back(record.samples[static_cast<std::size_t>(nearest)]);
      continue;
    }
    auto index = static_cast<std::size_t>(std::floor(position));
    if (index >= record.samples.size() - 1) {
      resampled.push_back(record.samples.back());
      continue;
    }
    const double fraction = position - static_cast<double>(index);
    resampled.push_back(record.samples[index] + fraction * (record.samples[index + 1] - record.samples[index]));
  }
  return resampled;
}

std::vector<double> scaled_samples(const std::vector<double>& samples_g, double units_per_g, double factor) {
  std::vector<double> scaled(samples_g.size());
  for (std::size_t i = 0; i < samples_g.size(); ++i) scaled[i] = samples_g[i] * units_per_g * factor;
  return scaled;
}

double factor_for_target_pga(const GroundMotionRecord& record, double target_pga_g) {
  const double peak = record.peak_ground_acceleration();
  if (!(peak > 0)) throw GroundMotionError(record.source, 0, "record has zero peak acceleration; cannot scale to a PGA");
  return target_pga_g / peak;
}

}  // namespace rths::host
