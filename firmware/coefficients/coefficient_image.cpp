#include "firmware/coefficients/coefficient_image.hpp"

#include <cmath>
#include <cstring>

#include "firmware/core/crc32.hpp"
#include "firmware/signal/q31_format.hpp"
#include "firmware/signal/q31_state_space_controller.hpp"
#include "firmware/signal/tracking_arithmetic.hpp"

namespace rths {
namespace {

bool all_finite(const double* values, int count) {
  for (int i = 0; i < count; ++i) {
    if (!std::isfinite(values[i])) return false;
  }
  return true;
}

// Spectral radius below one, decided without an eigen-solver (none runs on the target):
// A^(2^24) is formed by 24 squarings. If every eigenvalue has modulus below one, the power
// tends to zero whatever the transient growth of a non-normal A; an eigenvalue on or outside
// the unit circle keeps it from decaying (or overflows it to infinity). 2^24 ticks is 4.5 hours
// at 1024 Hz, so a pole slower than that is treated as unstable, which is the safe side.
bool spectral_radius_below_one(const CoefficientImage& image, ImageCheckScratch& scratch) {
  const int n = image.controller_order;
  if (n == 0) return true;
  double (&power)[kMaxControllerOrder][kMaxControllerOrder] = scratch.power;
  double (&product)[kMaxControllerOrder][kMaxControllerOrder] = scratch.product;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) power[i][j] = image.a[i][j];
  for (int squaring = 0; squaring < 24; ++squaring) {
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) {
        double sum = 0.0;
        for (int k = 0; k < n; ++k) sum += power[i][k] * power[k][j];
        product[i][j] = sum;
      }
    std::memcpy(power, product, sizeof(power));
  }
  double norm_squared = 0.0;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) norm_squared += power[i][j] * power[i][j];
  return std::isfinite(norm_squared) && norm_squared < 1e-6;
}

bool signal_exponent_in_range(int exponent) {
  return exponent >= q31::kMinSignalExponent && exponent <= q31::kMaxSignalExponent;
}

// The Q31 scaling is usable: every exponent in range and every coefficient row of the scaled
// system representable with a rounding shift of at least one (the rows that
// Q31StateSpaceController and Q31BiquadCascade form at configuration).
bool fixed_point_scaling_usable(const CoefficientImage& image) {
  const int n = image.controller_order;
  if (!signal_exponent_in_range(image.output_exponent) || !signal_exponent_in_range(image.filter_exponent)) return false;
  for (int j = 0; j < kControllerInputs; ++j)
    if (!signal_exponent_in_range(image.input_exponent[j])) return false;
  for (int i = 0; i < n; ++i)
    if (!signal_exponent_in_range(image.state_exponent[i])) return false;
  double row[Q31StateSpaceController::kRowLength];
  for (int i = 0; i <= n; ++i) {  // the n state rows, then the output row
    Q31StateSpaceController::scaled_row(image, i, row);
    if (q31::row_exponent(row, n + kControllerInputs) > q31::kMaxCoefficientExponent) return false;
  }
  for (int s = 0; s < image.filter_sections; ++s) {
    const BiquadCoefficients& c = image.feedback_filter[s];
    const double section[5] = {c.b0, c.b1, c.b2, c.a1, c.a2};
    if (q31::row_exponent(section, 5) > q31::kMaxCoefficientExponent) return false;
  }
  return true;
}

