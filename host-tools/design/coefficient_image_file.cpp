#include "host-tools/design/coefficient_image_file.hpp"

#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <vector>

#include "firmware/core/crc32.hpp"
#include "firmware/tick/rig_configuration.hpp"
#include "host-tools/command_line/build_identity.hpp"

namespace rths::host {

namespace {

// Text in a fixed field: NUL-terminated inside it (anything else was not written by rths).
bool terminated(const char* field, std::size_t size) { return std::memchr(field, '\0', size) != nullptr; }

void copy_text(char* field, std::size_t size, const char* text) {
  std::memset(field, 0, size);
  std::strncpy(field, text, size - 1);
}

}  // namespace

void stamp_producer(CoefficientImage& image) {
  copy_text(image.rths_version, sizeof image.rths_version, rths_version());
  copy_text(image.rths_commit, sizeof image.rths_commit, rths_commit());
}

std::string image_producer(const CoefficientImage& image) {
  if (!terminated(image.rths_version, sizeof image.rths_version) || !terminated(image.rths_commit, sizeof image.rths_commit))
    return "unreadable (not NUL-terminated)";
  if (image.rths_version[0] == '\0') return "not recorded (a layout-1 image, or made by the firmware)";
  return std::string("rths ") + image.rths_version + " (commit " + image.rths_commit + ")";
}

void write_coefficient_image(const std::string& path, CoefficientImage image) {
  stamp_producer(image);
  seal_coefficient_image(image);
  const Status status = check_coefficient_image(image, image.sample_rate_hz);
  if (status != Status::ok)
    throw std::runtime_error(path + ": refusing to write an invalid coefficient image: " + describe(status));
  // Write beside and rename, so a reader never sees half a file.
  const std::string temporary = path + ".partial";
  {
    std::ofstream stream(temporary, std::ios::binary | std::ios::trunc);
    if (!stream) throw std::runtime_error(path + ": cannot create the file");
    stream.write(reinterpret_cast<const char*>(&image), sizeof(image));
    if (!stream) throw std::runtime_error(path + ": write failed");
  }
  if (std::rename(temporary.c_str(), path.c_str()) != 0) throw std::runtime_error(path + ": cannot rename into place");
}

namespace {

// The file's first bytes, at most one more than an image: enough to tell a long file.
std::vector<char> image_file_bytes(const std::string& path) {
  std::ifstream stream(path, std::ios::binary);
  if (!stream) throw std::runtime_error(path + ": cannot open the coefficient image");
  std::vector<char> bytes(sizeof(CoefficientImage) + 1);
  stream.read(bytes.data(), std::streamsize(bytes.size()));
  bytes.resize(std::size_t(stream.gcount()));
  return bytes;
}

// Exactly one image's bytes, or the refusal naming the size (`also`: what else was acceptable).
CoefficientImage image_of_size(const std::string& path, const std::vector<char>& bytes, const std::string& also) {
  CoefficientImage image{};
  if (bytes.size() > sizeof(image))
    throw std::runtime_error(path + ": coefficient image is longer than " + std::to_string(sizeof(image)) + " bytes");
  if (bytes.size() != sizeof(image))
    throw std::runtime_error(path + ": coefficient image is " + std::to_string(bytes.size()) + " bytes, expected " +
                             std::to_string(sizeof(image)) + also);
  std::memcpy(&image, bytes.data(), sizeof(image));
  return image;
}

CoefficientImage upgrade_layout1_image(const std::string& path, const std::vector<char>& bytes) {
  // Layout 1 is layout 2 without the producer: its bytes up to its CRC are layout 2's up to
  // rths_version (static_assert beside the struct); its CRC covers them.
  constexpr std::size_t covered = kLayout1ImageBytes - 8;
  std::uint32_t stored = 0;
  std::memcpy(&stored, bytes.data() + covered, sizeof stored);
  if (crc32(reinterpret_cast<const std::uint8_t*>(bytes.data()), covered) != stored)
    throw std::runtime_error(path + ": invalid coefficient image: a layout-1 image (" + std::to_string(kLayout1ImageBytes) +
                             " bytes) whose CRC does not match its contents");
  CoefficientImage image{};
  std::memcpy(&image, bytes.data(), covered);
  image.layout_version = kCoefficientLayoutVersion;
  // No producer recorded; sealed again, so its CRC is not the layout-1 file's.
  seal_coefficient_image(image);
  return image;
}

}  // namespace

CoefficientImage read_coefficient_image_bytes(const std::string& path) {
  return image_of_size(path, image_file_bytes(path), "");
}

CoefficientImage read_coefficient_image(const std::string& path) {
  const std::vector<char> bytes = image_file_bytes(path);
  std::uint16_t layout = 0;
  if (bytes.size() >= 6) std::memcpy(&layout, bytes.data() + offsetof(CoefficientImage, layout_version), sizeof layout);
  const CoefficientImage image =
      bytes.size() == kLayout1ImageBytes && layout == 1
          ? upgrade_layout1_image(path, bytes)
          : image_of_size(path, bytes,
                          " (layout " + std::to_string(kCoefficientLayoutVersion) + ") or " +
                              std::to_string(kLayout1ImageBytes) + " (layout 1)");
  if (!terminated(image.rths_version, sizeof image.rths_version) || !terminated(image.rths_commit, sizeof image.rths_commit))
    throw std::runtime_error(path + ": invalid coefficient image: rths_version or rths_commit is not NUL-terminated text");
  // As the firmware's activation check: a set asking for a flag this build does not know was
  // made for another firmware, and running it here would half-honour it. Said first: the
  // checks below would judge the set by this build's meaning of those bits.
  if ((image.flags & ~kKnownCoefficientFlags) != 0) {
    char text[96];
    std::snprintf(text, sizeof text, ": coefficient image has unknown flags 0x%08x (known: 0x%08x)",
                  static_cast<unsigned>(image.flags), static_cast<unsigned>(kKnownCoefficientFlags));
    throw std::runtime_error(path + text);
  }
  // Checked for the rate it was designed for; the test file checks that it is the rig's.
  const Status status = image.sample_rate_hz < kMinTickRateHz || image.sample_rate_hz > kMaxTickRateHz
                            ? Status::bad_tick_rate
                            : check_coefficient_image(image, image.sample_rate_hz);
  if (status != Status::ok) throw std::runtime_error(path + ": invalid coefficient image: " + describe(status));
  return image;
}

const char* strategy_name(TrackingStrategy strategy) {
  switch (strategy) {
    case TrackingStrategy::inner_loop_only: return "inner_loop_only";
    case TrackingStrategy::linear_inverse: return "linear_inverse";
    case TrackingStrategy::model_based_feedforward: return "model_based_feedforward";
    case TrackingStrategy::h_infinity: return "h_infinity";
  }
  return "unknown";
}

}  // namespace rths::host
