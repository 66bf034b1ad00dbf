#pragma once
#include <stdexcept>
#include <string>
#include <vector>
// The folders whose files the dashboard may read on a request (examples/ and those given with
// --allow). A requested path is resolved (symbolic links, "..") and must name a regular .json
// file inside one of them; anything else is refused with the reason. The files a test file
// itself names (its rig, design, ground-motion record) are the readers' business, as in
// `rths run`: they are followed from the file, never from the request.
namespace rths::host {

struct ListedFile {
  std::string path;  // as the page shows it and sends it back: the folder as given, then the rest
  std::string kind;  // "test", "rig" or "design"
};

class AllowedFolders {
 public:
  // Each folder must exist; throws std::runtime_error naming the one that does not.
  explicit AllowedFolders(const std::vector<std::string>& folders);

  // The resolved file, or throws PathRefused saying why.
  std::string resolve(const std::string& requested) const;
  // Every .json file below the folders, sorted, with its kind (from its folder or its keys).
  std::vector<ListedFile> list() const;

 private:
  struct Folder {
    std::string given;     // as on the command line (shown to the page)
    std::string resolved;  // canonical, no trailing separator
  };
  std::vector<Folder> folders_;
};

class PathRefused : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace rths::host
