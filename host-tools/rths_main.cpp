// `rths`: the lab's one host command. Each subcommand lives in its own folder of host-tools/;
// host-tools/command_line/ holds the one parser (CLI11) they all share.
#include <string>
#include <vector>

#include "host-tools/command_line/subcommand.hpp"

int main(int argc, char** argv) { return rths::host::rths_command_line(std::vector<std::string>(argv + 1, argv + argc)); }
