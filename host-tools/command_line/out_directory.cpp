#include "host-tools/command_line/out_directory.hpp"

#include <CLI/CLI.hpp>
#include <filesystem>

namespace rths::host {

void add_out_option(CLI::App& command, std::string& out, const std::string& what) {
  command.add_option("--out", out, "the directory for " + what)->default_str("out/<input's stem>");
}

std::string out_directory_for(const std::string& out, const std::string& input_path) {
  return out.empty() ? "out/" + std::filesystem::path(input_path).stem().string() : out;
}

}  // namespace rths::host
