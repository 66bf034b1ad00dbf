#pragma once
#include <string>
// Where a command's results go, the same rule for every command that writes (README, "Where
// results go"): `--out DIR`, by default out/<stem of the input file>/ under the current
// directory; the command names the files inside DIR.
namespace CLI {
class App;
}

namespace rths::host {

// Adds `--out DIR` to `command`, read into `out` (empty: not given); `what` says what goes there.
void add_out_option(CLI::App& command, std::string& out, const std::string& what);

// `out` when given, else out/<input's stem> (not created here: a command creates it only once it
// has results to write).
std::string out_directory_for(const std::string& out, const std::string& input_path);

}  // namespace rths::host
