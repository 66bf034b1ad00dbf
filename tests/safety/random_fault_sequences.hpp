#pragma once
#include <cstdint>

#include "bsp/specimen/seeded_noise.hpp"
#include "firmware/safety/safety_supervisor.hpp"
#include "tests/safety/fault_board.hpp"
#include "tests/safety/fault_scenarios.hpp"
#include "tests/safety/safety_invariants.hpp"
// Property-based checks: seeded random fault sequences, many short cases, the invariants
// (safety_invariants.hpp) checked on every tick. Two levels:
//   - the supervisor alone, fed arbitrary inputs (any interlock pattern, any measurement, any
//     requested command including NaN, +-Inf and huge values, any command sequence);
//   - the full tick on the emulated rig, with random interlock lines, converter faults and
//     operator commands.
// The generator is SeededNoise's xorshift64*, so a case is the same on the host and the target.
namespace rths::safety_test {

class CaseRandom {
 public:
  explicit CaseRandom(std::uint64_t seed) : noise_(seed) {}
  double uniform() { return noise_.uniform(); }
  bool chance(double p) { return noise_.uniform() < p; }
  double between(double low, double high) { return low + (high - low) * noise_.uniform(); }
  int below(int n) { return int(noise_.uniform() * n); }

 private:
  SeededNoise noise_;
};

inline SafetyCommand random_command(CaseRandom& random, double probability) {
  if (!random.chance(probability)) return SafetyCommand::none;
  return static_cast<SafetyCommand>(1 + random.below(4));
}

// The command an operator sends to get the test going again from `state`.
inline SafetyCommand operator_command(SafetyState state) {
  switch (state) {
    case SafetyState::tripped: return SafetyCommand::reset;
    case SafetyState::safe: return SafetyCommand::arm;
    case SafetyState::armed:
    case SafetyState::hold: return SafetyCommand::start;
    default: return SafetyCommand::none;
  }
}

struct RandomCaseResult {
  InvariantChecker invariants;
  std::uint32_t trips = 0;
  std::uint32_t resets_accepted = 0;
  std::uint32_t resets_refused = 0;
  std::uint32_t accepted_resets_with_latched_cause_present = 0;
  std::uint32_t ticks_running = 0;

