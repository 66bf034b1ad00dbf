#pragma once
#include "host-tools/command_line/subcommand.hpp"
#include <string>
#include <vector>
// `rths dashboard [--port N] [--bind ADDR] [--allow DIR]... [--out DIR]`: the live dashboard
// (docs/dashboard.md), served on 127.0.0.1 unless another address is asked for.
namespace rths::host {
SubcommandAction add_dashboard_subcommand(CLI::App& rths);
int dashboard_command(const std::vector<std::string>& arguments);  // the same, in-process (usage errors return 2)
}
