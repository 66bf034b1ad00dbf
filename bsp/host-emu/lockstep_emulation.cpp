#include "bsp/host-emu/lockstep_emulation.hpp"

#include <time.h>

#include <algorithm>
#include <memory>

#include "bsp/host-emu/realtime_pacer.hpp"

namespace rths {

// One virtual call per piece of a run, never per tick: the loop inside is the template's.
class LockstepEmulation::Engine {
 public:
  virtual ~Engine() = default;
  virtual Status configure(const EmulationInputs& inputs) = 0;
  virtual std::uint32_t run(std::uint32_t ticks) = 0;
  virtual bool finished() const = 0;
  virtual std::uint32_t ticks_run() const = 0;
  virtual void request_safety(SafetyCommand command) = 0;
  virtual InterlockInputs& interlock_inputs() = 0;
  virtual const InterlockInputs& interlock_inputs() const = 0;
  virtual const InterlockOutputs& interlock_outputs() const = 0;
  virtual const SafetySupervisor& safety() const = 0;
  virtual const AdaptiveTracking& adaptation() const = 0;
  virtual const std::vector<TickRecord>& history() const = 0;
  virtual const std::vector<double>& true_displacement() const = 0;
  virtual const std::vector<float>& storey_history() const = 0;
  virtual int storeys() const = 0;
  virtual EmulationResult take_result() = 0;
};

namespace {

// When each tick starts and ends, for the board's tick watchdog. Lockstep: virtual nanoseconds,
// tick k due at floor(k * 1e9 / rate) (shifted by any injected timer stall), a tick's work
// taking no time unless a long tick is injected: without injected faults the watchdog's inputs
// stay zero and the run is what it always was. Paced: CLOCK_MONOTONIC, and the injected faults
// are real sleeps, so the watchdog measures them as it measures any slow tick or late wake-up.
class TickClock {
 public:
  void configure(const TimingFaults& faults, RealtimePacer* pacer, std::uint32_t tick_rate_hz) {
    faults_ = faults;
    pacer_ = pacer;
    tick_rate_hz_ = tick_rate_hz;
    stall_periods_ = start_ = end_ = 0;
  }

  // Waits for tick k (paced) and returns its start.
  std::uint64_t start(std::uint32_t k) {
    if (k == faults_.stalled_tick) stall_periods_ += faults_.stall_periods;
    if (pacer_ != nullptr) {
      if (k == faults_.stalled_tick) sleep_ns(period_ns(faults_.stall_periods * 100));
      pacer_->wait_for_tick(k);
      start_ = std::uint64_t(RealtimePacer::now_ns());
    } else {
      const std::uint64_t due = std::uint64_t(RealtimePacer::schedule_offset_ns(k + stall_periods_, tick_rate_hz_));
      start_ = due > end_ ? due : end_;
    }
    return start_;
  }

  // The end of tick k's work (the tick and the rig's step).
  std::uint64_t finish(std::uint32_t k) {
    const std::uint64_t extra = k == faults_.long_tick ? period_ns(faults_.long_tick_percent) : 0;
    if (pacer_ != nullptr) {
      if (extra > 0) sleep_ns(extra);
      end_ = std::uint64_t(RealtimePacer::now_ns());
    } else {
      end_ = start_ + extra;
    }
    return end_;
  }

 private:
  std::uint64_t period_ns(std::uint64_t percent) const {
    return percent * kNanosecondsPerSecond / (100 * std::uint64_t(tick_rate_hz_));
  }
  static void sleep_ns(std::uint64_t ns) {
    const timespec pause{time_t(ns / kNanosecondsPerSecond), long(ns % kNanosecondsPerSecond)};
    nanosleep(&pause, nullptr);
  }

  TimingFaults faults_{};
  RealtimePacer* pacer_ = nullptr;
  std::uint32_t tick_rate_hz_ = 1;
  std::uint64_t stall_periods_ = 0;
  std::uint64_t start_ = 0;
  std::uint64_t end_ = 0;
};

template <class Arithmetic>
class EngineFor final : public LockstepEmulation::Engine {
 public:
  EngineFor() : board_(rig_) {}

  Status configure(const EmulationInputs& inputs) override {
    inputs_ = inputs;
    Status status = rig_.configure(inputs.emulated_rig);
    if (status != Status::ok) return status;
    // The board's ground-motion buffer (fixed storage, 512 KiB): heap-allocated once here on
    // the host so that runs can be made side by side; on the target it is static.
    if (!ground_motion_) ground_motion_ = std::make_unique<GroundMotionBuffer>();
    tick_ = std::make_unique<ControlTick<HostBoard, Arithmetic>>(board_, *ground_motion_);
    status = tick_->configure(inputs.rig, inputs.structure, inputs.coefficients);
    if (status != Status::ok) return status;
    status = tick_->ground_motion().load(inputs.ground_acceleration, inputs.ground_samples);
    if (status != Status::ok) return status;
    if (inputs.keep_history) {
      board_.history.reserve(inputs.ticks);
      board_.true_displacement.reserve(inputs.ticks);
    }
    storey_history_.clear();
    adaptation_ = AdaptationOutcome{};
    if (inputs.keep_storey_history) storey_history_.reserve(std::size_t(inputs.ticks) * std::size_t(inputs.structure.dofs));
    board_.watchdog.configure(kNanosecondsPerSecond, inputs.rig.tick_rate_hz);
    clock_.configure(inputs.timing_faults, inputs.pacer, inputs.rig.tick_rate_hz);
    finished_ = inputs.ticks == 0;
    return Status::ok;
  }