  // Counts one tick's outcome: the reset's answer (an accepted reset must not have cleared a
  // cause that is present this tick), a new trip, a running tick.
  void tally(SafetyCommand command, SafetyState before, std::uint32_t latched_before, const SafetySupervisor& safety) {
    if (command == SafetyCommand::reset) {
      if (safety.last_command_result() == CommandResult::accepted) {
        ++resets_accepted;
        if ((latched_before & safety.active_causes()) != 0) ++accepted_resets_with_latched_cause_present;
      } else {
        ++resets_refused;
      }
    }
    if (before != SafetyState::tripped && safety.state() == SafetyState::tripped) ++trips;
    if (safety.state() == SafetyState::running) ++ticks_running;
  }
};

// The supervisor alone. `limits` must pass SafetySupervisor::check.
inline RandomCaseResult run_random_supervisor_case(std::uint64_t seed, const CommandLimits& limits,
                                                   std::uint32_t ticks) {
  CaseRandom random(seed);
  RandomCaseResult result;
  SafetySupervisor supervisor;
  supervisor.configure(limits, kThesisTickRateHz);  // the thesis rig's limits
  result.invariants.configure(limits.max_command, limits.max_command_step, 0x7fffffff);
  SafetyInputs in{};
  // Each case has its own fault rate, from none to frequent, so that some cases run long
  // stretches and others are a storm of faults.
  const double fault_rate = random.between(0.0, 0.02);
  double level = 0.0;  // a slowly wandering "true" displacement
  for (std::uint32_t k = 0; k < ticks; ++k) {
    // Interlock lines flip with a small probability each, so faults persist for a while.
    InterlockInputs& lines = in.interlocks;
    if (random.chance(fault_rate)) lines.emergency_stop = !lines.emergency_stop;
    if (random.chance(fault_rate)) lines.hydraulic_pressure_low = !lines.hydraulic_pressure_low;
    if (random.chance(fault_rate)) lines.sc6000_limit = !lines.sc6000_limit;
    if (random.chance(fault_rate)) lines.sc6000_interlock = !lines.sc6000_interlock;
    if (random.chance(fault_rate)) lines.host_interlock_request = !lines.host_interlock_request;
    lines.tick_overrun = random.chance(fault_rate * 0.5);
    lines.missed_ticks = random.chance(fault_rate * 0.5) ? std::uint16_t(random.below(5)) : std::uint16_t(0);
    if (random.chance(0.05)) lines = InterlockInputs{};

    level += random.between(-0.002, 0.002);
    if (random.chance(fault_rate * 0.2)) level = random.between(-3.0, 3.0);
    if (level > 1.0 && random.chance(0.05)) level = 0.0;
    if (level < -1.0 && random.chance(0.05)) level = 0.0;
    in.measured_displacement = real(level + random.between(-1e-3, 1e-3));
    in.measured_force = real(random.chance(fault_rate) ? random.between(-5e3, 5e3) : level * 500.0);
    in.adc.displacement_counts =
        random.chance(fault_rate) ? 131071 : std::int32_t(double(in.measured_displacement) * 65536.0);
    in.adc.force_counts = random.chance(fault_rate) ? -131072 : std::int32_t(random.between(-5e4, 5e4));
    in.desired_displacement = real(level + random.between(-0.05, 0.05));
    double requested = level + random.between(-0.01, 0.01);
    if (random.chance(fault_rate)) {
      switch (random.below(5)) {
        case 0: requested = random.between(-100.0, 100.0); break;
        case 1: requested = __builtin_nan(""); break;
        case 2: requested = (random.chance(0.5) ? 1.0 : -1.0) * __builtin_inf(); break;
        case 3: requested = 1e300; break;
        default: in.desired_displacement = real(__builtin_nan("")); break;
      }
    }
    in.requested_command = real(requested);

    SafetyCommand command = random_command(random, 0.02);
    if (command == SafetyCommand::none && random.chance(0.1)) command = operator_command(supervisor.state());
    if (command != SafetyCommand::none) supervisor.request(command);
    const SafetyState before = supervisor.state();
    const std::uint32_t latched_before = supervisor.latched_causes();
    bool altered = false;
    const real written = supervisor.supervise(in, altered);
    result.tally(command, before, latched_before, supervisor);
    TickRecord record{};
    record.tick = k;
    record.command = written;
    record.dac_counts = 0;
    record.safety_state = supervisor.state();
    result.invariants.observe(record, command == SafetyCommand::reset, supervisor.last_command_result());
  }
  return result;
}

// The full tick on the emulated rig: `tick` and `rig` configured by the caller's setup each
// case (rig.reset(), tick.configure()); the ground motion already loaded.
template <class Tick>
RandomCaseResult run_random_tick_case(std::uint64_t seed, const ScenarioSetup& setup, Tick& tick, EmulatedRig& rig,
                                      FaultBoard& board, std::uint32_t ticks) {
  CaseRandom random(seed);
  RandomCaseResult result;
  rig.reset();
  board.clear_faults();
  RigConfiguration rig_configuration = setup.rig;
  rig_configuration.limits.start_on_configure = random.chance(0.5);
  if (tick.configure(rig_configuration, setup.structure, setup.coefficients) != Status::ok) return result;
  const CommandLimits& limits = rig_configuration.limits;
  DacChannelScaling dac;
  dac.configure(setup.rig.command_output, setup.rig.dac_bits);
  const std::int32_t max_counts = dac.to_counts(real(limits.max_command));
  // The DAC still holds the previous case's last command (configure keeps it on purpose).
  result.invariants.configure(limits.max_command, limits.max_command_step, max_counts,
                              double(tick.safety().last_command()));
  const double fault_rate = random.between(0.0, 0.01);
  for (std::uint32_t k = 0; k < ticks; ++k) {
    InterlockInputs& lines = rig.interlock_inputs;
    if (random.chance(fault_rate)) lines.emergency_stop = !lines.emergency_stop;
    if (random.chance(fault_rate)) lines.hydraulic_pressure_low = !lines.hydraulic_pressure_low;
    if (random.chance(fault_rate)) lines.sc6000_limit = !lines.sc6000_limit;
    if (random.chance(fault_rate)) lines.sc6000_interlock = !lines.sc6000_interlock;
    if (random.chance(fault_rate)) lines.host_interlock_request = !lines.host_interlock_request;
    lines.tick_overrun = random.chance(fault_rate * 0.5);
    lines.missed_ticks = random.chance(fault_rate * 0.5) ? std::uint16_t(1 + random.below(3)) : std::uint16_t(0);
    if (random.chance(0.05)) lines = InterlockInputs{};
    if (random.chance(fault_rate)) board.displacement_fault.offset = random.between(-3.0, 3.0);
    if (random.chance(fault_rate)) board.force_fault.offset = random.between(-3e3, 3e3);
    if (random.chance(fault_rate)) board.displacement_fault.drift_per_tick = random.between(-0.05, 0.05);
    if (random.chance(fault_rate)) board.displacement_fault.frozen = !board.displacement_fault.frozen;
    if (random.chance(fault_rate)) board.force_fault.frozen = !board.force_fault.frozen;
    if (random.chance(fault_rate)) board.displacement_fault.railed = !board.displacement_fault.railed;
    if (random.chance(fault_rate)) board.force_fault.railed = !board.force_fault.railed;
    if (random.chance(fault_rate)) board.displacement_fault.noise_rms = random.chance(0.5) ? random.between(0.0, 0.1) : 0.0;
    if (random.chance(0.02)) board.clear_faults();

    // Commands are sent the way an operator would, mostly in the order that gets the test
    // going again, sometimes at random.
    SafetyCommand command = random_command(random, 0.01);
    if (command == SafetyCommand::none && random.chance(0.1)) command = operator_command(tick.safety().state());
    if (command != SafetyCommand::none) tick.request_safety(command);
    const SafetyState before = tick.safety().state();
    const std::uint32_t latched_before = tick.safety().latched_causes();
    tick.run_once();
    rig.advance();
    const SafetySupervisor& safety = tick.safety();
    result.tally(command, before, latched_before, safety);
    result.invariants.observe(board.last_record, command == SafetyCommand::reset, safety.last_command_result());
  }
  return result;
}

}  // namespace rths::safety_test
