#pragma once
#include <cstdint>

#include "drivers/adc/adc_frame.hpp"
#include "firmware/core/real.hpp"
#include "firmware/io/channel_calibration.hpp"
// Counts to engineering units: volts = counts * full_scale / 2^(bits-1), then the sensor's
// calibration gain (units per volt) and offset. Kept as one multiply-add per channel, so the
// tick does no division, and so that a Q-format build can fold it into one scaled constant.
namespace rths {

class AdcChannelScaling {
 public:
  void configure(const ChannelCalibration& calibration) {
    units_per_count_ = real(calibration.units_per_volt * kAdcFullScaleVolts / double(1 << (kAdcBits - 1)));
    offset_ = real(calibration.offset);
  }
  real to_units(std::int32_t counts) const { return units_per_count_ * real(counts) + offset_; }

 private:
  real units_per_count_ = 0;
  real offset_ = 0;
};

}  // namespace rths
