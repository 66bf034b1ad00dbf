#pragma once
#include <cstdint>

#include "drivers/dac/dac_converter.hpp"
#include "firmware/core/real.hpp"
#include "firmware/io/channel_calibration.hpp"
// Engineering units to DAC counts (16- or 18-bit bipolar over +-10 V), saturating at the
// converter's ends and mapping NaN to the mid-scale count: a fault upstream must never turn
// into an arbitrary voltage on the servo-valve command.
namespace rths {

class DacChannelScaling {
 public:
  void configure(const ChannelCalibration& calibration, int bits) {
    bits_ = bits;
    max_count_ = (std::int32_t(1) << (bits - 1)) - 1;
    counts_per_unit_ = real(double(1 << (bits - 1)) / kDacFullScaleVolts / calibration.units_per_volt);
    offset_ = real(calibration.offset);
  }

  std::int32_t to_counts(real value) const { return rounded(exact_counts(value)); }

  // The command in counts before rounding (NaN stays NaN: rounded() maps it to mid-scale).
  real exact_counts(real value) const { return (value - offset_) * counts_per_unit_; }

  // Counts to the nearest whole count, saturating at the converter's ends.
  std::int32_t rounded(real counts) const {
    if (!(counts == counts)) return 0;  // NaN
    if (counts >= real(max_count_)) return max_count_;
    if (counts <= real(-max_count_ - 1)) return -max_count_ - 1;
    // Round half away from zero without libm, the same on every board.
    return counts >= 0 ? std::int32_t(counts + real(0.5)) : -std::int32_t(-counts + real(0.5));
  }

  real to_units(std::int32_t counts) const { return real(counts) / counts_per_unit_ + offset_; }
  int bits() const { return bits_; }

 private:
  real counts_per_unit_ = 0;
  real offset_ = 0;
  std::int32_t max_count_ = 0;
  int bits_ = 16;
};

}  // namespace rths
