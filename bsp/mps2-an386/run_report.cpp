#include "bsp/mps2-an386/run_report.hpp"

#include <cmath>

#include "bsp/mps2-an386/mps2_registers.hpp"
#include "bsp/mps2-an386/semihosting.hpp"
#include "bsp/mps2-an386/target_test_data.hpp"
#include "bsp/mps2-an386/text_line.hpp"
#include "bsp/specimen/run_summary_lines.hpp"

namespace rths::target {
namespace {

void print(TextLine& line) { console_write(line.text("\n").c_str()); }

}  // namespace

void print_line(const char* text) {
  TextLine line;
  print(line.text(text));
}

void print_counter(const char* name, std::uint64_t value) {
  TextLine line;
  print(line.text("target: ").text(name).text("=").unsigned_decimal(value));
}

void print_signed_counter(const char* name, std::int64_t value) {
  TextLine line;
  print(line.text("target: ").text(name).text("=").signed_decimal(value));
}

void print_fixed_counter(const char* name, double value, int precision) {
  TextLine line;
  print(line.text("target: ").text(name).text("=").fixed(value, precision));
}

// The lines of bsp/specimen/run_summary_lines.hpp, formatted without stdio.
void print_run_summary(const RunSummary& s, std::uint32_t tick_rate_hz) {
  for (int i = 0; i < kSummaryHeaderLineCount; ++i) print_line(kSummaryHeaderLines[i]);
  for (const SummaryLine& line : kRunSummaryLines) {
    TextLine l;
    l.text(line.label);
    switch (line.field) {
      case SummaryField::ticks:
        l.unsigned_decimal(s.ticks).text(" (").fixed(s.ticks / double(tick_rate_hz), line.digits).text(" s at ");
        l.unsigned_decimal(tick_rate_hz).text(" Hz)");
        break;
      case SummaryField::fixed: l.fixed(summary_value(s, line.value), line.digits); break;
      case SummaryField::general: l.general(summary_value(s, line.value), line.digits); break;
      case SummaryField::safety: l.text(summary_safety_word(s)); break;
      case SummaryField::checksum: l.hex(s.checksum, line.digits); break;
    }
    print(l);
  }
}

void print_tick_timing(const TickTimingCounters& c, std::uint32_t tick_rate_hz) {
  const std::uint32_t n = c.isr_entries ? c.isr_entries : 1;
  print_counter("isr_entries", c.isr_entries);
  print_counter("clock_hz", kBoardClockHz);
  print_counter("tick_rate_hz", tick_rate_hz);
  print_counter("first_to_last_tick_counts", c.last_stamp - c.first_stamp);
  print_signed_counter("tick_start_error_min_counts_x1024", c.earliest_start);
  print_signed_counter("tick_start_error_max_counts_x1024", c.latest_start);
  print_fixed_counter("tick_start_error_mean_magnitude_counts_x1024", double(c.start_error_magnitude_sum) / n, 2);
  print_signed_counter("tick_latency_min_counts", c.latency_min);
  print_signed_counter("tick_latency_max_counts", c.latency_max);
  print_fixed_counter("tick_latency_mean_counts", double(c.latency_sum) / n, 3);
  print_counter("tick_counts_min", c.tick_counts_min);
  print_counter("tick_counts_max", c.tick_counts_max);
  print_fixed_counter("tick_counts_mean", double(c.tick_counts_sum) / n, 2);
  print_counter("rig_counts_min", c.rig_counts_min);
  print_counter("rig_counts_max", c.rig_counts_max);
  print_fixed_counter("rig_counts_mean", double(c.rig_counts_sum) / n, 2);
}

void print_watchdog(const TickWatchdog& watchdog, TripCause cause, const TripObservation& trip) {
  print_counter("watchdog_overruns", watchdog.overruns());
  print_counter("watchdog_missed_ticks", watchdog.missed_total());
  TextLine line;
  print(line.text("target: trip_cause=").text(cause_name(cause)));
  if (trip.trip_tick == trip.kNever) return;
  print_counter("trip_tick", trip.trip_tick);
  print_signed_counter("dac_before_trip", trip.dac_before_trip);
  print_counter("dac_changes_after_trip", trip.dac_changes_after_trip);
}

}  // namespace rths::target
