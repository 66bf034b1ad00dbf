#pragma once
#include <cstdint>

#include "drivers/adc/adc_frame.hpp"
// The converters of the emulated boards: volts to ADC counts (quantised, clipped at full
// scale, as the 18-bit converter does) and DAC counts to volts. Shared by the host-emulation
// board and the replay specimen in the QEMU image, so both see the same quantisation.
namespace rths {

inline std::int32_t emulated_adc_convert(double volts) {
  const double lsb = kAdcFullScaleVolts / double(1 << (kAdcBits - 1));
  const std::int32_t max_count = (1 << (kAdcBits - 1)) - 1;
  const double counts = volts / lsb;
  // NaN (a simulated plant that diverged) reads as a broken wire does: the bottom end code,
  // which the safety supervisor's range check sees. Reading it as 0 V would hide it.
  if (!(counts == counts)) return -max_count - 1;
  if (counts >= max_count) return max_count;
  if (counts <= -max_count - 1) return -max_count - 1;
  return counts >= 0 ? std::int32_t(counts + 0.5) : -std::int32_t(-counts + 0.5);
}

inline double emulated_dac_volts(std::int32_t counts, int bits, double full_scale_volts = 10.0) {
  return double(counts) * full_scale_volts / double(1 << (bits - 1));
}

}  // namespace rths