  std::uint32_t run(std::uint32_t ticks) override {
    if (inputs_.pacer != nullptr && !scheduled_) {
      inputs_.pacer->begin_schedule();
      scheduled_ = true;
    }
    std::uint32_t done = 0;
    while (!finished_ && done < ticks) {
      const std::uint32_t k = next_tick_;
      board_.watchdog.tick_started(clock_.start(k));  // waits for the tick when paced
      tick_->run_once();
      note_adaptation();
      if (inputs_.keep_storey_history)
        for (int dof = 0; dof < inputs_.structure.dofs; ++dof)
          storey_history_.push_back(float(tick_->substructure().displacement(dof)));
      rig_.advance();
      board_.watchdog.tick_finished(clock_.finish(k));
      ++next_tick_;
      ++done;
      if (next_tick_ >= inputs_.ticks) finished_ = true;
      // The time after a trip counts from the trip; an accepted reset (an operator's, on a
      // dashboard) ends that trip.
      const bool tripped = tick_->safety().state() == SafetyState::tripped;
      if (tripped && !tripped_) trip_tick_ = k;
      if (tripped && first_trip_tick_ < 0) first_trip_tick_ = k;
      tripped_ = tripped;
      if (tripped_ && inputs_.stop_ticks_after_trip > 0 && k - trip_tick_ >= inputs_.stop_ticks_after_trip) {
        finished_ = true;
        break;
      }
      // The divergence abort guards a running RTHS loop. After a trip the loop is open: the
      // command is held and the numerical substructure runs on against the held specimen's
      // force, which on the thesis structure (numerical stiffness 1 % of the specimen's) drifts
      // to ~100x the reference peak. Within the window kept after a trip that drift is what the
      // operator is to see, and the window itself bounds the run; aborting on it cut an E-stop
      // in strong motion short (0.44 s instead of 2 s, a dashboard E-stop at tick 4301).
      const bool trip_window_bounds_run = tripped_ && inputs_.stop_ticks_after_trip > 0;
      if (!trip_window_bounds_run && inputs_.abort_displacement > 0 &&
          board_.summary.peak_desired_displacement > inputs_.abort_displacement) {
        aborted_ = true;
        finished_ = true;
        break;
      }
      // A simulated plant that diverged: its sensors read as broken; stop as after a trip.
      if (plant_diverged_tick_ < 0 && !rig_.state_finite()) plant_diverged_tick_ = k;
      if (plant_diverged_tick_ >= 0 && k - plant_diverged_tick_ >= inputs_.stop_ticks_after_trip) {
        finished_ = true;
        break;
      }
      if (inputs_.progress != nullptr && (k & 1023u) == 0) inputs_.progress(k, inputs_.ticks, inputs_.progress_context);
    }
    return done;
  }

  bool finished() const override { return finished_; }
  std::uint32_t ticks_run() const override { return next_tick_; }
  void request_safety(SafetyCommand command) override { tick_->request_safety(command); }
  InterlockInputs& interlock_inputs() override { return rig_.interlock_inputs; }
  const InterlockInputs& interlock_inputs() const override { return rig_.interlock_inputs; }
  const InterlockOutputs& interlock_outputs() const override { return rig_.interlock_outputs; }
  const SafetySupervisor& safety() const override { return tick_->safety(); }
  const AdaptiveTracking& adaptation() const override { return tick_->adaptation(); }
  const std::vector<TickRecord>& history() const override { return board_.history; }
  const std::vector<double>& true_displacement() const override { return board_.true_displacement; }
  const std::vector<float>& storey_history() const override { return storey_history_; }
  int storeys() const override { return inputs_.structure.dofs; }

  EmulationResult take_result() override {
    EmulationResult result;
    result.ticks_run = next_tick_;
    result.aborted = aborted_;
    result.plant_diverged_tick = plant_diverged_tick_;
    result.first_trip_tick = first_trip_tick_;
    result.summary = board_.summary;
    result.history = std::move(board_.history);
    result.true_displacement = std::move(board_.true_displacement);
    result.trip_cause = tick_->safety().cause();
    result.latched_causes = tick_->safety().latched_causes();
    result.watchdog_overruns = board_.watchdog.overruns();
    result.watchdog_missed_ticks = board_.watchdog.missed_total();
    const AdaptiveTracking& stage = tick_->adaptation();
    adaptation_.enabled = stage.enabled();
    adaptation_.fallen_back = stage.fallen_back();
    adaptation_.amplitude = stage.amplitude();
    adaptation_.lead_ticks = stage.lead_ticks();
    adaptation_.bound_hits = stage.bound_hits();
    adaptation_.mode_weighted_hz = stage.mode_weighted() ? inputs_.structure.reference_mode_frequency_hz : 0.0;
    adaptation_.mode_band = stage.mode_band();
    adaptation_.mode_amplitude = stage.mode_amplitude();
    adaptation_.mode_lead_ticks = stage.mode_lead_ticks();
    result.adaptation = adaptation_;
    return result;
  }

