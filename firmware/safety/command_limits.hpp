#pragma once
#include <cstdint>

#include "firmware/safety/safety_causes.hpp"
// The safety supervisor's limits and reactions, as a rig names them. They belong to the safety
// module (the supervisor checks and takes them); the tick's RigConfiguration carries one set.
namespace rths {

// The velocity check's window: at most 64 ticks (7.8 ms at 8192 Hz).
inline constexpr std::uint32_t kMaxVelocityWindowTicks = 64;

// The supervisor's limits (docs/safety-concept.md), per tick: the rig file gives every window in
// seconds and every rate per second, and its reader converts them once for the rig's tick rate
// (host-tools/config/rig_file.cpp), so that detection times hold in seconds at any rate. The
// first four are required; every other field has a default that keeps its check off (0) or a
// conservative reaction, so that a rig that does not name a limit still runs, and one that does
// gets exactly what it names.
struct CommandLimits {
  double max_command;          // |x_c| (displacement units), inside the actuator stroke
  double max_command_step;     // |x_c(k) - x_c(k-1)| per tick: the rate limit, in every state
  double max_displacement;     // |x_m| soft stroke limit, inside the actuator's half stroke
  double max_force;            // |f_m| soft force limit, below the actuator's force capacity

  double safe_position = 0.0;     // where "ramp to safe" takes the command (mid-stroke)
  double safe_ramp_step = 0.0;    // per-tick step of that ramp; 0 = max_command_step
  double max_velocity = 0.0;      // |v_m| (units/s) from the LVDT over the window below; 0 = off
  std::uint32_t velocity_window_ticks = 8;  // 1..kMaxVelocityWindowTicks (8 = 7.8 ms at 1024 Hz)
  std::uint32_t noise_average_ticks = 64;   // the noise estimate's averaging (62.5 ms at 1024 Hz)
  double max_tracking_error = 0.0;        // |x_m(k) - x_d(k)|; 0 = off
  std::uint32_t tracking_error_ticks = 1; // ... for this many consecutive running ticks
  double max_command_deviation = 0.0;     // |x_c(k) - x_d(k+1)| while running, for as many
                                          // ticks (the same cause); 0 = off
  double max_desired_displacement = 0.0;  // |x_d| growth bound of the substructure; 0 = off
                                          // (non-finite values are always caught)
  std::uint32_t sensor_stuck_ticks = 0;   // identical ADC counts for this many ticks ...; 0 = off
  double sensor_stuck_travel = 0.0;       // ... while the command travelled at least this far
  double max_displacement_noise = 0.0;    // LVDT noise RMS estimate above this trips; 0 = off
  double max_force_noise = 0.0;           // load-cell noise RMS estimate; 0 = off
  std::int32_t adc_rail_margin_counts = 0;  // counts within this of the ADC's end codes = rail
  std::uint32_t max_missed_ticks = 0;     // timer periods that may pass without a tick
  // true: configuration goes straight to running (host emulation, bench runs). false: the
  // operator must arm and start (a lab rig).
  bool start_on_configure = true;

  // Reaction per cause, indexed by TripCause (the defaults are the project's safety concept).
  LimitAction action[kTripCauseCount] = {
      LimitAction::indicate,        // none (unused)
      LimitAction::hydraulics_off,  // emergency_stop
      LimitAction::interlock,       // hydraulic_pressure
      LimitAction::interlock,       // sc6000_limit
      LimitAction::interlock,       // sc6000_interlock
      LimitAction::interlock,       // host_request
      LimitAction::hold,            // tick_overrun
      LimitAction::hold,            // missed_ticks
      LimitAction::ramp_to_safe,    // stroke_limit
      LimitAction::ramp_to_safe,    // force_limit
      LimitAction::indicate,        // command_magnitude (the command is clamped anyway)
      LimitAction::indicate,        // command_rate (the command is rate-limited anyway)
      LimitAction::hold,            // velocity_limit
      LimitAction::hold,            // tracking_error
      LimitAction::hold,            // displacement_sensor_range
      LimitAction::hold,            // displacement_sensor_stuck
      LimitAction::hold,            // displacement_sensor_noise
      LimitAction::hold,            // force_sensor_range
      LimitAction::hold,            // force_sensor_stuck
      LimitAction::hold,            // force_sensor_noise
      LimitAction::hold,            // non_finite
      LimitAction::hold,            // divergence
  };
};

}  // namespace rths
