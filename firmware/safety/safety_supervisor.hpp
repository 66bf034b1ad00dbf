#pragma once
#include <cstdint>

#include "drivers/adc/adc_frame.hpp"
#include "drivers/interlock/sc6000_interlock.hpp"
#include "firmware/core/real.hpp"
#include "firmware/core/status.hpp"
#include "firmware/safety/command_limits.hpp"
#include "firmware/safety/safety_causes.hpp"
#include "firmware/safety/rate_limit_oscillation.hpp"
#include "firmware/safety/sensor_monitor.hpp"
// The last word before the DAC (docs/safety-concept.md). Every tick, after the controller and
// before the DAC write, it takes the interlock and watchdog inputs, the measurements and the
// controller's requested command, checks every limit, moves its state machine and decides the
// command that is actually written and the requests to the SC6000.
//
// States and transitions (commands are queued with request() and act at the next tick):
//   boot    --configure-->                      safe (or running when start_on_configure)
//   safe    --arm, nothing latched or active--> armed
//   armed   --start-->                          running
//   running --hold-->                           hold
//   hold    --start-->                          running   (bumpless: rate-limited transfer)
//   safe/armed/running/hold --a cause whose action is not "indicate"--> tripped (latched)
//   tripped --reset, no latched cause and no tripping cause present--> safe
// A cause whose action is "indicate" only latches a warning; reset clears it once it is gone.
//
// Invariants, whatever the inputs (tests/safety checks them with random fault sequences):
//   - the written command is finite, |x_c| <= max_command, |x_c(k) - x_c(k-1)| <= max_command_step;
//   - tripped is left only through an accepted reset; a reset is refused while a cause persists.
//
// No heap, no virtual calls, no exceptions; a few hundred operations per tick.
namespace rths {

struct SafetyInputs {
  InterlockInputs interlocks;
  AdcFrame adc;                  // raw counts (range and stuck checks)
  real measured_displacement;    // x_m(k)
  real measured_force;           // f_m(k)
  real desired_displacement;     // x_d(k+1) from the substructure (tracked next tick)
  real requested_command;        // the controller's x_c(k), before any limit
};

class SafetySupervisor {
 public:
  // Checks a set of limits without taking it.
  static Status check(const CommandLimits& limits) {
    const auto positive = [](double v) { return v > 0.0 && v - v == 0.0; };
    const auto non_negative = [](double v) { return v >= 0.0 && v - v == 0.0; };
    if (!positive(limits.max_command) || !positive(limits.max_command_step) ||
        !positive(limits.max_displacement) || !positive(limits.max_force))
      return Status::bad_limit;
    if (!non_negative(limits.safe_ramp_step) || limits.safe_ramp_step > limits.max_command_step ||
        !non_negative(limits.max_velocity) || !non_negative(limits.max_tracking_error) ||
        !non_negative(limits.max_command_deviation) ||
        !non_negative(limits.max_desired_displacement) || !non_negative(limits.sensor_stuck_travel) ||
        !non_negative(limits.max_displacement_noise) || !non_negative(limits.max_force_noise) ||
        limits.tracking_error_ticks < 1 || limits.adc_rail_margin_counts < 0 ||
        limits.velocity_window_ticks < 1 || limits.velocity_window_ticks > kMaxVelocityWindowTicks ||
        limits.noise_average_ticks < 1 ||
        !(limits.safe_position - limits.safe_position == 0.0) ||
        limits.safe_position > limits.max_command || limits.safe_position < -limits.max_command)
      return Status::bad_limit;
    for (int i = 0; i < kTripCauseCount; ++i)
      if (static_cast<unsigned>(limits.action[i]) > static_cast<unsigned>(LimitAction::hydraulics_off))
        return Status::bad_limit;
    // The E-stop chain must at least take the SC6000 into program interlock.
    if (limits.action[static_cast<int>(TripCause::emergency_stop)] < LimitAction::interlock) return Status::bad_limit;
    return Status::ok;
  }

