#pragma once
#include "host-tools/command_line/subcommand.hpp"
#include <string>
#include <vector>
// `rths design DESIGN.json [--image PATH] [--report PATH]`: H-infinity loop-shaping design;
// prints a summary, writes the coefficient image (default: DESIGN's stem + .rthsc in the
// current directory) and the JSON report (stem + -report.json). Nothing is written on error.
//
// Before anything is written the designed image is checked on the loop that runs (real_loop.hpp):
// unstable, or below the design file's real_loop minimums -> the reasons on stderr, exit 3 and no
// image, unless --force.
#include "host-tools/design/h_infinity_design.hpp"
namespace rths::host {
void print_real_loop(const HInfinityDesign& design);
SubcommandAction add_design_subcommand(CLI::App& rths);
int design_command(const std::vector<std::string>& arguments);  // the same, in-process (usage errors return 2)
}