// Off: all four bytes zero (as every set before the stage) and no mode band (a part of the stage).
// On: each parameter in its range.
bool adaptation_usable(const CoefficientImage& image) {
  const TrackingAdaptation& p = image.adaptation;
  if ((image.flags & kFlagAdaptiveTracking) == 0)
    return (image.flags & kFlagAdaptiveModeBand) == 0 && p.gain_exponent == 0 && p.memory_exponent == 0 && p.amplitude_bound_percent == 0 &&
           p.lead_bound_sixteenths == 0;
  return p.gain_exponent >= kMinAdaptationGainExponent && p.gain_exponent <= kMaxAdaptationGainExponent &&
         p.memory_exponent >= kMinAdaptationMemoryExponent && p.memory_exponent <= kMaxAdaptationMemoryExponent &&
         p.amplitude_bound_percent >= 1 && p.amplitude_bound_percent <= kMaxAdaptationAmplitudePercent &&
         p.lead_bound_sixteenths >= 1 && p.lead_bound_sixteenths <= kMaxAdaptationLeadSixteenths;
}

}  // namespace

std::uint32_t coefficient_image_crc(const CoefficientImage& image) {
  return crc32(&image, offsetof(CoefficientImage, crc32));
}

void seal_coefficient_image(CoefficientImage& image) { image.crc32 = coefficient_image_crc(image); }

Status check_coefficient_image(const CoefficientImage& image, std::uint32_t tick_rate_hz) {
  ImageCheckScratch scratch;
  return check_coefficient_image(image, tick_rate_hz, scratch);
}

Status check_coefficient_image(const CoefficientImage& image, std::uint32_t tick_rate_hz, ImageCheckScratch& scratch) {
  if (image.magic != kCoefficientImageMagic) return Status::bad_magic;
  if (image.layout_version != kCoefficientLayoutVersion) return Status::bad_layout_version;
  if (image.crc32 != coefficient_image_crc(image)) return Status::bad_crc;
  if (image.sample_rate_hz != tick_rate_hz) return Status::bad_sample_rate;
  if (image.controller_order > kMaxControllerOrder || image.filter_sections > kMaxFilterSections ||
      image.strategy > static_cast<std::uint16_t>(TrackingStrategy::h_infinity))
    return Status::bad_dimension;
  if (!all_finite(&image.feedback_filter[0].b0, kMaxFilterSections * 5) ||
      !all_finite(&image.a[0][0], kMaxControllerOrder * kMaxControllerOrder) ||
      !all_finite(&image.b[0][0], kMaxControllerOrder * kControllerInputs) ||
      !all_finite(image.c, kMaxControllerOrder) || !all_finite(image.d, kControllerInputs))
    return Status::not_finite;
  // A biquad's poles are inside the unit circle iff |a2| < 1 and |a1| < 1 + a2 (Jury).
  for (int s = 0; s < image.filter_sections; ++s) {
    const BiquadCoefficients& section = image.feedback_filter[s];
    if (!(std::fabs(section.a2) < 1.0 && std::fabs(section.a1) < 1.0 + section.a2))
      return Status::unstable_controller;
  }
  if (!spectral_radius_below_one(image, scratch)) return Status::unstable_controller;
  if (!adaptation_usable(image)) return Status::bad_adaptation;
  const bool scaled = (image.flags & kFlagFixedPointScaled) != 0;
  if ((kControllerIsQ31 && !scaled) || (scaled && !fixed_point_scaling_usable(image)))
    return Status::bad_fixed_point_scaling;
  return Status::ok;
}

CoefficientImage make_inner_loop_only_image(std::uint32_t sample_rate_hz) {
  CoefficientImage image{};
  image.magic = kCoefficientImageMagic;
  image.layout_version = kCoefficientLayoutVersion;
  image.strategy = static_cast<std::uint16_t>(TrackingStrategy::inner_loop_only);
  image.sample_rate_hz = sample_rate_hz;
  image.d[0] = 1.0;  // x_c = x_d
  // Its Q31 scaling needs no design: the output is the input, and both get +-4 in, twice the
  // +-2 in of the 4 in stroke (the range the host tool scales designs for).
  image.flags = kFlagFixedPointScaled;
  image.input_exponent[0] = image.input_exponent[1] = 2;
  image.output_exponent = 2;
  image.filter_exponent = 2;
  seal_coefficient_image(image);
  return image;
}

}  // namespace rths
