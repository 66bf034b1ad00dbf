#pragma once
#include <stdexcept>
#include <string>
// A configuration error that names the file, the field (as a JSON pointer, RFC 6901, e.g.
// "/rig/sensors/dac_bits") and what is wrong. Host tools report it and start nothing.
namespace rths::host {

// A field named the older way, with dots ("precompensator.roll_off_poles"), as a JSON pointer;
// a pointer ("/...") and a place that is no field ("(file)") are kept as they are.
inline std::string as_json_pointer(const std::string& field) {
  if (field.empty() || field[0] == '/' || field[0] == '(') return field;
  std::string pointer = "/";
  for (char c : field) pointer += c == '.' ? '/' : c;
  return pointer;
}

class ConfigError : public std::runtime_error {
 public:
  ConfigError(const std::string& file, const std::string& field, const std::string& problem)
      : std::runtime_error(file + ": " + as_json_pointer(field) + ": " + problem), field_(as_json_pointer(field)) {}
  const std::string& field() const { return field_; }

 private:
  std::string field_;
};

}  // namespace rths::host
