#include "host-tools/config/json_fields.hpp"

#include <cmath>
#include <cstdint>
#include <fstream>
#include <limits>
#include <sstream>

namespace rths::host {
namespace {

std::string bound_text(double value) {
  std::ostringstream text;
  text << value;
  return text.str();
}

}  // namespace

std::string Range::text() const {
  std::string result = (low_open ? "(" : "[") + bound_text(low) + ", " + bound_text(high) + (high_open ? ")" : "]");
  if (unit != nullptr && *unit != '\0') result += std::string(" ") + unit;
  return result;
}

std::string JsonFields::pointer_token(const std::string& key) {
  std::string token;
  for (char c : key) {
    if (c == '~') token += "~0";
    else if (c == '/') token += "~1";
    else token += c;
  }
  return token;
}

std::string quoted_value(const nlohmann::json& value) {
  std::string text = value.dump();
  if (text.size() > 60) text = text.substr(0, 57) + "...";
  return text;
}

const nlohmann::json& JsonFields::raw(const std::string& key) const {
  if (!has(key)) fail(field_path(key), "is missing");
  return object_.at(key);
}

double JsonFields::number(const std::string& key) const {
  const nlohmann::json& value = raw(key);
  if (!value.is_number()) fail(field_path(key), "must be a number, found " + value.dump());
  const double result = value.get<double>();
  if (!std::isfinite(result)) fail(field_path(key), "must be finite");
  return result;
}

double JsonFields::positive(const std::string& key) const {
  const double value = number(key);
  if (!(value > 0)) fail(field_path(key), "must be positive, found " + raw(key).dump());
  return value;
}

double JsonFields::non_negative(const std::string& key) const {
  const double value = number(key);
  if (!(value >= 0)) fail(field_path(key), "must not be negative, found " + raw(key).dump());
  return value;
}

double JsonFields::number_in(const std::string& key, const Range& range) const {
  const double value = number(key);
  if (!range.contains(value))
    fail(field_path(key), "must be in " + range.text() + ", found " + quoted_value(raw(key)));
  return value;
}

long JsonFields::integer(const std::string& key) const {
  const nlohmann::json& value = raw(key);
  if (!value.is_number_integer()) fail(field_path(key), "must be a whole number, found " + quoted_value(value));
  // An unsigned number above the largest long would wrap (2^64 - 1 read as -1).
  if (value.is_number_unsigned() && value.get<std::uint64_t>() > std::uint64_t(std::numeric_limits<long>::max()))
    fail(field_path(key), "is too large, found " + quoted_value(value));
  return value.get<long>();
}

long JsonFields::integer_in(const std::string& key, long low, long high, const char* unit) const {
  const long value = integer(key);
  if (value < low || value > high) {
    std::string range = std::to_string(low) + " to " + std::to_string(high);
    if (unit != nullptr && *unit != '\0') range += std::string(" ") + unit;
    fail(field_path(key), "must be a whole number " + range + ", found " + quoted_value(raw(key)));
  }
  return value;
}

std::string JsonFields::text(const std::string& key) const {
  const nlohmann::json& value = raw(key);
  if (!value.is_string()) fail(field_path(key), "must be a string, found " + value.dump());
  return value.get<std::string>();
}

bool JsonFields::boolean_or(const std::string& key, bool fallback) const {
  if (!has(key)) return fallback;
  const nlohmann::json& value = raw(key);
  if (!value.is_boolean()) fail(field_path(key), "must be true or false, found " + value.dump());
  return value.get<bool>();
}

std::vector<double> JsonFields::numbers(const std::string& key) const {
  const nlohmann::json& value = raw(key);
  if (!value.is_array()) fail(field_path(key), "must be an array of numbers");
  std::vector<double> result;
  for (std::size_t i = 0; i < value.size(); ++i) {
    if (!value[i].is_number() || !std::isfinite(value[i].get<double>()))
      fail(element_path(key, i), "must be a finite number, found " + quoted_value(value[i]));
    result.push_back(value[i].get<double>());
  }
  return result;
}

std::vector<double> JsonFields::numbers_in(const std::string& key, const Range& range, std::size_t min_count,
                                           std::size_t max_count) const {
  const std::vector<double> result = numbers(key);
  if (result.size() < min_count || result.size() > max_count)
    fail(field_path(key), "must have " + std::to_string(min_count) + " to " + std::to_string(max_count) +
                              " numbers, found " + std::to_string(result.size()));
  for (std::size_t i = 0; i < result.size(); ++i)
    if (!range.contains(result[i]))
      fail(element_path(key, i), "must be in " + range.text() + ", found " + quoted_value(raw(key)[i]));
  return result;
}

std::vector<std::vector<double>> JsonFields::matrix(const std::string& key) const {
  const nlohmann::json& value = raw(key);
  if (!value.is_array() || value.empty()) fail(field_path(key), "must be a non-empty array of rows");
  std::vector<std::vector<double>> rows;
  for (std::size_t r = 0; r < value.size(); ++r) {
    const std::string row_path = element_path(key, r);
    if (!value[r].is_array()) fail(row_path, "must be an array of numbers");
    std::vector<double> row;
    for (std::size_t c = 0; c < value[r].size(); ++c) {
      if (!value[r][c].is_number() || !std::isfinite(value[r][c].get<double>()))
        fail(row_path + "/" + std::to_string(c), "must be a finite number, found " + quoted_value(value[r][c]));
      row.push_back(value[r][c].get<double>());
    }
    if (!rows.empty() && row.size() != rows[0].size())
      fail(row_path, "has " + std::to_string(row.size()) + " columns, row 0 has " + std::to_string(rows[0].size()));
    rows.push_back(row);
  }
  return rows;
}

JsonFields JsonFields::object(const std::string& key) const { return JsonFields(raw(key), file_, field_path(key)); }

void JsonFields::only(const std::vector<std::string>& known) const {
  for (auto it = object_.begin(); it != object_.end(); ++it) {
    bool found = false;
    for (const std::string& name : known) found = found || name == it.key();
    if (!found) fail(field_path(it.key()), "unknown field (misspelt?)");
  }
}

nlohmann::json read_json_file(const std::string& path) {
  std::ifstream stream(path);
  if (!stream) throw ConfigError(path, "(file)", "cannot open the file");
  std::stringstream text;
  text << stream.rdbuf();
  try {
    return nlohmann::json::parse(text.str());
  } catch (const nlohmann::json::parse_error& error) {
    throw ConfigError(path, "(file)", std::string("not valid JSON: ") + error.what());
  } catch (const nlohmann::json::out_of_range& error) {
    // nlohmann reports a number beyond a double's range (1e400) this way, without a position.
    throw ConfigError(path, "(file)", std::string("a number is beyond the range of a double (about 1.8e308): ") +
                                          error.what());
  }
}

}  // namespace rths::host
