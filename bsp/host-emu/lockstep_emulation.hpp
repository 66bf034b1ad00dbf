#pragma once
#include <cstdint>
#include <memory>
#include <vector>

#include "bsp/host-emu/host_board.hpp"
#include "firmware/tick/control_tick.hpp"
// One RTHS test on the host-emulation board, in lockstep virtual time: tick k samples the rig at
// t = k T, computes, writes the DAC; then the rig advances exactly one period T with that
// command held. Nothing depends on the wall clock, so a run is a pure function of its inputs:
// the same configuration gives the same history bit for bit, however fast the host is.
namespace rths {

class RealtimePacer;  // bsp/host-emu/realtime_pacer.hpp

// Test hook: timing faults for the board's tick watchdog to see. Lockstep: in virtual time (the
// run stays a pure function of its inputs); paced: real sleeps. None by default.
struct TimingFaults {
  static constexpr std::uint32_t kNone = 0xFFFFFFFFu;
  std::uint32_t long_tick = kNone;        // this tick's work lasts long_tick_percent % of a period
  std::uint32_t long_tick_percent = 0;
  std::uint32_t stalled_tick = kNone;     // the timer's event for this tick comes stall_periods late
  std::uint32_t stall_periods = 0;
};

struct EmulationInputs {
  RigConfiguration rig;
  EmulatedRigConfiguration emulated_rig;
  StructureConfiguration structure;
  CoefficientImage coefficients;
  // The filter's and controller's arithmetic: floating point (`rths::real`), or Q31 as the
  // fixed-point image runs it (bit for bit, docs/target.md).
  ControllerArithmetic controller_arithmetic = ControllerArithmetic::floating_point;
  const double* ground_acceleration;  // on the tick grid
  std::uint32_t ground_samples;
  std::uint32_t ticks;
  bool keep_history;
  // Also keep every storey's (DOF's) numerical displacement after each tick: a dashboard draws
  // the whole structure moving, while the tick records carry only the actuated DOFs.
  bool keep_storey_history = false;
  // Opt-in real-time pacing (null: as fast as the host goes). Waited on once before each tick;
  // it changes when ticks run, never what they compute. The caller start()s it and reads its
  // statistics afterwards.
  RealtimePacer* pacer = nullptr;
  // Stops the run early once |desired displacement| exceeds this (0: never). A diverging RTHS
  // need not be integrated to overflow; the safety supervisor on the rig would have stopped it.
  // Not applied inside the window after a trip (stop_ticks_after_trip > 0): that window ends
  // the run, and the open loop's drift in it is what the window is kept for.
  double abort_displacement = 0;
  // Stops the run this many ticks after the safety supervisor trips (0: run to the end), and
  // as many after the simulated plant diverged.
  std::uint32_t stop_ticks_after_trip = 0;
  // Called every 1024 ticks (progress bars); may be null.
  void (*progress)(std::uint32_t tick, std::uint32_t ticks, void* context) = nullptr;
  void* progress_context = nullptr;
  TimingFaults timing_faults;
};

// The adaptive tracking stage over the run (firmware/signal/adaptive_tracking.hpp): its last
// values, and the extremes it reached (a check that it stayed inside its bounds on every tick).
struct AdaptationOutcome {
  bool enabled = false;
  bool fallen_back = false;
  double amplitude = 1, lead_ticks = 0;
  double min_amplitude = 1, max_amplitude = 1, min_lead_ticks = 0, max_lead_ticks = 0;
  std::uint32_t bound_hits = 0;
  double mode_weighted_hz = 0;  // the fit's band-pass at the structure's first mode (0: plain fit)
  // The split stage (kFlagAdaptiveModeBand): the mode band's own pair, at the end and its ranges.
  bool mode_band = false;
  double mode_amplitude = 1, mode_lead_ticks = 0;
  double min_mode_amplitude = 1, max_mode_amplitude = 1, min_mode_lead_ticks = 0, max_mode_lead_ticks = 0;
};

struct EmulationResult {
  Status status = Status::ok;  // configuration refused -> nothing ran
  RunSummary summary;
  std::vector<TickRecord> history;
  std::vector<double> true_displacement;
  std::uint32_t ticks_run = 0;
  bool aborted = false;  // stopped by abort_displacement
  // The supervisor at the end: the cause that tripped it first (none: never tripped), every
  // latched cause (cause_bit mask), and what the tick watchdog counted.
  TripCause trip_cause = TripCause::none;
  std::int64_t first_trip_tick = -1;  // the tick after which the supervisor first stood tripped (-1: never)
  std::uint32_t latched_causes = 0;
  std::uint32_t watchdog_overruns = 0;
  std::uint64_t watchdog_missed_ticks = 0;
  // The first tick after which the simulated plant's state was not finite (-1: never). The run
  // stops a few ticks later: what follows is the supervisor reacting to the broken sensors.
  std::int64_t plant_diverged_tick = -1;
  AdaptationOutcome adaptation;
};

// The same run, steppable: configure once, then run() ticks in as many pieces as the caller
// likes (a dashboard paces them against the wall clock), with the operator's safety commands
// and the rig's interlock lines applied between pieces, at a tick boundary. Running it in one
// piece is exactly run_lockstep_emulation(), which is written that way.
class LockstepEmulation {
 public:
  LockstepEmulation();
  ~LockstepEmulation();
  LockstepEmulation(const LockstepEmulation&) = delete;
  LockstepEmulation& operator=(const LockstepEmulation&) = delete;

  // Checks and takes the configuration (rig, tick, ground motion). Not ok: nothing can run.
  // `inputs` (its ground-motion record) must outlive the run.
  Status configure(const EmulationInputs& inputs);
  // Runs up to `ticks` more ticks; fewer when the run ends (all ticks run, aborted, or the
  // configured time after a trip has passed). Returns the number run.
  std::uint32_t run(std::uint32_t ticks);
  bool finished() const;
  std::uint32_t ticks_run() const;

  // Operator / host commands to the safety supervisor: they act at the next tick.
  void request_safety(SafetyCommand command);
  // The emulated rig's interlock lines (E-stop chain, pressure, ...), sampled at the next tick.
  InterlockInputs& interlock_inputs();
  const InterlockInputs& interlock_inputs() const;
  const InterlockOutputs& interlock_outputs() const;
  const SafetySupervisor& safety() const;
  // The adaptive stage as it stands (its parameters after the last tick).
  const AdaptiveTracking& adaptation() const;
  // The records kept so far (keep_history), one per tick run.
  const std::vector<TickRecord>& history() const;
  const std::vector<double>& true_displacement() const;
  // With keep_storey_history: after tick k, x_j(k+1) of every DOF j at [k * dofs + j] (the
  // numerical substructure's state, as TickRecord::desired_displacement is for the actuated DOF).
  const std::vector<float>& storey_history() const;
  int storeys() const;

  // The result so far; moves the history out, so call it once, at the end.
  EmulationResult take_result();

  class Engine;  // the tick in the configured arithmetic (lockstep_emulation.cpp)

 private:
  std::unique_ptr<Engine> engine_;
  Status status_ = Status::ok;
  bool configured_ = false;
};

EmulationResult run_lockstep_emulation(const EmulationInputs& inputs);

}  // namespace rths
