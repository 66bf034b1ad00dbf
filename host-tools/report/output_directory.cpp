#include "host-tools/report/output_directory.hpp"

#include <filesystem>
#include <stdexcept>
#include <vector>

#include "host-tools/report/atomic_file.hpp"

namespace rths::host {
namespace {

bool looks_like_a_result(const std::filesystem::directory_entry& entry) {
  if (!entry.is_regular_file()) return false;
  const std::string name = entry.path().filename().string();
  for (const char* ending : {".csv", ".json", ".md", ".png", ".gp", ".log"})
    if (name.size() > std::string(ending).size() && name.compare(name.size() - std::string(ending).size(), std::string::npos, ending) == 0)
      return true;
  return name.find(".partial-") != std::string::npos;  // left by a run that was killed
}

}  // namespace

void prepare_output_directory(const std::string& directory, bool force) {
  namespace fs = std::filesystem;
  std::error_code error;
  if (fs::exists(directory, error) && !fs::is_directory(directory, error))
    throw std::runtime_error(directory + ": exists and is not a folder");
  if (fs::is_directory(directory, error)) {
    std::vector<fs::directory_entry> entries;
    for (const fs::directory_entry& entry : fs::directory_iterator(directory)) entries.push_back(entry);
    if (!entries.empty()) {
      if (!force)
        throw std::runtime_error(directory + ": holds the results of an earlier run (" +
                                 entries.front().path().filename().string() +
                                 ", ...); give another --out, or --force to clear it");
      const bool marked = fs::exists(fs::path(directory) / kResultsMarkerFile, error);
      for (const fs::directory_entry& entry : entries)
        if (!marked && !looks_like_a_result(entry))
          throw std::runtime_error(directory + ": --force refused: " + entry.path().filename().string() +
                                   " is not a result file (this folder was not written by rths run or sweep)");
      for (const fs::directory_entry& entry : entries) fs::remove_all(entry.path());
    }
  }
  fs::create_directories(directory);
  write_file_atomically((fs::path(directory) / kResultsMarkerFile).string(),
                        "Results of an rths command; `--force` may clear this folder.\n");
}

}  // namespace rths::host
