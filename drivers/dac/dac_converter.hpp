#pragma once
// The command DAC at count level: bipolar over +-10 V, 16 or 18 bits (the rig's dac_bits).
// Engineering units are the firmware's business (firmware/io/dac_scaling.hpp).
namespace rths {

inline constexpr double kDacFullScaleVolts = 10.0;

}  // namespace rths
