#include "host-tools/command_line/subcommand.hpp"

#include <CLI/CLI.hpp>
#include <algorithm>
#include <exception>
#include <iostream>

#include "host-tools/command_line/build_identity.hpp"
#include "host-tools/command_line/exit_status.hpp"
#include "host-tools/command_line/usage_error.hpp"

namespace rths::host {
namespace {

// The top-level App with the settings every subcommand inherits (a subcommand copies its
// parent's option defaults when it is added, so they are set before any subcommand).
void configure_rths(CLI::App& rths) {
  rths.name("rths");
  rths.description(
      "rths: real-time hybrid simulation host tools (design, analysis, identification, host-emulation runs, CAN upload).\n"
      "Exit status: 0 ok, 1 failed, 2 usage error, 3 below a threshold or refused by the node, 4 no answer from the\n"
      "node, 5 upload verification failed (README, \"Exit status\").");
  rths.option_defaults()->always_capture_default();
  rths.require_subcommand(1);
  rths.set_version_flag("--version", rths_version_line(), "print the version and the git commit of this build, then exit");
  rths.get_formatter()->column_width(34);
}

// CLI11's wording for a missing value ("--out: 1 required TEXT missing") said plainly.
std::string describe_parse_error(const CLI::ParseError& error) {
  const std::string what = error.what();
  const std::string required = " required ";
  const std::size_t colon = what.find(": ");
  if (dynamic_cast<const CLI::ArgumentMismatch*>(&error) && colon != std::string::npos &&
      what.find(required, colon) != std::string::npos && what.size() > 8 && what.compare(what.size() - 8, 8, " missing") == 0)
    return what.substr(0, colon) + " needs a value";
  return what;
}

// The subcommand the parse reached (for its name in the message), or nullptr.
const CLI::App* selected_subcommand(const CLI::App& rths) {
  const std::vector<CLI::App*> selected = rths.get_subcommands();  // those the parse entered
  return selected.empty() ? nullptr : selected.front();
}

int report_usage_error(const CLI::App& rths, const std::string& problem) {
  const CLI::App* subcommand = selected_subcommand(rths);
  const std::string name = subcommand ? "rths " + subcommand->get_name() : std::string("rths");
  std::cerr << name << ": " << problem << "\n" << "run '" << name << " --help' for the options\n";
  return kExitUsage;
}

struct ParsedCommandLine {
  bool finished = false;  // help, version or a usage error: nothing to run
  int status = kExitOk;
  SubcommandAction action;
  std::string name;
};

ParsedCommandLine parse(CLI::App& rths, const std::vector<std::pair<CLI::App*, SubcommandAction>>& subcommands,
                        const std::vector<std::string>& arguments) {
  ParsedCommandLine parsed;
  // CLI11 would only say "A subcommand is required": name the word that is not one.
  if (!arguments.empty() && !arguments[0].empty() && arguments[0][0] != '-' &&
      std::none_of(subcommands.begin(), subcommands.end(), [&](const auto& s) { return s.first->get_name() == arguments[0]; })) {
    parsed.finished = true;
    parsed.status = report_usage_error(rths, "unknown subcommand '" + arguments[0] + "'");
    return parsed;
  }
  std::vector<std::string> reversed(arguments.rbegin(), arguments.rend());  // CLI11 takes them last first
  try {
    rths.parse(reversed);
  } catch (const CLI::ParseError& error) {
    parsed.finished = true;
    // --help and --version are "errors" with exit code 0: CLI11 prints the text itself.
    parsed.status = error.get_exit_code() == 0 ? rths.exit(error) : report_usage_error(rths, describe_parse_error(error));
    return parsed;
  }
  for (const auto& [app, action] : subcommands) {
    if (app->parsed()) {
      parsed.action = action;
      parsed.name = app->get_name();
    }
  }
  return parsed;
}

// The subcommand added last (a definition adds exactly one).
CLI::App* last_added(CLI::App& rths) { return rths.get_subcommands([](CLI::App*) { return true; }).back(); }

// Runs what was parsed; a UsageError from the subcommand (a check CLI11 cannot make) is
// reported like a parse error, before anything was done.
int run_parsed(const CLI::App& rths, const ParsedCommandLine& parsed) {
  if (parsed.finished) return parsed.status;
  try {
    return parsed.action();
  } catch (const UsageError& error) {
    return report_usage_error(rths, error.what());
  }
}

}  // namespace

int rths_command_line(const std::vector<SubcommandDefinition>& definitions, const std::vector<std::string>& arguments) {
  CLI::App rths;
  configure_rths(rths);
  std::vector<std::pair<CLI::App*, SubcommandAction>> subcommands;
  for (SubcommandDefinition define : definitions) {
    SubcommandAction action = define(rths);
    subcommands.emplace_back(last_added(rths), std::move(action));
  }
  const ParsedCommandLine parsed = parse(rths, subcommands, arguments);
  try {
    return run_parsed(rths, parsed);
  } catch (const std::exception& error) {
    std::cerr << "rths " << parsed.name << ": error: " << error.what() << "\n";
    return kExitFailed;
  }
}

int run_single_subcommand(SubcommandDefinition define, const std::vector<std::string>& arguments) {
  CLI::App rths;
  configure_rths(rths);
  SubcommandAction action = define(rths);
  CLI::App* subcommand = last_added(rths);
  std::vector<std::string> with_name{subcommand->get_name()};
  with_name.insert(with_name.end(), arguments.begin(), arguments.end());
  return run_parsed(rths, parse(rths, {{subcommand, std::move(action)}}, with_name));
}

}  // namespace rths::host
