#pragma once
#include <cstdint>
// Results of configuration-time operations. The firmware has no exceptions: every operation
// that can refuse its input returns a Status, and the caller leaves its state untouched when
// the Status is not ok.
namespace rths {

enum class Status : std::uint8_t {
  ok = 0,
  bad_magic,
  bad_layout_version,
  bad_crc,
  bad_dimension,
  not_finite,
  unstable_controller,
  bad_sample_rate,
  bad_limit,
  bad_structure,
  too_long,
  refused_while_running,
  activation_pending,  // calibration: the previous activation is not yet taken by the tick
  store_failed,        // calibration: the persistent store could not be written
  bad_fixed_point_scaling,  // Q31 exponents missing, out of range, or a row not representable
  bad_tick_rate,            // the rig's tick rate is outside kMinTickRateHz..kMaxTickRateHz
  bad_time_step,            // the structure's time step is not the tick period 1/rate
  bad_actuator_count,       // the structure drives more or fewer actuators than the tick serves
  bad_dac_bits,             // the rig's DAC resolution is neither 16 nor 18 bits
  bad_calibration,          // a sensor or command gain is zero or not finite, or its offset not finite
  bad_adaptation,           // adaptive tracking parameters out of range, or set without its flag
};

// A short English phrase for each status, for consoles and host tools.
const char* describe(Status status);

}  // namespace rths
