#include "host-tools/design/linear_inverse_compensation.hpp"
#include "host-tools/design/fixed_point_scaling.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace rths::host {

CoefficientImage make_linear_inverse_image(double alpha, std::uint32_t sample_rate_hz) {
  if (!std::isfinite(alpha) || alpha < 1.0)
    throw std::invalid_argument("linear inverse compensation: alpha must be at least 1, found " + std::to_string(alpha));
  CoefficientImage image = make_inner_loop_only_image(sample_rate_hz);
  image.strategy = static_cast<std::uint16_t>(TrackingStrategy::linear_inverse);
  image.controller_order = 1;
  image.a[0][0] = 0.0;  // state = x_d(k - 1)
  image.b[0][0] = 1.0;
  image.c[0] = -(alpha - 1.0);
  image.d[0] = alpha;
  scale_for_fixed_point(image);
  seal_coefficient_image(image);
  return image;
}

}  // namespace rths::host