  // Takes limits checked by check(), for a tick at tick_rate_hz (checked by the tick). From
  // boot the command starts at 0 (the DAC's mid-scale, what it drove before the image ran); a
  // later configure keeps the last command, so that reconfiguring never steps the actuator.
  void configure(const CommandLimits& limits, std::uint32_t tick_rate_hz) {
    limits_ = limits;
    velocity_per_window_change_ = real(tick_rate_hz) / real(limits.velocity_window_ticks);
    max_command_ = real(limits.max_command);
    max_step_ = real(limits.max_command_step);
    ramp_step_ = real(limits.safe_ramp_step > 0.0 ? limits.safe_ramp_step : limits.max_command_step);
    const real stuck_travel = real(limits.sensor_stuck_travel);
    displacement_monitor_.configure(limits.adc_rail_margin_counts, limits.sensor_stuck_ticks, stuck_travel,
                                    real(limits.max_displacement_noise), limits.noise_average_ticks);
    force_monitor_.configure(limits.adc_rail_margin_counts, limits.sensor_stuck_ticks, stuck_travel,
                             real(limits.max_force_noise), limits.noise_average_ticks);
    if (state_ == SafetyState::boot) last_command_ = real(0);
    state_ = limits.start_on_configure ? SafetyState::running : SafetyState::safe;
    latched_ = 0;
    active_ = 0;
    first_cause_ = TripCause::none;
    taken_sequence_ = pending_sequence_;  // a command queued before configure is dropped
    last_result_ = CommandResult::none;
    tracking_error_ticks_ = 0;
    command_deviation_ticks_ = 0;
    rate_limit_oscillation_.configure(tick_rate_hz / RateLimitOscillation::kWindowsPerSecond);
    previous_desired_ = real(0);
    have_previous_desired_ = false;
    velocity_samples_ = 0;
    velocity_head_ = 0;
    for (real& x : displacement_window_) x = real(0);
  }

  // Queues an operator / host command for the next tick (the latest request wins). May be
  // called from a context that the tick interrupts (the host link's handler): the command is
  // stored before its sequence number, both volatile, and the tick takes a command only when
  // the number has moved, so a request is never half-seen or lost to the tick's clearing.
  void request(SafetyCommand command) {
    pending_ = command;
    pending_sequence_ = static_cast<std::uint8_t>(pending_sequence_ + 1);
  }

  // One tick. Returns the command to write; `command_altered` is true when it differs from the
  // controller's request (saturated, rate-limited, held or ramping), for anti-windup.
  real supervise(const SafetyInputs& in, bool& command_altered) {
    active_ = evaluate(in);
    apply_pending_command();
    latch(active_);

    real target = last_command_;
    real step = max_step_;
    bool follows_request = false;  // the target is the controller's request (anti_windup_command())
    if (state_ == SafetyState::running) {
      const real requested = in.requested_command;
      if (is_finite(requested)) {
        target = clamp(requested, max_command_);
        follows_request = true;
      }
    } else if (state_ == SafetyState::tripped && reaction() == LimitAction::ramp_to_safe) {
      target = real(limits_.safe_position);
      step = ramp_step_;
    }
    real command = last_command_ + clamp(target - last_command_, step);
    command = clamp(command, max_command_);
    if (!is_finite(command)) command = last_command_;  // cannot happen; never let NaN through
    command_altered = state_ != SafetyState::running || command != in.requested_command;
    // Running, the controller's state follows its request limited in magnitude only; the rate
    // limit's clip is left to the loop (see anti_windup_command()).
    anti_windup_command_ = follows_request ? target : command;
    last_command_ = command;
    return command;
  }

