#include "host-tools/export_target/target_summary_lines.hpp"

#include <cmath>
#include <cstdio>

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

// Keep in step with print_summary() in bsp/mps2-an386/main.cpp (the target tests diff them).
std::vector<std::string> run_summary_lines(const RunSummary& s, std::uint32_t rate_hz) {
  const double rms = s.ticks > 1 ? std::sqrt(s.tracking_error_sum_squares / (s.ticks - 1)) : 0.0;
  return {
      formatted("ticks: %u (%.3f s at %u Hz)", s.ticks, s.ticks / double(rate_hz), rate_hz),
      formatted("peak desired displacement: %.6f", s.peak_desired_displacement),
      formatted("peak measured displacement: %.6f", s.peak_measured_displacement),
      formatted("peak measured force: %.3f", s.peak_measured_force),
      formatted("peak command: %.6f", s.peak_command),
      formatted("rms tracking error: %.6g", rms),
      formatted("peak tracking error: %.6g", s.peak_tracking_error),
      formatted("safety: %s", s.final_safety_state == SafetyState::running ? "running" : "tripped"),
      formatted("history checksum: %016llx", static_cast<unsigned long long>(s.checksum)),
  };
}

}  // namespace rths::host
