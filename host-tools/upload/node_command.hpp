#pragma once
#include "host-tools/command_line/subcommand.hpp"
#include <string>
#include <vector>
// `rths node --iface IFACE --store DIR`: reads the command line and starts the host-emulation
// board's calibration node (bsp/host-emu/xcp_node.hpp: the firmware's XCP slave on SocketCAN
// with a file store in DIR), which runs until SIGINT/SIGTERM.
namespace rths::host {

SubcommandAction add_node_subcommand(CLI::App& rths);
int node_command(const std::vector<std::string>& arguments);  // the same, in-process (usage errors return 2)

}  // namespace rths::host