  // The command the controller's state is to describe after this tick (firmware/safety/
  // anti_windup.hpp): outside "running" the command written (held, ramping, tripped), so control
  // comes back bumplessly; running, the request clamped to +-max_command but not to the rate
  // limit. Back-calculated, a rate-limited tick runs the controller with its zeros as poles
  // (A - b0 c / d0; for the H-infinity designs one is the Tustin zero at z = -1): the state is
  // pulled to the clipped command instead of acting on the error. With sensor noise, which
  // clips sporadic ticks, that turned into a limit cycle at about 30 Hz (the loop's crossover)
  // with the command held at the rate limit, and a trip: thesis rig, LVDT noise 3e-4 in RMS,
  // robust design, at every w from 2 to 15 Hz. Without it those runs are stable, their error
  // that of the noise-free run (docs/safety-concept.md, "Saturation, anti-windup and bumpless
  // transfer"). A clip
  // of a few ticks is not windup: the loop sees the actuator behind and corrects it as any
  // disturbance, and the rate limiter still bounds every step written.
  real anti_windup_command() const { return anti_windup_command_; }

  InterlockOutputs outputs() const {
    InterlockOutputs out{};
    const bool interlocked = state_ == SafetyState::tripped && reaction() >= LimitAction::interlock;
    out.program_hold = state_ == SafetyState::boot || state_ == SafetyState::safe || interlocked;
    out.hydraulics_off = state_ == SafetyState::tripped && reaction() == LimitAction::hydraulics_off;
    return out;
  }

  SafetyState state() const { return state_; }
  // The cause that tripped the supervisor first (none when not tripped).
  TripCause cause() const { return first_cause_; }
  std::uint32_t latched_causes() const { return latched_; }  // cause_bit() mask, trips and warnings
  std::uint32_t active_causes() const { return active_; }    // conditions present this tick
  bool latched(TripCause cause) const { return (latched_ & cause_bit(cause)) != 0; }
  bool active(TripCause cause) const { return (active_ & cause_bit(cause)) != 0; }
  CommandResult last_command_result() const { return last_result_; }
  real last_command() const { return last_command_; }
  const CommandLimits& limits() const { return limits_; }

  // The most severe reaction among the latched causes.
  LimitAction reaction() const {
    LimitAction worst = LimitAction::indicate;
    for (int i = 1; i < kTripCauseCount; ++i)
      if ((latched_ & (std::uint32_t(1) << i)) && limits_.action[i] > worst) worst = limits_.action[i];
    return worst;
  }

 private:
  static bool is_finite(real x) { return x - x == real(0); }
  static real magnitude(real x) { return x < 0 ? -x : x; }
  static real clamp(real x, real bound) { return x > bound ? bound : (x < -bound ? -bound : x); }

