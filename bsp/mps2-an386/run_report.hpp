#pragma once
#include <cstdint>

#include "bsp/mps2-an386/fractional_period.hpp"
#include "bsp/specimen/run_summary.hpp"
#include "firmware/safety/safety_causes.hpp"
#include "firmware/tick/tick_watchdog.hpp"
#include "bsp/mps2-an386/trip_observation.hpp"
// What the QEMU images (bare metal, main.cpp; FreeRTOS, rtos/rtos_main.cpp) measure about
// their ticks and print at the end: the run summary in `rths run`'s formats (the target tests
// diff it against the host's), then the image's own "target: name=value" lines.
namespace rths::target {

// Evidence that the timer drives the run, and what each tick costs. Virtual time in 25 MHz
// counts of the free-running clock.
struct TickTimingCounters {
  std::uint32_t isr_entries = 0;
  std::uint32_t first_stamp = 0;
  std::uint32_t last_stamp = 0;
  // Start of tick k against the ideal grid k * clock / rate counts (from tick 0), in 1/1024
  // count.
  std::int64_t earliest_start = 0;
  std::int64_t latest_start = 0;
  std::uint64_t start_error_magnitude_sum = 0;  // for the mean |error|, same unit
  std::uint32_t tick_counts_min = 0xFFFFFFFFu, tick_counts_max = 0;
  std::uint64_t tick_counts_sum = 0;
  std::uint32_t rig_counts_min = 0xFFFFFFFFu, rig_counts_max = 0;
  std::uint64_t rig_counts_sum = 0;
  // Latency of tick k's time stamp after the instant its timer period ended, less tick 0's:
  // against the grid of the periods the timer was actually given (whole counts, the same
  // FractionalPeriod sequence as TickTimer's), so the 24414/24415 pattern is not counted as
  // jitter. In counts; max - min is the tick's start jitter at one-count resolution.
  std::int32_t latency_min = 0x7FFFFFFF, latency_max = -0x7FFFFFFF;
  std::int64_t latency_sum = 0;
  std::uint32_t programmed_ = 0;  // counts from tick 0 to tick k on the programmed grid
  FractionalPeriod grid_{1, 1};

  // At the interrupt's entry; returns the tick's index.
  std::uint32_t tick_started(std::uint32_t start, std::uint32_t clock_hz, std::uint32_t tick_rate_hz) {
    const std::uint32_t index = isr_entries++;
    if (index == 0) {
      first_stamp = start;
      grid_ = FractionalPeriod(clock_hz, tick_rate_hz);
      grid_.next();  // the period before tick 0 (TickTimer::start's first)
    } else {
      programmed_ += grid_.next();
    }
    const std::int32_t latency = std::int32_t(start - first_stamp - programmed_);
    if (latency < latency_min) latency_min = latency;
    if (latency > latency_max) latency_max = latency;
    latency_sum += latency;
    last_stamp = start;
    // In 1/rate of a count, then 1/1024 of a count (exact at 1024 Hz; the bound, one count, is
    // the same at every rate).
    const std::int64_t error =
        (std::int64_t(start - first_stamp) * tick_rate_hz - std::int64_t(index) * clock_hz) * 1024 / std::int64_t(tick_rate_hz);
    if (error < earliest_start) earliest_start = error;
    if (error > latest_start) latest_start = error;
    start_error_magnitude_sum += std::uint64_t(error < 0 ? -error : error);
    return index;
  }

  void add_durations(std::uint32_t tick_counts, std::uint32_t rig_counts) {
    if (tick_counts < tick_counts_min) tick_counts_min = tick_counts;
    if (tick_counts > tick_counts_max) tick_counts_max = tick_counts;
    tick_counts_sum += tick_counts;
    if (rig_counts < rig_counts_min) rig_counts_min = rig_counts;
    if (rig_counts > rig_counts_max) rig_counts_max = rig_counts;
    rig_counts_sum += rig_counts;
  }
};

void print_line(const char* text);
void print_counter(const char* name, std::uint64_t value);
void print_signed_counter(const char* name, std::int64_t value);
void print_fixed_counter(const char* name, double value, int precision);

// The summary lines (bsp/specimen/run_summary_lines.hpp, which the host prints too).
void print_run_summary(const RunSummary& summary, std::uint32_t tick_rate_hz);
// The timing counters, the watchdog and what a trip did (check_timer_driven.sh,
// check_watchdog_trip.sh read them).
void print_tick_timing(const TickTimingCounters& counters, std::uint32_t tick_rate_hz);
void print_watchdog(const TickWatchdog& watchdog, TripCause cause, const TripObservation& trip);

}  // namespace rths::target
