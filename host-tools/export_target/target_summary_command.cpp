#include "host-tools/run/rths_test_run.hpp"
#include "host-tools/export_target/target_summary_command.hpp"

#include <iostream>
#include <stdexcept>

#include "bsp/host-emu/lockstep_emulation.hpp"
#include "host-tools/config/test_file.hpp"
#include "host-tools/export_target/target_summary_lines.hpp"

namespace rths::host {

int target_summary_command(const std::vector<std::string>& arguments) {
  if (arguments.size() != 1) {
    std::cerr << "usage: rths target-summary TEST.json\n";
    return 2;
  }
  const TestSetup setup = read_test_file(arguments[0]);
  // What the image does: configure, load the record, run all the test's ticks.
  EmulationInputs inputs = emulation_inputs(setup);
  const EmulationResult result = run_lockstep_emulation(inputs);
  if (result.status != Status::ok)
    throw std::runtime_error(setup.file + ": the firmware refused the configuration: " + describe(result.status));
  for (const std::string& line : summary_header_lines(setup)) std::cout << line << "\n";
  for (const std::string& line : run_summary_lines(result.summary, setup.rate_hz())) std::cout << line << "\n";
  return 0;
}

}  // namespace rths::host
