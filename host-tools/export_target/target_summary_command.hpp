#pragma once
#include "host-tools/command_line/subcommand.hpp"
#include <string>
#include <vector>
// `rths target-summary TEST.json`: the host-emulation run of a test printed as the QEMU image
// prints its own (the same lockstep emulation as `rths run`, every tick of the test, no early
// stop), for the line-by-line comparison in tests/target/.
namespace rths::host {

SubcommandAction add_target_summary_subcommand(CLI::App& rths);
int target_summary_command(const std::vector<std::string>& arguments);  // the same, in-process (usage errors return 2)

}  // namespace rths::host
