#include "host-tools/export_target/target_summary_lines.hpp"

#include <cmath>
#include <cstdio>

#include "bsp/specimen/run_summary_lines.hpp"
#include "firmware/tick/rig_configuration.hpp"
#include "host-tools/report/formatted_text.hpp"

namespace rths::host {

std::vector<std::string> summary_header_lines(const TestSetup& setup) {
  const PartitionedStructure& p = setup.partition;
  return {
      formatted("test: %s", setup.name.c_str()),
      formatted("structure: w = %.3f Hz, Mn = %.6g, Cn = %.6g, Kn = %.6g; Me = %.6g, Ce = %.6g, Ke = %.6g",
                p.reference_frequency_hz, p.numerical_mass, p.numerical_damping, p.numerical_stiffness, p.physical_mass,
                p.physical_damping, p.physical_stiffness),
      formatted("controller: %s", setup.controller_description.c_str()),
      formatted("ground motion: %s x %.4g", setup.ground_motion_file.c_str(), setup.ground_motion_scale),
  };
}

// The lines of bsp/specimen/run_summary_lines.hpp with printf's formats (the image prints the
// same table without stdio; the target tests diff the two).
std::vector<std::string> run_summary_lines(const RunSummary& s, std::uint32_t rate_hz) {
  std::vector<std::string> lines;
  for (const SummaryLine& line : kRunSummaryLines) {
    switch (line.field) {
      case SummaryField::ticks:
        lines.push_back(formatted("%s%u (%.*f s at %u Hz)", line.label, s.ticks, line.digits, s.ticks / double(rate_hz), rate_hz));
        break;
      case SummaryField::fixed: lines.push_back(formatted("%s%.*f", line.label, line.digits, summary_value(s, line.value))); break;
      case SummaryField::general: lines.push_back(formatted("%s%.*g", line.label, line.digits, summary_value(s, line.value))); break;
      case SummaryField::safety: lines.push_back(formatted("%s%s", line.label, summary_safety_word(s))); break;
      case SummaryField::checksum:
        lines.push_back(formatted("%s%0*llx", line.label, line.digits, static_cast<unsigned long long>(s.checksum)));
        break;
    }
  }
  return lines;
}

}  // namespace rths::host
