#include "firmware/core/status.hpp"

namespace rths {

const char* describe(Status status) {
  switch (status) {
    case Status::ok: return "ok";
    case Status::bad_magic: return "not a coefficient image (bad magic number)";
    case Status::bad_layout_version: return "unsupported layout version";
    case Status::bad_crc: return "CRC mismatch";
    case Status::bad_dimension: return "dimension out of range";
    case Status::not_finite: return "coefficient is NaN or infinite";
    case Status::unstable_controller: return "controller is not stable (spectral radius >= 1)";
    case Status::bad_sample_rate: return "sample rate does not match the tick";
    case Status::bad_limit: return "limit out of range or inconsistent";
    case Status::bad_structure: return "structural model is not valid";
    case Status::too_long: return "record longer than its buffer";
    case Status::refused_while_running: return "refused while a test is running";
    case Status::activation_pending: return "the previous activation has not been taken by the tick yet";
    case Status::store_failed: return "the persistent coefficient store could not be written";
    case Status::bad_fixed_point_scaling:
      return "fixed-point scaling missing or not representable in Q31 (re-export the set with `rths design`)";
    case Status::bad_tick_rate: return "tick rate outside 512..8192 Hz";
    case Status::bad_time_step: return "structure time step is not the tick period (1/rate)";
    case Status::bad_actuator_count: return "structure's actuator count differs from the tick's channels (1)";
    case Status::bad_dac_bits: return "DAC resolution must be 16 or 18 bits";
    case Status::bad_calibration: return "calibration gain zero or not finite, or offset not finite";
    case Status::bad_adaptation:
      return "adaptive tracking parameters out of range (gain 2^-7..2^-20, memory 2^-2..2^-16, amplitude 1..50 %, lead 1..64/16 tick), or present without their flag";
  }
  return "unknown status";
}

}  // namespace rths
