#pragma once
#include "host-tools/command_line/subcommand.hpp"
#include <string>
#include <vector>
// `rths export-target TEST.json OUT.cpp`: writes the C++ source that compiles one RTHS test
// into the QEMU image (bsp/mps2-an386/target_test_data.hpp declares what it defines).
namespace rths::host {

SubcommandAction add_export_target_subcommand(CLI::App& rths);
int export_target_command(const std::vector<std::string>& arguments);  // the same, in-process (usage errors return 2)

}  // namespace rths::host
