#pragma once
#include "host-tools/command_line/subcommand.hpp"
#include <string>
#include <vector>
// `rths design DESIGN.json [--image PATH] [--report PATH]`: H-infinity loop-shaping design;
// prints a summary, writes the coefficient image (default: DESIGN's stem + .rthsc in the
// current directory) and the JSON report (stem + -report.json). Nothing is written on error.
namespace rths::host {
SubcommandAction add_design_subcommand(CLI::App& rths);
int design_command(const std::vector<std::string>& arguments);  // the same, in-process (usage errors return 2)
}