  std::uint32_t evaluate(const SafetyInputs& in) {
    std::uint32_t found = 0;
    const auto mark = [&found](bool condition, TripCause cause) {
      if (condition) found |= cause_bit(cause);
    };
    const InterlockInputs& lines = in.interlocks;
    mark(lines.emergency_stop, TripCause::emergency_stop);
    mark(lines.hydraulic_pressure_low, TripCause::hydraulic_pressure);
    mark(lines.sc6000_limit, TripCause::sc6000_limit);
    mark(lines.sc6000_interlock, TripCause::sc6000_interlock);
    mark(lines.host_interlock_request, TripCause::host_request);
    mark(lines.tick_overrun, TripCause::tick_overrun);
    mark(lines.missed_ticks > limits_.max_missed_ticks, TripCause::missed_ticks);

    const real x = in.measured_displacement;
    const real f = in.measured_force;
    // Comparisons written so that NaN fails them the unsafe way is not needed: NaN is its own
    // cause (non_finite), and every magnitude test below is false for NaN.
    mark(magnitude(x) > real(limits_.max_displacement), TripCause::stroke_limit);
    mark(magnitude(f) > real(limits_.max_force), TripCause::force_limit);

    const bool running = state_ == SafetyState::running;
    const real requested = in.requested_command;
    mark(running && magnitude(requested) > max_command_, TripCause::command_magnitude);
    const real step_asked = requested - last_command_;
    const bool beyond_rate = running && magnitude(step_asked) > max_step_;
    mark(beyond_rate, TripCause::command_rate);
    // A loop mode held at the rate limit (rate_limit_oscillation.hpp): the test is over.
    if (running) {
      const int side = beyond_rate ? (step_asked > 0 ? 1 : -1) : 0;
      mark(rate_limit_oscillation_.update(side), TripCause::divergence);
    } else {
      rate_limit_oscillation_.reset();
    }

    // Velocity over a window of LVDT samples: a difference over one tick would turn the LVDT's
    // noise into 1.4 times the rate times its RMS.
    const int window = static_cast<int>(limits_.velocity_window_ticks);
    const real oldest = displacement_window_[velocity_head_];
    displacement_window_[velocity_head_] = is_finite(x) ? x : real(0);
    velocity_head_ = (velocity_head_ + 1) % window;
    if (velocity_samples_ < window) {
      ++velocity_samples_;
    } else if (limits_.max_velocity > 0.0) {
      const real velocity = (x - oldest) * velocity_per_window_change_;
      mark(magnitude(velocity) > real(limits_.max_velocity), TripCause::velocity_limit);
    }

    // Tracking error: while running, x_m(k) against x_d for step k (computed last tick); in
    // every other state against the command held or ramped (x_c(k-1)): the substructure runs
    // on while the actuator is held, so only the actuator's following of its own command tells
    // whether the fault is still there.
    const real tracked = running ? previous_desired_ : last_command_;
    const bool comparable = running ? have_previous_desired_ : state_ != SafetyState::boot;
    if (comparable && limits_.max_tracking_error > 0.0 &&
        magnitude(x - tracked) > real(limits_.max_tracking_error)) {
      if (tracking_error_ticks_ < limits_.tracking_error_ticks) ++tracking_error_ticks_;
    } else {
      tracking_error_ticks_ = 0;
    }
    // The same hazard seen through the command: a working actuator follows its command up to
    // its lag and DC gain, so while running x_c estimates where the actuator really goes. A
    // feedback controller follows a drifting or frozen LVDT with the command, keeping the
    // measured error small while the actuator walks away; the command's deviation from the
    // x_d(k+1) it was computed for shows it. Only while running: in every other state the
    // controller is not in charge (the measured error against the held command above is what
    // tells whether the fault is still there).
    if (running && limits_.max_command_deviation > 0.0 &&
        magnitude(requested - in.desired_displacement) > real(limits_.max_command_deviation)) {
      if (command_deviation_ticks_ < limits_.tracking_error_ticks) ++command_deviation_ticks_;
    } else {
      command_deviation_ticks_ = 0;
    }
    mark(tracking_error_ticks_ >= limits_.tracking_error_ticks ||
             command_deviation_ticks_ >= limits_.tracking_error_ticks,
         TripCause::tracking_error);
    previous_desired_ = in.desired_displacement;
    have_previous_desired_ = running && is_finite(in.desired_displacement);

    const SensorFindings lvdt = displacement_monitor_.update(in.adc.displacement_counts, x, last_command_);
    mark(lvdt.out_of_range, TripCause::displacement_sensor_range);
    mark(lvdt.stuck, TripCause::displacement_sensor_stuck);
    mark(lvdt.noisy, TripCause::displacement_sensor_noise);
    const SensorFindings load_cell = force_monitor_.update(in.adc.force_counts, f, last_command_);
    mark(load_cell.out_of_range, TripCause::force_sensor_range);
    mark(load_cell.stuck, TripCause::force_sensor_stuck);
    mark(load_cell.noisy, TripCause::force_sensor_noise);

    mark(!is_finite(x) || !is_finite(f) || !is_finite(in.desired_displacement) || !is_finite(requested),
         TripCause::non_finite);
    mark(limits_.max_desired_displacement > 0.0 &&
             magnitude(in.desired_displacement) > real(limits_.max_desired_displacement),
         TripCause::divergence);
    return found;
  }

