#include "bsp/host-emu/lockstep_emulation.hpp"

#include <time.h>

#include <memory>

#include "bsp/host-emu/realtime_pacer.hpp"

namespace rths {
namespace {

constexpr std::uint64_t kNanosecondsPerSecond = 1000000000;

// When each tick starts and ends, for the board's tick watchdog. Lockstep: virtual nanoseconds,
// tick k due at floor(k * 1e9 / rate) (shifted by any injected timer stall), a tick's work
// taking no time unless a long tick is injected: without injected faults the watchdog's inputs
// stay zero and the run is what it always was. Paced: CLOCK_MONOTONIC, and the injected faults
// are real sleeps, so the watchdog measures them as it measures any slow tick or late wake-up.
class TickClock {
 public:
  TickClock(const TimingFaults& faults, RealtimePacer* pacer, std::uint32_t tick_rate_hz)
      : faults_(faults), pacer_(pacer), tick_rate_hz_(tick_rate_hz) {}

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

  TimingFaults faults_;
  RealtimePacer* pacer_;
  std::uint32_t tick_rate_hz_;
  std::uint64_t stall_periods_ = 0;
  std::uint64_t start_ = 0;
  std::uint64_t end_ = 0;
};

template <class Arithmetic>
EmulationResult run_with(const EmulationInputs& inputs) {
  EmulationResult result;
  EmulatedRig rig;
  result.status = rig.configure(inputs.emulated_rig);
  if (result.status != Status::ok) return result;
  HostBoard board(rig);
  // The tick holds its ground-motion buffer (fixed storage, 512 KiB): heap-allocated once here
  // on the host so that runs can be made side by side; on the target it is a static object.
  auto tick = std::make_unique<ControlTick<HostBoard, Arithmetic>>(board);
  result.status = tick->configure(inputs.rig, inputs.structure, inputs.coefficients);
  if (result.status != Status::ok) return result;
  result.status = tick->ground_motion().load(inputs.ground_acceleration, inputs.ground_samples);
  if (result.status != Status::ok) return result;
  if (inputs.keep_history) {
    board.history.reserve(inputs.ticks);
    board.true_displacement.reserve(inputs.ticks);
  }
  std::uint32_t trip_tick = 0;
  bool tripped = false;
  std::uint32_t k = 0;
  const std::uint32_t tick_rate_hz = inputs.pacer != nullptr ? inputs.pacer->tick_rate_hz() : kTickRateHz;
  board.watchdog.configure(kNanosecondsPerSecond, tick_rate_hz);
  TickClock clock(inputs.timing_faults, inputs.pacer, tick_rate_hz);
  if (inputs.pacer != nullptr) inputs.pacer->begin_schedule();
  for (; k < inputs.ticks; ++k) {
    board.watchdog.tick_started(clock.start(k));
    tick->run_once();
    rig.advance();
    board.watchdog.tick_finished(clock.finish(k));
    if (inputs.abort_displacement > 0 && board.summary.peak_desired_displacement > inputs.abort_displacement) {
      result.aborted = true;
      ++k;
      break;
    }
    if (!tripped && tick->safety().state() == SafetyState::tripped) {
      tripped = true;
      trip_tick = k;
    }
    if (tripped && inputs.stop_ticks_after_trip > 0 && k - trip_tick >= inputs.stop_ticks_after_trip) {
      ++k;
      break;
    }
    if (inputs.progress != nullptr && (k & 1023u) == 0) inputs.progress(k, inputs.ticks, inputs.progress_context);
  }
  result.ticks_run = k;
  result.trip_cause = tick->safety().cause();
  result.latched_causes = tick->safety().latched_causes();
  result.watchdog_overruns = board.watchdog.overruns();
  result.watchdog_missed_ticks = board.watchdog.missed_total();
  result.summary = board.summary;
  result.history = std::move(board.history);
  result.true_displacement = std::move(board.true_displacement);
  return result;
}

}  // namespace

EmulationResult run_lockstep_emulation(const EmulationInputs& inputs) {
  if (inputs.controller_arithmetic == ControllerArithmetic::q31) return run_with<Q31Arithmetic>(inputs);
  return run_with<FloatingPointArithmetic>(inputs);
}

}  // namespace rths
