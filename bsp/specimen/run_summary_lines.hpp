#pragma once
#include <cmath>
#include <cstdint>

#include "bsp/specimen/run_summary.hpp"
// The run summary's lines, defined once: the QEMU images print them without stdio
// (bsp/mps2-an386/run_report.cpp) and the host prints them with printf formats
// (host-tools/export_target/target_summary_lines.cpp); the target tests diff the two line by
// line, so both printers walk this table and neither spells a label or a precision itself.
namespace rths {

enum class SummaryField : unsigned char {
  ticks,    // "ticks: N (T s at R Hz)", T with `digits` decimals
  fixed,    // value with `digits` decimals (printf %.Nf)
  general,  // value with `digits` significant digits (printf %.Ng)
  safety,   // "running" or "tripped"
  checksum, // 16 hexadecimal digits
};

// Which number a fixed or general line prints. An enumeration and a switch, not a function
// pointer in the table: the image's start-up path must have no indirect call, or its stack
// bound (tests/target/static_stack_depth.sh) cannot be computed.
enum class SummaryValue : unsigned char {
  none,  // ticks, safety and checksum lines format the summary's own fields
  peak_desired_displacement,
  peak_measured_displacement,
  peak_measured_force,
  peak_command,
  rms_tracking_error,
  peak_tracking_error,
};

struct SummaryLine {
  const char* label;  // up to and including ": "
  SummaryField field;
  int digits;
  SummaryValue value;  // the number of fixed and general lines
};

// RMS of the tracking error over the ticks that have one (all but the first).
inline double rms_tracking_error(const RunSummary& s) {
  return s.ticks > 1 ? std::sqrt(s.tracking_error_sum_squares / (s.ticks - 1)) : 0.0;
}

inline double summary_value(const RunSummary& s, SummaryValue value) {
  switch (value) {
    case SummaryValue::peak_desired_displacement: return s.peak_desired_displacement;
    case SummaryValue::peak_measured_displacement: return s.peak_measured_displacement;
    case SummaryValue::peak_measured_force: return s.peak_measured_force;
    case SummaryValue::peak_command: return s.peak_command;
    case SummaryValue::rms_tracking_error: return rms_tracking_error(s);
    case SummaryValue::peak_tracking_error: return s.peak_tracking_error;
    case SummaryValue::none: break;
  }
  return 0.0;
}

inline constexpr SummaryLine kRunSummaryLines[] = {
    {"ticks: ", SummaryField::ticks, 3, SummaryValue::none},
    {"peak desired displacement: ", SummaryField::fixed, 6, SummaryValue::peak_desired_displacement},
    {"peak measured displacement: ", SummaryField::fixed, 6, SummaryValue::peak_measured_displacement},
    {"peak measured force: ", SummaryField::fixed, 3, SummaryValue::peak_measured_force},
    {"peak command: ", SummaryField::fixed, 6, SummaryValue::peak_command},
    {"rms tracking error: ", SummaryField::general, 6, SummaryValue::rms_tracking_error},
    {"peak tracking error: ", SummaryField::general, 6, SummaryValue::peak_tracking_error},
    {"safety: ", SummaryField::safety, 0, SummaryValue::none},
    {"history checksum: ", SummaryField::checksum, 16, SummaryValue::none},
};

inline const char* summary_safety_word(const RunSummary& s) {
  return s.final_safety_state == SafetyState::running ? "running" : "tripped";
}

}  // namespace rths
