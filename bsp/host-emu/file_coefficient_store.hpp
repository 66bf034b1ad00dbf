#pragma once
#include <string>

#include "firmware/calibration/coefficient_store.hpp"
// The host-emulation board's persistent coefficient set: DIR/active.img, the image's exact
// bytes (the same format as `rths design` writes, so `rths run` can read it). A save writes
// DIR/active.img.partial, fsyncs it, renames it over active.img and fsyncs the directory: after
// a crash or power cut at any instant the file is the previous set or the new one, whole.
namespace rths {

class FileCoefficientStore final : public CoefficientStore {
 public:
  // Creates DIR if it does not exist.
  explicit FileCoefficientStore(const std::string& directory);

  Status save(const CoefficientImage& image) override;
  bool load(CoefficientImage& image) override;

  std::string image_path() const { return directory_ + "/active.img"; }
  const std::string& last_error() const { return last_error_; }

 private:
  std::string directory_;
  std::string last_error_;
};

}  // namespace rths
