#pragma once
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "host-tools/config/test_file.hpp"
#include "host-tools/dashboard/allowed_folders.hpp"
// What the page asks to run: a test file, optionally another rig or design file, and edits of
// the key fields (w, the ground-motion scale, the controller, the sensors' noise). The edits are
// written into the test file's JSON and the whole is read by the same reader as `rths run`
// (parse_test), so a value the page sends is checked exactly as a value in a file would be.
//
// The request (JSON):
//   {"test": PATH, "rig": PATH?, "design": PATH?,
//    "edits": {"structure.frequency_hz": N?, "ground_motion.scale": N?,
//              "controller": {"strategy": ..., "alpha": N?}?,
//              "rig.sensors.lvdt_noise_rms": N?, "rig.sensors.load_cell_noise_rms": N?}}
// PATHs must be inside the allowed folders; "design" replaces the test's controller.
namespace rths::host {

// The page's fields, by the name the page gives them; an error is shown beside one of these.
inline const std::vector<std::string> kPageFields = {
    "test", "rig", "controller", "structure.frequency_hz", "ground_motion.scale",
    "rig.sensors.lvdt_noise_rms", "rig.sensors.load_cell_noise_rms"};

struct FieldError {
  std::string page_field;  // one of kPageFields
  std::string field;       // the reader's field path ("(file)" for a file that does not parse)
  std::string message;     // the reader's whole message: file, field, problem
};

struct ChoiceResult {
  std::unique_ptr<TestSetup> setup;  // null when refused
  std::vector<FieldError> errors;
  nlohmann::json fields;  // the values the page shows (what the reader took), when accepted
};

// Refusals of the request itself (not JSON of that shape, a path outside the folders) throw
// std::invalid_argument or PathRefused; configuration errors come back in `errors`.
ChoiceResult read_test_choice(const nlohmann::json& request, const AllowedFolders& folders);

}  // namespace rths::host
