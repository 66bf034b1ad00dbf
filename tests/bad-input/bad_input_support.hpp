#pragma once
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <vector>
// What the bad-input tests share: the example files, a scratch folder, the bad values, the
// numeric fields of a JSON document, and `rths` run as a lab engineer runs it.
namespace rths::bad_input {

inline nlohmann::json read_json(const std::string& path) {
  std::ifstream stream(path);
  return nlohmann::json::parse(stream);
}

inline std::string example(const std::string& relative) { return std::string(RTHS_SOURCE_DIR) + "/examples/" + relative; }

// A fresh folder for one test (removed and made again).
inline std::string scratch(const std::string& name) {
  const std::filesystem::path path = std::filesystem::path(RTHS_SCRATCH_DIR) / name;
  std::filesystem::remove_all(path);
  std::filesystem::create_directories(path);
  return path.string();
}

inline void write_text(const std::string& path, const std::string& text) { std::ofstream(path, std::ios::binary) << text; }

// The values of the mutation sweep, as JSON in memory (NaN and the infinities have no
// JSON spelling; a file reaches them as 1e400, which the file tests cover).
struct BadValue {
  const char* name;
  nlohmann::json value;
  bool never_valid;  // no field may accept it
};

inline std::vector<BadValue> bad_values() {
  return {
      {"NaN", nlohmann::json(std::numeric_limits<double>::quiet_NaN()), true},
      {"+Inf", nlohmann::json(std::numeric_limits<double>::infinity()), true},
      {"-Inf", nlohmann::json(-std::numeric_limits<double>::infinity()), true},
      {"1e308", nlohmann::json(1e308), false},
      {"-1e308", nlohmann::json(-1e308), false},
      {"1e-300", nlohmann::json(1e-300), false},
      {"-1", nlohmann::json(-1.0), false},
      {"0", nlohmann::json(0.0), false},
      {"2^64-1", nlohmann::json(std::numeric_limits<std::uint64_t>::max()), false},
      {"4294967298", nlohmann::json(std::int64_t(4294967298)), false},
  };
}

// JSON pointers of every number in `json` (array elements included).
inline void numeric_fields(const nlohmann::json& json, const std::string& pointer, std::vector<std::string>& out) {
  if (json.is_number()) {
    out.push_back(pointer);
  } else if (json.is_object()) {
    for (auto it = json.begin(); it != json.end(); ++it) numeric_fields(*it, pointer + "/" + it.key(), out);
  } else if (json.is_array()) {
    for (std::size_t i = 0; i < json.size(); ++i) numeric_fields(json[i], pointer + "/" + std::to_string(i), out);
  }
}

// Does a refusal name the mutated field? Its pointer, a parent of it (an array refused as a
// whole), or its key in the message (a cross-check naming the field it was checked against:
// "max_displacement must be inside actuator_half_stroke").
inline bool names_field(const std::string& message, const std::string& field, const std::string& pointer) {
  if (!field.empty() && (pointer == field || pointer.rfind(field + "/", 0) == 0)) return true;
  if (message.find(pointer) != std::string::npos) return true;
  std::string key = pointer.substr(pointer.rfind('/') + 1);
  if (!key.empty() && std::isdigit(static_cast<unsigned char>(key[0]))) {  // an array element: its array
    const std::string parent = pointer.substr(0, pointer.rfind('/'));
    if (message.find(parent) != std::string::npos) return true;
    key = parent.substr(parent.rfind('/') + 1);
  }
  return message.find(key) != std::string::npos;
}

struct CommandResult {
  int status = -1;  // exit status; 124 when `timeout` killed it
  std::string output;  // stdout and stderr
};

// `rths ARGUMENTS` in a shell, killed after `seconds` (a hang is a failure, never a stall).
inline CommandResult run_rths(const std::string& arguments, int seconds = 60) {
  const std::string command = "timeout " + std::to_string(seconds) + " " + RTHS_BINARY + " " + arguments + " 2>&1";
  CommandResult result;
  FILE* pipe = popen(command.c_str(), "r");
  if (pipe == nullptr) return result;
  std::array<char, 4096> buffer{};
  std::size_t count = 0;
  while ((count = std::fread(buffer.data(), 1, buffer.size(), pipe)) > 0) result.output.append(buffer.data(), count);
  const int status = pclose(pipe);
  result.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return result;
}

inline std::string quoted(const std::string& path) { return "'" + path + "'"; }

}  // namespace rths::bad_input
