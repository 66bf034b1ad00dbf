#pragma once
#include <cstdint>
#include <string>
// Opt-in real-time pacing of the host-emulation board, for a run against a real rig or on a
// PREEMPT_RT machine. The lockstep emulation computes exactly the same ticks with or without it
// (the pacer only decides WHEN a tick starts, never what it computes), so a paced run and an
// unpaced one give the same history bit for bit.
//
// What it does:
//  - start(): SCHED_FIFO at the configured priority for the calling thread, and
//    mlockall(MCL_CURRENT | MCL_FUTURE) so no page fault stalls a tick. If either is refused
//    (no CAP_SYS_NICE / RLIMIT_RTPRIO, RLIMIT_MEMLOCK too small), start() says which and why;
//    it succeeds anyway only if the settings allow degraded pacing.
//  - wait_for_tick(k): sleeps with clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME) until
//        t0 + floor(k * 1e9 / tick_rate_hz)   nanoseconds,
//    computed in integer arithmetic from k itself, never by adding a rounded period: at 1024 Hz
//    the period, 976562.5 ns, is not a whole number of nanoseconds, and the schedule alternates
//    976562 and 976563 ns steps with no drift at all (tick 1024 starts exactly 1 s after t0).
//  - Overruns: a tick whose start time had already passed when it was waited for (the previous
//    tick's work, or the machine, took too long). It is not skipped: lockstep runs every tick,
//    late, and the next ones catch up on the absolute schedule.
//  - Jitter: wake-up lateness (time read after the wait, less the scheduled start) of every tick,
//    as min / mean / max and a histogram; overrun ticks are included with their lateness.
namespace rths {

// Shared by the pacer's deadlines and the lockstep board's virtual clock.
inline constexpr std::int64_t kNanosecondsPerSecond = 1000000000;

struct RealtimePacingSettings {
  std::uint32_t tick_rate_hz = 0;    // the rig's (TestSetup::rate_hz()); start() refuses 0
  int fifo_priority = 80;            // 1..99 for SCHED_FIFO; 0 leaves the scheduling policy alone
  bool lock_memory = true;           // mlockall(MCL_CURRENT | MCL_FUTURE)
  bool allow_degraded = false;       // run on even if SCHED_FIFO or mlockall was refused
  // Test hook: called in wait_for_tick before the wait (simulates a slow tick); null normally.
  void (*before_wait)(std::uint64_t tick, void* context) = nullptr;
  void* before_wait_context = nullptr;
};

// Upper edges of the lateness histogram's bins, in microseconds; the last bin takes the rest.
inline constexpr int kLatenessBins = 12;
inline constexpr std::int64_t kLatenessBinUpperMicroseconds[kLatenessBins - 1] = {1,   2,   5,   10,  20,  50,
                                                                                    100, 200, 500, 1000, 10000};

struct PacingStatistics {
  std::uint64_t ticks = 0;
  std::uint64_t overruns = 0;
  std::int64_t min_lateness_ns = 0;
  std::int64_t max_lateness_ns = 0;
  std::int64_t total_lateness_ns = 0;  // for the mean
  std::uint64_t histogram[kLatenessBins]{};
  double mean_lateness_ns() const { return ticks == 0 ? 0.0 : double(total_lateness_ns) / double(ticks); }
};

struct PacerStartReport {
  bool started = false;           // false: refused, do not run (allow_degraded was false)
  bool realtime_scheduling = false;
  bool memory_locked = false;
  std::string problems;           // empty when everything asked for was granted
};

class RealtimePacer {
 public:
  explicit RealtimePacer(const RealtimePacingSettings& settings) : settings_(settings) {}
  ~RealtimePacer() { stop(); }
  RealtimePacer(const RealtimePacer&) = delete;
  RealtimePacer& operator=(const RealtimePacer&) = delete;

  // Requests SCHED_FIFO and mlockall as configured; see PacerStartReport.
  PacerStartReport start();
  // Sets t0 = now + one period: tick k is due at t0 + floor(k * 1e9 / rate). Clears statistics.
  void begin_schedule();
  // Sleeps until tick k's start (calls begin_schedule() first if it was not called).
  void wait_for_tick(std::uint64_t tick);
  // Restores the scheduling policy and unlocks memory (also done by the destructor).
  void stop();

  const PacingStatistics& statistics() const { return statistics_; }
  // Tick k's start, nanoseconds after t0: floor(k * 1e9 / rate), exact for any k.
  static std::int64_t schedule_offset_ns(std::uint64_t tick, std::uint32_t tick_rate_hz);
  // CLOCK_MONOTONIC in nanoseconds: the clock the schedule and the board's tick watchdog use.
  static std::int64_t now_ns();
  std::uint32_t tick_rate_hz() const { return settings_.tick_rate_hz; }
  // A few lines for a console: what start() got, overruns and jitter.
  std::string describe() const;

 private:
  RealtimePacingSettings settings_;
  PacerStartReport report_{};
  PacingStatistics statistics_{};
  bool scheduled_ = false;
  std::int64_t t0_ns_ = 0;
  bool changed_scheduling_ = false;
  int previous_policy_ = 0;
  int previous_priority_ = 0;
  bool locked_memory_ = false;
};

}  // namespace rths
