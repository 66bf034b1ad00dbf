#include "host-tools/dashboard/allowed_folders.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <system_error>

namespace rths::host {
namespace fs = std::filesystem;
namespace {

// Longer requests are refused before the file system sees them.
constexpr std::size_t kMaxPathLength = 1024;

// From the folder it sits in when that says it (examples/rigs, examples/designs), else from the
// keys a rig or design file must have. A file that does not parse is offered as a test, so that
// the page can pick it and show the reader's error.
std::string kind_of(const fs::path& file) {
  std::ifstream in(file);
  const nlohmann::json json = nlohmann::json::parse(in, nullptr, false);
  // Sweeps and analyses (rths sweep, rths analyze) are not runs of their own.
  if (json.is_object() && (json.contains("cases") || json.contains("base_test") || json.contains("strategies"))) return "";
  const std::string folder = file.parent_path().filename().string();
  if (folder == "sweeps") return "";
  if (folder == "rigs") return "rig";
  if (folder == "designs") return "design";
  if (json.is_object()) {
    if (json.contains("actuator") && json.contains("limits")) return "rig";
    if (json.contains("plant") && json.contains("target")) return "design";
  }
  return "test";
}

bool inside(const std::string& path, const std::string& folder) {
  return path.size() > folder.size() + 1 && path.compare(0, folder.size(), folder) == 0 && path[folder.size()] == '/';
}

}  // namespace

AllowedFolders::AllowedFolders(const std::vector<std::string>& folders) {
  for (const std::string& given : folders) {
    std::error_code error;
    const fs::path resolved = fs::canonical(given, error);
    if (error || !fs::is_directory(resolved))
      throw std::runtime_error("allowed folder '" + given + "' is not a folder that exists");
    std::string shown = given;
    while (shown.size() > 1 && shown.back() == '/') shown.pop_back();
    folders_.push_back({shown, resolved.string()});
  }
}

std::string AllowedFolders::resolve(const std::string& requested) const {
  if (requested.empty()) throw PathRefused("no path given");
  if (requested.size() > kMaxPathLength) throw PathRefused("the path is longer than 1024 characters");
  if (requested.find('\0') != std::string::npos) throw PathRefused("the path contains a NUL character");
  std::error_code error;
  const fs::path resolved = fs::weakly_canonical(fs::path(requested), error);
  if (error) throw PathRefused("'" + requested + "' cannot be resolved: " + error.message());
  const std::string text = resolved.string();
  const bool allowed =
      std::any_of(folders_.begin(), folders_.end(), [&text](const Folder& folder) { return inside(text, folder.resolved); });
  if (!allowed) {
    std::string names;
    for (const Folder& folder : folders_) names += (names.empty() ? "" : ", ") + folder.given;
    throw PathRefused("'" + requested + "' is outside the allowed folders (" + names + ")");
  }
  if (resolved.extension() != ".json") throw PathRefused("'" + requested + "' is not a .json file");
  if (!fs::is_regular_file(resolved, error)) throw PathRefused("'" + requested + "' is not a file that exists");
  return text;
}

std::vector<ListedFile> AllowedFolders::list() const {
  std::vector<ListedFile> files;
  for (const Folder& folder : folders_) {
    std::error_code error;
    for (fs::recursive_directory_iterator it(folder.resolved, fs::directory_options::skip_permission_denied, error), end;
         !error && it != end; it.increment(error)) {
      if (!it->is_regular_file() || it->path().extension() != ".json") continue;
      const std::string kind = kind_of(it->path());
      if (kind.empty()) continue;
      files.push_back({folder.given + "/" + fs::relative(it->path(), folder.resolved).string(), kind});
    }
  }
  std::sort(files.begin(), files.end(), [](const ListedFile& a, const ListedFile& b) { return a.path < b.path; });
  return files;
}

}  // namespace rths::host
