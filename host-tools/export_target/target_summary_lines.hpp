#pragma once
#include <string>
#include <vector>

#include "bsp/specimen/run_summary.hpp"
#include "host-tools/config/test_file.hpp"
// The text of the QEMU image's run summary, produced on the host: the image prints the same
// lines (bsp/mps2-an386/main.cpp formats them without stdio), so the two can be compared line
// by line. The header lines are also exported into the image (`rths export-target`).
namespace rths::host {

// test name, structure, controller, ground motion
std::vector<std::string> summary_header_lines(const TestSetup& setup);

// ticks, peaks, rms and peak tracking error, safety state, history checksum
std::vector<std::string> run_summary_lines(const RunSummary& summary, std::uint32_t rate_hz);

}  // namespace rths::host
