#include "host-tools/run/rths_test_run.hpp"
#include "host-tools/export_target/target_summary_command.hpp"

#include <CLI/CLI.hpp>
#include <iostream>
#include <memory>
#include <stdexcept>

#include "bsp/host-emu/lockstep_emulation.hpp"
#include "host-tools/config/test_file.hpp"
#include "host-tools/export_target/target_summary_lines.hpp"

namespace rths::host {

namespace {

int print_target_summary(const std::string& test_file);

}  // namespace

SubcommandAction add_target_summary_subcommand(CLI::App& rths) {
  auto test_file = std::make_shared<std::string>();
  CLI::App* summary_app =
      rths.add_subcommand("target-summary", "the host-emulation run of a test, printed as the QEMU image prints it");
  summary_app->add_option("TEST.json", *test_file, "the test file")->required();
  return [test_file] { return print_target_summary(*test_file); };
}

int target_summary_command(const std::vector<std::string>& arguments) {
  return run_single_subcommand(add_target_summary_subcommand, arguments);
}

namespace {

int print_target_summary(const std::string& test_file) {
  const TestSetup setup = read_test_file(test_file);
  // What the image does: configure, load the record, run all the test's ticks.
  EmulationInputs inputs = emulation_inputs(setup);
  const EmulationResult result = run_lockstep_emulation(inputs);
  if (result.status != Status::ok)
    throw std::runtime_error(setup.file + ": the firmware refused the configuration: " + describe(result.status));
  for (const std::string& line : summary_header_lines(setup)) std::cout << line << "\n";
  for (const std::string& line : run_summary_lines(result.summary, setup.rate_hz())) std::cout << line << "\n";
  return 0;
}

}  // namespace
}  // namespace rths::host
