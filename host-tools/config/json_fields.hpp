#pragma once
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "host-tools/config/config_error.hpp"
// Typed, checked access to JSON fields. Each getter names the field's full path in its error, so
// a lab engineer sees "test.json: rig.sensors.dac_bits: must be 16 or 18" and nothing starts.
namespace rths::host {

// The allowed values of a numeric field and their unit, stated where the field is read so that
// the refusal quotes them: {0, 1e4, "Hz", true} is (0, 10000] Hz. Open ends keep "positive"
// exact; the upper bound is what the code downstream can take (a loop count, an allocation, a
// physical limit), never a guess at what a lab might want.
struct Range {
  double low;
  double high;
  const char* unit = "";
  bool low_open = false;   // low itself is outside
  bool high_open = false;  // high itself is outside
  bool contains(double value) const {
    return (low_open ? value > low : value >= low) && (high_open ? value < high : value <= high);
  }
  std::string text() const;  // "(0, 10000] Hz"
};

class JsonFields {
 public:
  JsonFields(const nlohmann::json& object, std::string file, std::string path)
      : object_(object), file_(std::move(file)), path_(std::move(path)) {
    if (!object_.is_object()) fail(path_.empty() ? "(top level)" : path_, "must be a JSON object");
  }

  bool has(const std::string& key) const { return object_.contains(key); }
  // A field as a JSON pointer (RFC 6901) from the top of its file: "/rig/sensors/dac_bits".
  std::string field_path(const std::string& key) const { return path_ + "/" + pointer_token(key); }
  std::string element_path(const std::string& key, std::size_t index) const {
    return field_path(key) + "/" + std::to_string(index);
  }
  static std::string pointer_token(const std::string& key);
  const std::string& file() const { return file_; }

  [[noreturn]] void fail(const std::string& field, const std::string& problem) const {
    throw ConfigError(file_, field, problem);
  }

  double number(const std::string& key) const;
  double number_or(const std::string& key, double fallback) const { return has(key) ? number(key) : fallback; }
  double positive(const std::string& key) const;
  double non_negative(const std::string& key) const;
  // A number within `range`, or a refusal naming the field, the range and the value found.
  double number_in(const std::string& key, const Range& range) const;
  double number_in_or(const std::string& key, double fallback, const Range& range) const {
    return has(key) ? number_in(key, range) : fallback;
  }
  // A whole number as written (1024.5 and 1e3 are not whole numbers here), never wrapped:
  // 4294967298 is refused, not read as 2.
  long integer(const std::string& key) const;
  long integer_or(const std::string& key, long fallback) const { return has(key) ? integer(key) : fallback; }
  long integer_in(const std::string& key, long low, long high, const char* unit = "") const;
  long integer_in_or(const std::string& key, long fallback, long low, long high, const char* unit = "") const {
    return has(key) ? integer_in(key, low, high, unit) : fallback;
  }
  std::string text(const std::string& key) const;
  std::string text_or(const std::string& key, const std::string& fallback) const {
    return has(key) ? text(key) : fallback;
  }
  bool boolean_or(const std::string& key, bool fallback) const;
  std::vector<double> numbers(const std::string& key) const;
  // As numbers(), each element within `range`, and between min_count and max_count of them.
  std::vector<double> numbers_in(const std::string& key, const Range& range, std::size_t min_count,
                                 std::size_t max_count) const;
  std::vector<std::vector<double>> matrix(const std::string& key) const;
  JsonFields object(const std::string& key) const;
  const nlohmann::json& raw(const std::string& key) const;

  // Refuses keys this reader does not know: a misspelt field must not silently fall back to its
  // default.
  void only(const std::vector<std::string>& known) const;

 private:
  const nlohmann::json& object_;
  std::string file_;
  std::string path_;
};

// A value as a refusal quotes it ("1e+300", "\"five\""), short enough for one line.
std::string quoted_value(const nlohmann::json& value);

// Reads and parses a JSON file, or throws ConfigError naming the file and the parse position
// (a number beyond a double's range, 1e400, included).
nlohmann::json read_json_file(const std::string& path);

}  // namespace rths::host
