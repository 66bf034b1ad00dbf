#pragma once
#include <functional>
#include <string>
#include <vector>
// How a subcommand joins `rths`: it adds itself with its options to the top-level CLI11 App and
// returns what runs it once the command line has been parsed into those options.
namespace CLI {
class App;
}

namespace rths::host {

using SubcommandAction = std::function<int()>;
using SubcommandDefinition = SubcommandAction (*)(CLI::App& rths);

// The whole `rths` command line: the given subcommands (rths_main.cpp's table), --help,
// --version. Usage errors print one line naming the option and return 2; a subcommand's
// exception is printed as "rths NAME: error: ..." and returns 1. `arguments` excludes argv[0].
int rths_command_line(const std::vector<SubcommandDefinition>& subcommands, const std::vector<std::string>& arguments);

// One subcommand alone, parsed by the same rules (for the X_command(arguments) entry points the
// tests call in-process): usage errors return 2; the subcommand's exceptions propagate.
int run_single_subcommand(SubcommandDefinition define, const std::vector<std::string>& arguments);

}  // namespace rths::host