  void apply_pending_command() {
    const std::uint8_t sequence = pending_sequence_;
    if (sequence == taken_sequence_) return;
    taken_sequence_ = sequence;
    const SafetyCommand command = pending_;
    if (command == SafetyCommand::none) return;
    CommandResult result = CommandResult::refused_wrong_state;
    switch (command) {
      case SafetyCommand::arm:
        if (state_ == SafetyState::safe) {
          if ((latched_ | trips(active_)) != 0) {
            result = CommandResult::refused_cause_active;
          } else {
            state_ = SafetyState::armed;
            result = CommandResult::accepted;
          }
        }
        break;
      case SafetyCommand::start:
        if (state_ == SafetyState::armed || state_ == SafetyState::hold) {
          state_ = SafetyState::running;
          tracking_error_ticks_ = 0;
          command_deviation_ticks_ = 0;
          rate_limit_oscillation_.reset();
          result = CommandResult::accepted;
        }
        break;
      case SafetyCommand::hold:
        if (state_ == SafetyState::running) {
          state_ = SafetyState::hold;
          result = CommandResult::accepted;
        }
        break;
      case SafetyCommand::reset:
        if (state_ == SafetyState::boot) break;
        // Refused while a latched cause is present, and while a tripping cause is present that
        // has not latched yet (it would latch in this very tick and trip again: the reset
        // must not be reported as accepted, nor clear the record of the first cause).
        if ((latched_ & active_) != 0 || trips(active_) != 0) {
          result = CommandResult::refused_cause_active;
        } else {
          latched_ = 0;
          if (state_ == SafetyState::tripped) {
            state_ = SafetyState::safe;
            first_cause_ = TripCause::none;
          }
          result = CommandResult::accepted;
        }
        break;
      case SafetyCommand::none:
        break;
    }
    last_result_ = result;
  }

  // The causes in `mask` whose action trips (is more than "indicate").
  std::uint32_t trips(std::uint32_t mask) const {
    std::uint32_t out = 0;
    for (int i = 1; i < kTripCauseCount; ++i)
      if ((mask & (std::uint32_t(1) << i)) && limits_.action[i] != LimitAction::indicate) out |= std::uint32_t(1) << i;
    return out;
  }

  void latch(std::uint32_t found) {
    if (state_ == SafetyState::boot || found == 0) return;
    latched_ |= found;
    const std::uint32_t tripping = trips(found);
    if (tripping != 0 && state_ != SafetyState::tripped) {
      state_ = SafetyState::tripped;
      for (int i = 1; i < kTripCauseCount; ++i)
        if (tripping & (std::uint32_t(1) << i)) {
          first_cause_ = static_cast<TripCause>(i);
          break;
        }
    }
  }

  CommandLimits limits_{};
  real max_command_ = 0;
  real max_step_ = 0;
  real ramp_step_ = 0;
  SafetyState state_ = SafetyState::boot;
  std::uint32_t latched_ = 0;
  std::uint32_t active_ = 0;
  TripCause first_cause_ = TripCause::none;
  volatile SafetyCommand pending_ = SafetyCommand::none;
  volatile std::uint8_t pending_sequence_ = 0;
  std::uint8_t taken_sequence_ = 0;
  CommandResult last_result_ = CommandResult::none;
  real last_command_ = 0;
  real anti_windup_command_ = 0;  // what the controller's state follows (anti_windup_command())

  std::uint32_t tracking_error_ticks_ = 0;
  std::uint32_t command_deviation_ticks_ = 0;
  RateLimitOscillation rate_limit_oscillation_;
  real previous_desired_ = 0;
  bool have_previous_desired_ = false;
  real velocity_per_window_change_ = 0;  // tick rate / window ticks: 1/(window in seconds)
  real displacement_window_[kMaxVelocityWindowTicks]{};
  int velocity_head_ = 0;
  int velocity_samples_ = 0;
  SensorMonitor displacement_monitor_;
  SensorMonitor force_monitor_;
};

}  // namespace rths
