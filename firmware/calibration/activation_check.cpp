#include "firmware/calibration/activation_check.hpp"

#include <cmath>

namespace rths {

Status check_activation(const CoefficientImage& image, std::uint32_t tick_rate_hz) {
  ImageCheckScratch scratch;
  return check_activation(image, tick_rate_hz, scratch);
}

Status check_activation(const CoefficientImage& image, std::uint32_t tick_rate_hz, ImageCheckScratch& scratch) {
  const Status image_status = check_coefficient_image(image, tick_rate_hz, scratch);
  if (image_status != Status::ok) return image_status;
  if ((image.flags & ~kKnownCoefficientFlags) != 0) return Status::bad_dimension;
  // Unused rows and columns must be zero: the tick ignores them, but a set whose unused part
  // is not empty was laid out for a different order than it declares (a host-tool bug).
  const int order = image.controller_order;
  for (int i = 0; i < kMaxControllerOrder; ++i) {
    for (int j = 0; j < kMaxControllerOrder; ++j)
      if ((i >= order || j >= order) && image.a[i][j] != 0.0) return Status::bad_dimension;
    if (i >= order && (image.b[i][0] != 0.0 || image.b[i][1] != 0.0 || image.c[i] != 0.0)) return Status::bad_dimension;
  }
  return Status::ok;
}

}  // namespace rths
