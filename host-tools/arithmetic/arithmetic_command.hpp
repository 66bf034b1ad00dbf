#pragma once
#include "host-tools/command_line/subcommand.hpp"
#include <string>
#include <vector>
// `rths arithmetic DESIGN.json|IMAGE [--report PATH]`: how far a coefficient set's controller
// and feedback filter in Q31 and in single precision are from the double design (step and
// sines, SNR in dB, gain and phase error), against the thresholds the suite holds the thesis
// sets to. Exit status 0 when the Q31 build meets them, 3 when it does not (the set should not
// go into the Q31 image as it is).
namespace rths::host {

SubcommandAction add_arithmetic_subcommand(CLI::App& rths);
int arithmetic_command(const std::vector<std::string>& arguments);  // the same, in-process (usage errors return 2)

}  // namespace rths::host
