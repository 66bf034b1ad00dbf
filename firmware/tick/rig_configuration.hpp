#pragma once
#include <cstdint>

#include "firmware/io/channel_calibration.hpp"
#include "firmware/safety/command_limits.hpp"
// What the control image knows about the rig it drives: the tick rate, sensor and converter
// calibrations, and the actuator's limits. Engineering units are the lab's choice (the thesis
// uses in, lb, s; SI works the same); every value here is in those units.
namespace rths {

// The tick rate is the rig's (RigConfiguration::tick_rate_hz, from the rig file's
// sample_rate_hz); the tick refuses a rate outside these bounds. 512 Hz is the slowest rate at
// which an RTHS loop of a few Hz still has a useful phase margin; 8192 Hz is the fastest the
// fixed windows are sized for (kMaxVelocityWindowTicks, firmware/safety/command_limits.hpp).
inline constexpr std::uint32_t kMinTickRateHz = 512;
inline constexpr std::uint32_t kMaxTickRateHz = 8192;
// The thesis's rig runs at 1024 Hz: the rate a rig file that names none gets, and the rate of
// the XCP node, which has no rig. Nothing in the tick uses it.
inline constexpr std::uint32_t kThesisTickRateHz = 1024;
// The channels one tick serves: one actuator, one LVDT, one load cell (MIMO is a later issue).
inline constexpr int kTickChannels = 1;

struct RigConfiguration {
  std::uint32_t tick_rate_hz;              // kMinTickRateHz..kMaxTickRateHz
  ChannelCalibration displacement_sensor;  // LVDT: units per volt
  ChannelCalibration force_sensor;         // load cell: units per volt
  ChannelCalibration command_output;       // DAC: displacement units per volt of command
  int dac_bits;                            // 16 or 18
  // First-order noise shaping of the DAC's rounding (firmware/io/dac_noise_shaping.hpp).
  bool dac_noise_shaping = false;
  CommandLimits limits;
};

}  // namespace rths
