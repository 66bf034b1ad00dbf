#pragma once
#include "host-tools/command_line/subcommand.hpp"
#include <string>
#include <vector>
// `rths seal-image IMAGE.bin HEADER.bin`: computes the flashable image's header (length and
// CRC-32, bsp/mps2-an386/image_header.hpp) from the linked flat binary and writes the 16
// header bytes, which the build puts back into the ELF.
namespace rths::host {

SubcommandAction add_seal_image_subcommand(CLI::App& rths);
int seal_image_command(const std::vector<std::string>& arguments);  // the same, in-process (usage errors return 2)

}  // namespace rths::host
