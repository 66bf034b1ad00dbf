#pragma once
#include "host-tools/command_line/subcommand.hpp"
#include <string>
#include <vector>
// `rths node --iface IFACE --store DIR`: the host-emulation board's calibration node. Runs the
// firmware's XCP slave (firmware/xcp/) on SocketCAN with the calibration pages and a file
// store in DIR (DIR/active.img, what `rths run` reads with "controller": {"store": "DIR"}).
// Prints one line per event (boot, activation) and runs until SIGINT/SIGTERM.
namespace rths::host {

SubcommandAction add_node_subcommand(CLI::App& rths);
int node_command(const std::vector<std::string>& arguments);  // the same, in-process (usage errors return 2)

}  // namespace rths::host
