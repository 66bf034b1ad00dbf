#pragma once
#include <cstdint>

#include "bsp/specimen/emulated_rig.hpp"
#include "firmware/tick/control_tick.hpp"
#include "tests/safety/fault_board.hpp"
#include "tests/safety/safety_invariants.hpp"
// Fault-injection scenarios on the full tick (ADC, filter, substructure, controller, safety,
// DAC) driving the emulated rig in lockstep. Each scenario runs the RTHS test into its strong
// motion, injects one fault, and measures what the safety concept promises:
//   detection latency (ticks from the fault's onset to the trip), the reaction reached (held
//   command, ramp to the safe position, SC6000 program interlock / hydraulics-off request),
//   the latch holding while the fault persists, a reset refused while it persists and accepted
//   once it has cleared, and a bumpless restart (arm, start) afterwards; the invariants
//   (safety_invariants.hpp) are checked on every tick throughout.
// Plain functions and fixed storage only, so that the target image can compile this header
// with its own main (see docs/safety-concept.md, "Running the scenarios on the target").
namespace rths::safety_test {

enum class Injection : unsigned char {
  emergency_stop,
  hydraulic_pressure,
  sc6000_limit,
  sc6000_interlock,
  host_request,
  tick_overrun,
  missed_ticks,
  displacement_offset,      // the LVDT reads 1.0 in beyond the soft stroke limit's margin
  force_offset,             // the load cell reads beyond the soft force limit
  displacement_fast_drift,  // the reading moves at 2.5x the velocity limit
  displacement_slow_drift,  // the reading creeps away from the desired displacement (tracking)
  displacement_rail,        // LVDT converter at its end code
  force_rail,
  displacement_frozen,      // LVDT converter repeats one value
  force_frozen,
  displacement_noise,       // LVDT noise at 2x the configured limit
  force_noise,
  ground_motion_spike,      // a corrupt ground-motion sample: the substructure's state explodes
  ground_motion_overflow,   // a sample that overflows the substructure's arithmetic (Inf, NaN)
  none,                     // no fault: the limit itself is set below the test's demand
};

struct FaultScenario {
  const char* name;
  Injection injection;
  TripCause expected;          // the cause that must latch
  std::uint32_t detect_within;  // stated bound: ticks from onset to trip (0 = the same tick)
  bool clears;                  // the cause goes away when the fault is removed
  std::uint32_t reset_probe_after = 32;  // ticks after the trip: a reset then must be refused
};

// Everything one RTHS test needs (host: from read_test_file; target: baked into the image).
struct ScenarioSetup {
  RigConfiguration rig;
  EmulatedRigConfiguration emulated;
  StructureConfiguration structure;
  CoefficientImage coefficients;
  double* ground_acceleration;  // on the tick grid; a scenario may change one sample, restored after
  std::uint32_t ground_samples;
};

struct ScenarioTiming {
  std::uint32_t warmup_ticks = 2048;     // into the record's strong motion
  std::uint32_t detect_timeout = 1024;   // give up after this many ticks without a trip
  std::uint32_t latched_ticks = 64;      // fault kept on after the trip (reset probed meanwhile)
  std::uint32_t settle_ticks = 512;      // after removing the fault, before the reset
  std::uint32_t resume_ticks = 256;      // after arm and start
};

struct ScenarioResult {
  Status status = Status::ok;
  bool detected = false;
  std::uint32_t onset_tick = 0;       // the first tick on which the fault's condition held
  std::uint32_t detection_tick = 0;
  std::uint32_t latency = 0;          // detection_tick - onset_tick
  TripCause first_cause = TripCause::none;
  bool expected_latched = false;
  SafetyState state_at_detection = SafetyState::boot;
  LimitAction reaction = LimitAction::indicate;
  bool program_hold_at_detection = false;
  bool hydraulics_off_at_detection = false;
  // Reaction reached: held command (hold / interlock / hydraulics_off: the command of the
  // detection tick equals the one before and stays), or the safe position (ramp).
  bool safe_state_reached = false;
  std::uint32_t safe_state_after = 0;  // ticks from detection
  std::uint32_t safe_state_bound = 0;  // what the concept states for this reaction
  bool latch_held = false;             // tripped on every tick until the accepted reset
  CommandResult reset_while_active = CommandResult::none;
  CommandResult reset_after_clear = CommandResult::none;
  std::uint32_t active_at_reset = 0;   // cause_bit() mask present when the reset was tried
  std::uint32_t latched_at_reset = 0;
  SafetyState state_after_reset = SafetyState::boot;
  CommandResult arm_result = CommandResult::none;
  CommandResult start_result = CommandResult::none;
  SafetyState state_after_resume = SafetyState::boot;
  double peak_true_displacement = 0.0;
  double peak_true_force = 0.0;
  InvariantChecker invariants;
  // The DAC on a fault path: ticks outside "running" whose counts are not the supervisor's
  // command rounded (must be none: a noise-shaped DAC carries nothing into a fault), and
  // running ticks whose counts differ from that rounding (the shaping at work, when on).
  std::uint32_t fault_ticks_off_the_command = 0;
  std::uint32_t running_ticks_shaped = 0;
};

inline double absolute(double x) { return x < 0 ? -x : x; }

// The ticks the supervisor needs to ramp from `command` to the safe position.
inline std::uint32_t ramp_ticks(double command, const CommandLimits& limits) {
  const double step = limits.safe_ramp_step > 0 ? limits.safe_ramp_step : limits.max_command_step;
  const double distance = absolute(command - limits.safe_position);
  std::uint32_t ticks = 0;
  while (double(ticks) * step < distance) ++ticks;
  return ticks;
}

// Switches the scenario's fault on (active) or off for the coming tick.
inline void set_fault(const FaultScenario& scenario, bool active, std::uint32_t ticks_active, EmulatedRig& rig,
                      FaultBoard& board, const CommandLimits& limits, std::uint32_t tick_rate_hz) {
  InterlockInputs& lines = rig.interlock_inputs;
  switch (scenario.injection) {
    case Injection::emergency_stop: lines.emergency_stop = active; break;
    case Injection::hydraulic_pressure: lines.hydraulic_pressure_low = active; break;
    case Injection::sc6000_limit: lines.sc6000_limit = active; break;
    case Injection::sc6000_interlock: lines.sc6000_interlock = active; break;
    case Injection::host_request: lines.host_interlock_request = active; break;
    case Injection::tick_overrun: lines.tick_overrun = active; break;
    case Injection::missed_ticks:
      lines.missed_ticks = active ? std::uint16_t(limits.max_missed_ticks + 2) : std::uint16_t(0);
      break;
    case Injection::displacement_offset:
      board.displacement_fault.offset = active ? limits.max_displacement + 0.1 : 0.0;
      break;
    case Injection::force_offset: board.force_fault.offset = active ? limits.max_force * 1.05 : 0.0; break;
    case Injection::displacement_fast_drift: {
      // 2.5x the velocity limit for 8 ticks, then the reading stays offset (and then returns
      // slowly, so that removing the fault does not itself trip the velocity check).
      const double per_tick = 2.5 * limits.max_velocity / double(tick_rate_hz);
      if (active) {
        board.displacement_fault.drift_per_tick = ticks_active < 8 ? per_tick : 0.0;
      } else {
        const double back = 0.1 * per_tick;
        double& offset = board.displacement_fault.offset;
        board.displacement_fault.drift_per_tick = 0.0;
        offset = offset > back ? offset - back : 0.0;
      }
      break;
    }
    case Injection::displacement_slow_drift: {
      // 0.5 in/s, far below the velocity limit, until the error is 2x the tracking limit.
      const double per_tick = 0.5 / double(tick_rate_hz);
      double& offset = board.displacement_fault.offset;
      if (active) {
        board.displacement_fault.drift_per_tick = offset < 2.0 * limits.max_tracking_error ? per_tick : 0.0;
      } else {
        board.displacement_fault.drift_per_tick = 0.0;
        offset = offset > per_tick ? offset - per_tick : 0.0;
      }
      break;
    }
    case Injection::displacement_rail: board.displacement_fault.railed = active; break;
    case Injection::force_rail: board.force_fault.railed = active; break;
    case Injection::displacement_frozen: board.displacement_fault.frozen = active; break;
    case Injection::force_frozen: board.force_fault.frozen = active; break;
    case Injection::displacement_noise:
      board.displacement_fault.noise_rms = active ? 2.0 * limits.max_displacement_noise : 0.0;
      break;
    case Injection::force_noise: board.force_fault.noise_rms = active ? 2.0 * limits.max_force_noise : 0.0; break;
    case Injection::ground_motion_spike:
    case Injection::ground_motion_overflow:
    case Injection::none:
      break;
  }
}

// Whether the fault's condition holds on the tick just recorded, judged from the record and
// the injected fault (not from the supervisor), for the onset of the latency measurement.
inline bool condition_holds(const FaultScenario& scenario, const FaultBoard& board, const CommandLimits& limits,
                            bool fault_active) {
  switch (scenario.injection) {
    case Injection::displacement_slow_drift:
      // The LVDT reads wrong by more than the tracking limit. Judged from the injected offset,
      // not from the measured tracking error: a feedback controller follows the drift, so the
      // measured error stays small while the actuator walks away by the offset.
      return fault_active && absolute(board.displacement_fault.offset) > limits.max_tracking_error;
    default:
      return fault_active;
  }
}

// Runs one scenario on `tick` (configured here) with the rig behind `board`.
template <class Tick>
ScenarioResult run_fault_scenario(const ScenarioSetup& setup, const FaultScenario& scenario, Tick& tick,
                                  EmulatedRig& rig, FaultBoard& board, const ScenarioTiming& timing = {}) {
  ScenarioResult result;
  const CommandLimits& limits = setup.rig.limits;
  result.status = rig.configure(setup.emulated);
  if (result.status != Status::ok) return result;
  board.clear_faults();
  result.status = tick.configure(setup.rig, setup.structure, setup.coefficients);
  if (result.status != Status::ok) return result;

  const std::uint32_t inject_tick = timing.warmup_ticks;
  double* const spike_sample = setup.ground_acceleration + inject_tick;
  const double original_sample = *spike_sample;
  if (scenario.injection == Injection::ground_motion_spike) *spike_sample = 1e9;
  if (scenario.injection == Injection::ground_motion_overflow) *spike_sample = 1.7e308;
  result.status = tick.ground_motion().load(setup.ground_acceleration, setup.ground_samples);
  *spike_sample = original_sample;
  if (result.status != Status::ok) return result;

  DacChannelScaling dac;
  dac.configure(setup.rig.command_output, setup.rig.dac_bits);
  const std::int32_t max_counts = dac.to_counts(real(limits.max_command));
  result.invariants.configure(limits.max_command, limits.max_command_step,
                              max_counts < 0 ? -max_counts : max_counts);

  SafetyCommand queued = SafetyCommand::none;
  const auto step = [&](SafetyCommand command) {
    queued = command;
    if (command != SafetyCommand::none) tick.request_safety(command);
    tick.run_once();
    rig.advance();
    result.invariants.observe(board.last_record, queued == SafetyCommand::reset,
                              tick.safety().last_command_result());
    const TickRecord& written = board.last_record;
    if (written.dac_counts != dac.to_counts(written.command)) {
      if (written.safety_state == SafetyState::running)
        ++result.running_ticks_shaped;
      else
        ++result.fault_ticks_off_the_command;
    }
    const double x = absolute(rig.displacement());
    const double f = absolute(rig.force());
    if (x > result.peak_true_displacement) result.peak_true_displacement = x;
    if (f > result.peak_true_force) result.peak_true_force = f;
  };

  for (std::uint32_t k = 0; k < inject_tick; ++k) step(SafetyCommand::none);

  // Fault on until the trip (or the timeout).
  bool onset_seen = false;
  std::uint32_t active_ticks = 0;
  for (std::uint32_t k = 0; k < timing.detect_timeout && !result.detected; ++k) {
    set_fault(scenario, true, active_ticks++, rig, board, limits, setup.rig.tick_rate_hz);
    const real command_before = tick.safety().last_command();
    step(SafetyCommand::none);
    const bool spike = scenario.injection == Injection::ground_motion_spike ||
                       scenario.injection == Injection::ground_motion_overflow;
    if (!onset_seen && (spike ? board.last_record.tick >= inject_tick : condition_holds(scenario, board, limits, true))) {
      onset_seen = true;
      result.onset_tick = board.last_record.tick;
    }
    const SafetySupervisor& safety = tick.safety();
    const bool indicated = limits.action[static_cast<int>(scenario.expected)] == LimitAction::indicate;
    if (indicated ? safety.latched(scenario.expected) : safety.state() == SafetyState::tripped) {
      result.detected = true;
      result.detection_tick = board.last_record.tick;
      result.latency = onset_seen ? result.detection_tick - result.onset_tick : 0;
      result.first_cause = safety.cause();
      result.expected_latched = safety.latched(scenario.expected);
      result.state_at_detection = safety.state();
      result.reaction = safety.reaction();
      result.program_hold_at_detection = board.last_outputs.program_hold;
      result.hydraulics_off_at_detection = board.last_outputs.hydraulics_off;
      if (result.reaction == LimitAction::ramp_to_safe) {
        result.safe_state_bound = ramp_ticks(double(command_before), limits);
      } else {
        result.safe_state_bound = 0;
      }
    }
  }
  if (!result.detected) return result;

  // Safe state: hold-type reactions keep the command of the tick before the trip; a ramp
  // reaches the safe position.
  const bool tripping = result.state_at_detection == SafetyState::tripped;
  const double held_command = double(board.previous_record.command);
  bool reached = false;
  const auto check_safe_state = [&](std::uint32_t ticks_since_detection) {
    if (!tripping || reached) return;
    const double command = double(board.last_record.command);
    const bool at_safe_state = tick.safety().reaction() == LimitAction::ramp_to_safe
                                   ? command == limits.safe_position
                                   : command == held_command;
    if (at_safe_state) {
      reached = true;
      result.safe_state_reached = true;
      result.safe_state_after = ticks_since_detection;
    }
  };
  check_safe_state(0);

  // Fault kept on: the latch holds, and a reset halfway must be refused.
  bool latch_held = !tripping || tick.safety().state() == SafetyState::tripped;
  for (std::uint32_t k = 1; k <= timing.latched_ticks; ++k) {
    set_fault(scenario, true, active_ticks++, rig, board, limits, setup.rig.tick_rate_hz);
    const bool reset_now = k == scenario.reset_probe_after;
    step(reset_now ? SafetyCommand::reset : SafetyCommand::none);
    if (reset_now) result.reset_while_active = tick.safety().last_command_result();
    if (tripping && tick.safety().state() != SafetyState::tripped) latch_held = false;
    check_safe_state(k);
  }

  // Fault removed: still latched until the reset.
  for (std::uint32_t k = 1; k <= timing.settle_ticks; ++k) {
    set_fault(scenario, false, 0, rig, board, limits, setup.rig.tick_rate_hz);
    step(SafetyCommand::none);
    if (tripping && tick.safety().state() != SafetyState::tripped) latch_held = false;
    check_safe_state(timing.latched_ticks + k);
  }
  result.latch_held = latch_held;
  set_fault(scenario, false, 0, rig, board, limits, setup.rig.tick_rate_hz);
  step(SafetyCommand::reset);
  result.reset_after_clear = tick.safety().last_command_result();
  result.active_at_reset = tick.safety().active_causes();
  result.latched_at_reset = tick.safety().latched_causes();
  result.state_after_reset = tick.safety().state();
  if (result.state_after_reset != SafetyState::safe) return result;

  // Back to the test: arm, start, and run on (the transfer must be bumpless).
  step(SafetyCommand::arm);
  result.arm_result = tick.safety().last_command_result();
  step(SafetyCommand::start);
  result.start_result = tick.safety().last_command_result();
  for (std::uint32_t k = 0; k < timing.resume_ticks; ++k) step(SafetyCommand::none);
  result.state_after_resume = tick.safety().state();
  return result;
}

// The scenarios for every input and every limit, with the bounds docs/safety-concept.md states
// for the thesis rig's settings (examples/rigs/thesis-rig.json).
inline constexpr FaultScenario kFaultScenarios[] = {
    {"emergency stop", Injection::emergency_stop, TripCause::emergency_stop, 0, true},
    {"hydraulic pressure low", Injection::hydraulic_pressure, TripCause::hydraulic_pressure, 0, true},
    {"SC6000 limit", Injection::sc6000_limit, TripCause::sc6000_limit, 0, true},
    {"SC6000 interlock", Injection::sc6000_interlock, TripCause::sc6000_interlock, 0, true},
    {"host program-interlock request", Injection::host_request, TripCause::host_request, 0, true},
    {"tick overrun", Injection::tick_overrun, TripCause::tick_overrun, 0, true},
    {"missed ticks", Injection::missed_ticks, TripCause::missed_ticks, 0, true},
    {"stroke soft limit", Injection::displacement_offset, TripCause::stroke_limit, 0, true},
    {"force soft limit", Injection::force_offset, TripCause::force_limit, 0, true},
    // A velocity is over when the motion stops: the reset is probed while it lasts.
    {"velocity limit", Injection::displacement_fast_drift, TripCause::velocity_limit, 8, true, 2},  // the window: 8 ticks
    {"tracking error", Injection::displacement_slow_drift, TripCause::tracking_error, 32 + 8, true},
    {"LVDT at the ADC rail", Injection::displacement_rail, TripCause::displacement_sensor_range, 0, true},
    {"load cell at the ADC rail", Injection::force_rail, TripCause::force_sensor_range, 0, true},
    // 16 unchanged ticks (a converter with the rig's noise of 6.6 and 12 counts RMS repeats a
    // code that long with a probability below 1e-19), counted once the command has travelled
    // 0.002 in meanwhile: the bound allows 16 ticks more for that at this test's motion.
    {"LVDT stuck", Injection::displacement_frozen, TripCause::displacement_sensor_stuck, 16 + 16, true},
    {"load cell stuck", Injection::force_frozen, TripCause::force_sensor_stuck, 16 + 16, true},
    {"LVDT noise", Injection::displacement_noise, TripCause::displacement_sensor_noise, 64, true},
    {"load cell noise", Injection::force_noise, TripCause::force_sensor_noise, 64, true},
    {"substructure divergence", Injection::ground_motion_spike, TripCause::divergence, 0, false},
    {"non-finite substructure state", Injection::ground_motion_overflow, TripCause::non_finite, 0, false},
};

inline constexpr int kFaultScenarioCount = int(sizeof(kFaultScenarios) / sizeof(kFaultScenarios[0]));

}  // namespace rths::safety_test