 private:
  void note_adaptation() {
    const AdaptiveTracking& stage = tick_->adaptation();
    if (!stage.enabled()) return;
    adaptation_.min_amplitude = std::min(adaptation_.min_amplitude, double(stage.amplitude()));
    adaptation_.max_amplitude = std::max(adaptation_.max_amplitude, double(stage.amplitude()));
    adaptation_.min_lead_ticks = std::min(adaptation_.min_lead_ticks, double(stage.lead_ticks()));
    adaptation_.max_lead_ticks = std::max(adaptation_.max_lead_ticks, double(stage.lead_ticks()));
    adaptation_.min_mode_amplitude = std::min(adaptation_.min_mode_amplitude, double(stage.mode_amplitude()));
    adaptation_.max_mode_amplitude = std::max(adaptation_.max_mode_amplitude, double(stage.mode_amplitude()));
    adaptation_.min_mode_lead_ticks = std::min(adaptation_.min_mode_lead_ticks, double(stage.mode_lead_ticks()));
    adaptation_.max_mode_lead_ticks = std::max(adaptation_.max_mode_lead_ticks, double(stage.mode_lead_ticks()));
  }

  AdaptationOutcome adaptation_;
  EmulationInputs inputs_{};
  EmulatedRig rig_;
  HostBoard board_;
  std::unique_ptr<GroundMotionBuffer> ground_motion_;
  std::unique_ptr<ControlTick<HostBoard, Arithmetic>> tick_;
  std::vector<float> storey_history_;
  std::uint32_t next_tick_ = 0;
  std::uint32_t trip_tick_ = 0;
  bool tripped_ = false;
  bool aborted_ = false;
  std::int64_t plant_diverged_tick_ = -1;
  std::int64_t first_trip_tick_ = -1;
  bool finished_ = true;
  bool scheduled_ = false;
  TickClock clock_;
};

}  // namespace

LockstepEmulation::LockstepEmulation() = default;
LockstepEmulation::~LockstepEmulation() = default;

Status LockstepEmulation::configure(const EmulationInputs& inputs) {
  if (inputs.controller_arithmetic == ControllerArithmetic::q31) {
    engine_ = std::make_unique<EngineFor<Q31Arithmetic>>();
  } else {
    engine_ = std::make_unique<EngineFor<FloatingPointArithmetic>>();
  }
  status_ = engine_->configure(inputs);
  configured_ = status_ == Status::ok;
  return status_;
}

// Before a successful configure there is no tick: nothing runs and the run counts as finished.
std::uint32_t LockstepEmulation::run(std::uint32_t ticks) { return configured_ ? engine_->run(ticks) : 0; }
bool LockstepEmulation::finished() const { return !configured_ || engine_->finished(); }
std::uint32_t LockstepEmulation::ticks_run() const { return configured_ ? engine_->ticks_run() : 0; }
void LockstepEmulation::request_safety(SafetyCommand command) {
  if (configured_) engine_->request_safety(command);
}
InterlockInputs& LockstepEmulation::interlock_inputs() { return engine_->interlock_inputs(); }
const InterlockInputs& LockstepEmulation::interlock_inputs() const {
  return static_cast<const Engine&>(*engine_).interlock_inputs();
}
const InterlockOutputs& LockstepEmulation::interlock_outputs() const { return engine_->interlock_outputs(); }
const SafetySupervisor& LockstepEmulation::safety() const { return engine_->safety(); }
const AdaptiveTracking& LockstepEmulation::adaptation() const { return engine_->adaptation(); }
const std::vector<TickRecord>& LockstepEmulation::history() const { return engine_->history(); }
const std::vector<double>& LockstepEmulation::true_displacement() const { return engine_->true_displacement(); }
const std::vector<float>& LockstepEmulation::storey_history() const { return engine_->storey_history(); }
int LockstepEmulation::storeys() const { return configured_ ? engine_->storeys() : 0; }

EmulationResult LockstepEmulation::take_result() {
  if (!configured_) {
    EmulationResult refused;
    refused.status = status_;
    return refused;
  }
  return engine_->take_result();
}

EmulationResult run_lockstep_emulation(const EmulationInputs& inputs) {
  LockstepEmulation emulation;
  if (emulation.configure(inputs) != Status::ok) return emulation.take_result();
  emulation.run(inputs.ticks);
  return emulation.take_result();
}

}  // namespace rths
