#pragma once
#include <cstdint>

#include "drivers/interlock/sc6000_interlock.hpp"
// The board's tick watchdog: from the time stamps of each tick's start and end on a clock the
// board trusts (a free-running hardware timer on the target, CLOCK_MONOTONIC on a paced host,
// the virtual clock of the lockstep emulation), it fills the supervisor's `tick_overrun` and
// `missed_ticks` inputs (drivers/interlock/sc6000_interlock.hpp):
//  - tick_overrun: the previous tick's work lasted longer than one period, so the timer fired
//    again while it was still running;
//  - missed_ticks: whole timer periods that passed between the previous tick's start and this
//    one's beyond the one expected (the timer stalled, or ticks were lost behind an overrun).
// Board-independent and clock-independent: the clock's rate and the tick rate are parameters
// (the tick rate is the rig's, not a constant of this class), and the arithmetic is integer.
// A period need not be a whole number of counts (25e6 / 1024 counts, 1e9 / 1024 ns): durations
// are compared as duration * tick_rate against clock_hz. Start-time jitter of less than half a
// period never counts as a missed tick.
namespace rths {

class TickWatchdog {
 public:
  // clock_hz: counts per second of the time stamps; tick_rate_hz: the timer's rate.
  void configure(std::uint64_t clock_hz, std::uint32_t tick_rate_hz) {
    clock_hz_ = clock_hz;
    tick_rate_hz_ = tick_rate_hz;
    started_ = false;
    finished_ = false;
    overrun_ = false;
    missed_ = 0;
    overruns_ = 0;
    missed_total_ = 0;
  }

  // At the start of a tick, before the tick reads its inputs. `now` in clock counts; a 32-bit
  // hardware counter's elapsed count is fine as long as a run is shorter than its wrap.
  void tick_started(std::uint64_t now) {
    overrun_ = false;
    missed_ = 0;
    if (started_) {
      const std::uint64_t since_previous = now - previous_start_;
      // Periods between the two starts, to the nearest whole one, less the expected one:
      // m missed when since >= (m + 1.5) periods. Counted up rather than divided (no 64-bit
      // division in the interrupt; the loop runs once per missed period, normally never).
      const std::uint64_t twice_since = 2 * since_previous * tick_rate_hz_;
      std::uint32_t missed = 0;
      while (missed < 0xFFFFu && twice_since >= (2 * std::uint64_t(missed) + 3) * clock_hz_) ++missed;
      missed_ = std::uint16_t(missed);
      // The previous tick's end: when it never finished before this start (a tick that calls
      // the next one's start re-entrantly), its duration is at least the time since its start.
      const std::uint64_t duration = finished_ ? previous_duration_ : since_previous;
      overrun_ = duration * tick_rate_hz_ > clock_hz_;
    }
    if (overrun_) ++overruns_;
    missed_total_ += missed_;
    previous_start_ = now;
    started_ = true;
    finished_ = false;
  }

  // At the end of the tick's work (everything the timer's period must hold).
  void tick_finished(std::uint64_t now) {
    previous_duration_ = now - previous_start_;
    finished_ = true;
  }

  // The supervisor's watchdog inputs for the tick that has just started.
  void fill(InterlockInputs& lines) const {
    lines.tick_overrun = overrun_;
    lines.missed_ticks = missed_;
  }

  bool overrun() const { return overrun_; }
  std::uint16_t missed_ticks() const { return missed_; }
  std::uint32_t overruns() const { return overruns_; }          // since configure()
  std::uint64_t missed_total() const { return missed_total_; }  // since configure()

 private:
  std::uint64_t clock_hz_ = 1;
  std::uint32_t tick_rate_hz_ = 1;
  bool started_ = false;
  bool finished_ = false;
  std::uint64_t previous_start_ = 0;
  std::uint64_t previous_duration_ = 0;
  bool overrun_ = false;
  std::uint16_t missed_ = 0;
  std::uint32_t overruns_ = 0;
  std::uint64_t missed_total_ = 0;
};

}  // namespace rths
