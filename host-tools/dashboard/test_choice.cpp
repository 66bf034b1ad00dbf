#include "host-tools/dashboard/test_choice.hpp"

#include <algorithm>
#include <stdexcept>

#include "host-tools/config/json_fields.hpp"
#include "host-tools/config/relative_path.hpp"

namespace rths::host {
namespace {

const std::vector<std::string> kRequestKeys = {"test", "rig", "design", "edits"};
const std::vector<std::string> kEditKeys = {"structure.frequency_hz", "ground_motion.scale", "controller",
                                            "rig.sensors.lvdt_noise_rms", "rig.sensors.load_cell_noise_rms"};

std::string optional_path(const nlohmann::json& request, const char* key) {
  if (!request.contains(key) || request[key].is_null()) return "";
  if (!request[key].is_string()) throw std::invalid_argument(std::string("\"") + key + "\" must be a path (a string)");
  return request[key].get<std::string>();
}

// Writes `value` at a dotted path of `json`, creating objects on the way; a part that is not
// an object is left for the reader to refuse (it says which field must be an object).
void put(nlohmann::json& json, const std::string& dotted, const nlohmann::json& value) {
  nlohmann::json* node = &json;
  std::size_t start = 0;
  for (;;) {
    const std::size_t dot = dotted.find('.', start);
    const std::string key = dotted.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
    if (!node->is_object()) return;
    if (dot == std::string::npos) {
      (*node)[key] = value;
      return;
    }
    node = &(*node)[key];
    start = dot + 1;
  }
}

bool starts_field(const std::string& path, const std::string& field) {
  return path == field || (path.size() > field.size() && path.compare(0, field.size(), field) == 0 &&
                           path[field.size()] == '.');
}

// The page field a reader's error belongs to: the longest page field its path starts with.
std::string page_field_for(const std::string& path) {
  std::string best = "test";
  for (const std::string& field : kPageFields)
    if (field != "test" && starts_field(path, field) && field.size() > best.size()) best = field;
  return best;
}

// A reader's field (a JSON pointer, "/rig/sensors/dac_bits") as the page spells its fields.
std::string dotted(const std::string& pointer) {
  if (pointer.empty() || pointer[0] != '/') return pointer;
  std::string path = pointer.substr(1);
  for (char& c : path) c = c == '/' ? '.' : c;
  return path;
}

// The file a reader's error names: its message is "FILE: FIELD: PROBLEM".
std::string file_of(const ConfigError& error) {
  const std::string message = error.what();
  const std::size_t end = message.find(": " + error.field() + ": ");
  return end == std::string::npos ? "" : message.substr(0, end);
}

}  // namespace

ChoiceResult read_test_choice(const nlohmann::json& request, const AllowedFolders& folders) {
  if (!request.is_object()) throw std::invalid_argument("the request must be a JSON object");
  for (const auto& item : request.items())
    if (std::find(kRequestKeys.begin(), kRequestKeys.end(), item.key()) == kRequestKeys.end())
      throw std::invalid_argument("unknown key \"" + item.key() + "\" in the request");
  const std::string test_path = folders.resolve(optional_path(request, "test"));
  const std::string rig_request = optional_path(request, "rig");
  const std::string design_request = optional_path(request, "design");
  const std::string rig_path = rig_request.empty() ? "" : folders.resolve(rig_request);
  const std::string design_path = design_request.empty() ? "" : folders.resolve(design_request);
  const nlohmann::json edits = request.contains("edits") ? request["edits"] : nlohmann::json::object();
  if (!edits.is_object()) throw std::invalid_argument("\"edits\" must be a JSON object");
  for (const auto& item : edits.items())
    if (std::find(kEditKeys.begin(), kEditKeys.end(), item.key()) == kEditKeys.end())
      throw std::invalid_argument("unknown edit \"" + item.key() + "\"");

  ChoiceResult result;
  // Where a reader's error points: the test file, or the rig / design file it read.
  std::string rig_file_read;
  const auto record = [&](const std::string& file, const std::string& field, const std::string& message) {
    // Any other file is the controller's (its design or image file).
    const std::string path = file == test_path ? dotted(field) : (file == rig_file_read ? "rig." : "controller.") + dotted(field);
    result.errors.push_back({page_field_for(path), field, message});
  };
  try {
    nlohmann::json json = read_json_file(test_path);
    if (!json.is_object()) JsonFields(json, test_path, "");  // throws: "(top level): must be a JSON object"
    if (edits.contains("structure.frequency_hz")) put(json, "structure.frequency_hz", edits["structure.frequency_hz"]);
    if (edits.contains("ground_motion.scale")) {
      put(json, "ground_motion.scale", edits["ground_motion.scale"]);
      if (json.contains("ground_motion") && json["ground_motion"].is_object()) json["ground_motion"].erase("target_pga_g");
    }
    if (!design_path.empty()) json["controller"] = {{"design", design_path}};
    if (edits.contains("controller")) json["controller"] = edits["controller"];
    // The rig: another file, or the test's own; read into the test when its noise is edited.
    if (!rig_path.empty()) json["rig"] = rig_path;
    const bool noise_edited = edits.contains("rig.sensors.lvdt_noise_rms") || edits.contains("rig.sensors.load_cell_noise_rms");
    if (json.contains("rig") && json["rig"].is_string()) {
      rig_file_read = relative_to(test_path, json["rig"].get<std::string>());
      if (noise_edited) json["rig"] = read_json_file(rig_file_read);
    }
    for (const char* key : {"rig.sensors.lvdt_noise_rms", "rig.sensors.load_cell_noise_rms"})
      if (edits.contains(key)) put(json, key, edits[key]);
    result.setup = std::make_unique<TestSetup>(parse_test(json, test_path));
  } catch (const ConfigError& error) {
    record(file_of(error), error.field(), error.what());
    return result;
  } catch (const std::exception& error) {
    // Not a field error (a synthesis that failed, say): beside the controller when one was
    // chosen, else beside the test.
    result.errors.push_back({design_path.empty() ? "test" : "controller", "", error.what()});
    return result;
  }
  const TestSetup& setup = *result.setup;
  result.fields = {
      {"name", setup.name},
      {"test", request["test"]},
      {"w_hz", setup.partition.reference_frequency_hz},
      {"ground_motion.scale", setup.ground_motion_scale},
      {"ground_motion.file", setup.ground_motion_file},
      {"controller", setup.controller_description},
      {"rig.sensors.lvdt_noise_rms", setup.rig.emulated.sensors.displacement_noise_rms},
      {"rig.sensors.load_cell_noise_rms", setup.rig.emulated.sensors.force_noise_rms},
      {"ticks", setup.ticks},
      {"duration_s", setup.ticks / double(setup.rate_hz())},
      {"storeys", setup.structure.dofs},
      {"actuator_storey", setup.structure.actuator_dof[0]},
      {"length_unit", setup.rig.length_unit()},
      {"start_on_configure", setup.rig.firmware.limits.start_on_configure},
  };
  return result;
}

}  // namespace rths::host
