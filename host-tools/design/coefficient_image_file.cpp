#include "host-tools/design/coefficient_image_file.hpp"

#include <cstdio>
#include <fstream>
#include <stdexcept>

#include "firmware/tick/rig_configuration.hpp"

namespace rths::host {

void write_coefficient_image(const std::string& path, CoefficientImage image) {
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

CoefficientImage read_coefficient_image(const std::string& path) {
  std::ifstream stream(path, std::ios::binary);
  if (!stream) throw std::runtime_error(path + ": cannot open the coefficient image");
  CoefficientImage image{};
  stream.read(reinterpret_cast<char*>(&image), sizeof(image));
  if (stream.gcount() != static_cast<std::streamsize>(sizeof(image)))
    throw std::runtime_error(path + ": coefficient image is " + std::to_string(stream.gcount()) + " bytes, expected " +
                             std::to_string(sizeof(image)));
  char extra = 0;
  if (stream.read(&extra, 1))
    throw std::runtime_error(path + ": coefficient image is longer than " + std::to_string(sizeof(image)) + " bytes");
  // Checked for the rate it was designed for; the test file checks that it is the rig's.
  const Status status = image.sample_rate_hz < kMinTickRateHz || image.sample_rate_hz > kMaxTickRateHz
                            ? Status::bad_tick_rate
                            : check_coefficient_image(image, image.sample_rate_hz);
  if (status != Status::ok) throw std::runtime_error(path + ": invalid coefficient image: " + describe(status));
  // As the firmware's activation check: a set asking for a flag this build does not know was
  // made for another firmware, and running it here would half-honour it.
  if ((image.flags & ~kKnownCoefficientFlags) != 0) {
    char text[96];
    std::snprintf(text, sizeof text, ": coefficient image has unknown flags 0x%08x (known: 0x%08x)",
                  static_cast<unsigned>(image.flags), static_cast<unsigned>(kKnownCoefficientFlags));
    throw std::runtime_error(path + text);
  }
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
