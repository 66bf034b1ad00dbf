#pragma once
#include "host-tools/command_line/subcommand.hpp"
#include <string>
#include <vector>
// `rths run TEST.json`: one RTHS test on the host-emulation board.
namespace rths::host {
SubcommandAction add_run_subcommand(CLI::App& rths);
int run_command(const std::vector<std::string>& arguments);  // the same, in-process (usage errors return 2)
}
