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

struct SummaryLine {
  const char* label;  // up to and including ": "
  SummaryField field;
  int digits;
  double (*value)(const RunSummary&);  // the number of fixed and general lines
};

// RMS of the tracking error over the ticks that have one (all but the first).
inline double rms_tracking_error(const RunSummary& s) {
  return s.ticks > 1 ? std::sqrt(s.tracking_error_sum_squares / (s.ticks - 1)) : 0.0;
}

inline constexpr SummaryLine kRunSummaryLines[] = {
    {"ticks: ", SummaryField::ticks, 3, nullptr},
    {"peak desired displacement: ", SummaryField::fixed, 6, [](const RunSummary& s) { return s.peak_desired_displacement; }},
    {"peak measured displacement: ", SummaryField::fixed, 6, [](const RunSummary& s) { return s.peak_measured_displacement; }},
    {"peak measured force: ", SummaryField::fixed, 3, [](const RunSummary& s) { return s.peak_measured_force; }},
    {"peak command: ", SummaryField::fixed, 6, [](const RunSummary& s) { return s.peak_command; }},
    {"rms tracking error: ", SummaryField::general, 6, rms_tracking_error},
    {"peak tracking error: ", SummaryField::general, 6, [](const RunSummary& s) { return s.peak_tracking_error; }},
    {"safety: ", SummaryField::safety, 0, nullptr},
    {"history checksum: ", SummaryField::checksum, 16, nullptr},
};

inline const char* summary_safety_word(const RunSummary& s) {
  return s.final_safety_state == SafetyState::running ? "running" : "tripped";
}

}  // namespace rths
