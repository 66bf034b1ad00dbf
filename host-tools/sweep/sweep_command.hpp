#pragma once
#include "host-tools/command_line/subcommand.hpp"
#include <string>
#include <vector>
// `rths sweep SWEEP.json [--out DIR]`: every case of a sweep in host emulation, a results table,
// plots of each metric over the first axis, and a Markdown report.
namespace rths::host {
SubcommandAction add_sweep_subcommand(CLI::App& rths);
int sweep_command(const std::vector<std::string>& arguments);  // the same, in-process (usage errors return 2)
}
