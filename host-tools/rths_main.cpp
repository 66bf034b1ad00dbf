// `rths`: the lab's one host command. Each subcommand lives in its own folder of host-tools/.
#include <cstring>
#include <exception>
#include <iostream>
#include <string>
#include <vector>

#include "host-tools/arithmetic/arithmetic_command.hpp"
#include "host-tools/export_target/export_target_command.hpp"
#include "host-tools/export_target/target_summary_command.hpp"
#include "host-tools/seal_image/seal_image_command.hpp"
#include "host-tools/run/run_command.hpp"
#include "host-tools/upload/can_bus_time.hpp"
#include "host-tools/upload/node_command.hpp"
#include "host-tools/upload/upload_command.hpp"
#include "host-tools/design/design_command.hpp"
#include "host-tools/analysis/analysis_command.hpp"
#include "host-tools/identify/identify_command.hpp"
#include "host-tools/sweep/sweep_command.hpp"

namespace {

struct Subcommand {
  const char* name;
  const char* summary;
  int (*run)(const std::vector<std::string>&);
};

// Add new subcommands here (one line each).
const Subcommand kSubcommands[] = {
    {"run", "run TEST.json: one RTHS test on the host-emulation board", rths::host::run_command},
    {"upload", "upload --iface IFACE IMAGE: coefficient image -> node over XCP on CAN (verify, activate, read back)", rths::host::upload_command},
    {"status", "status --iface IFACE: the CAN calibration node's state and active coefficient set", rths::host::status_command},
    {"node", "node --iface IFACE --store DIR: the host-emulation board's XCP calibration node", rths::host::node_command},
    {"bus-time", "bus-time CANDUMP_LOG [--bitrate BPS] [--payload BYTES]: frames and bus time of a CAN log", rths::host::bus_time_command},
    {"export-target", "export-target TEST.json OUT.cpp: the test as C++ source for the QEMU image", rths::host::export_target_command},
    {"target-summary", "target-summary TEST.json: the host run of a test, printed as the QEMU image prints it", rths::host::target_summary_command},
    {"seal-image", "seal-image IMAGE.bin [HEADER.bin]: length and CRC-32 header of a flashable target image (in place, or to HEADER.bin)", rths::host::seal_image_command},
    {"design", "design DESIGN.json [--image P] [--report P]: H-infinity loop-shaping controller -> coefficient image", rths::host::design_command},
    {"analyze", "analyze ANALYSIS.json: RTHS stability and accuracy of each strategy over a sweep", rths::host::analysis_command},
    {"identify", "identify LOG.csv: fit a transfer function to a command/displacement log", rths::host::identify_command},
    {"sweep", "sweep SWEEP.json: a matrix of RTHS tests with a report", rths::host::sweep_command},
    {"arithmetic", "arithmetic DESIGN.json|IMAGE [--report P]: the set's controller and filter in Q31 and float vs double (SNR)", rths::host::arithmetic_command},
};

void usage() {
  std::cerr << "usage: rths SUBCOMMAND [ARGS]\n";
  for (const Subcommand& subcommand : kSubcommands) std::cerr << "  " << subcommand.summary << "\n";
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    usage();
    return 2;
  }
  const std::vector<std::string> arguments(argv + 2, argv + argc);
  for (const Subcommand& subcommand : kSubcommands) {
    if (std::strcmp(argv[1], subcommand.name) == 0) {
      try {
        return subcommand.run(arguments);
      } catch (const std::exception& error) {
        std::cerr << "rths " << subcommand.name << ": error: " << error.what() << "\n";
        return 1;
      }
    }
  }
  std::cerr << "rths: unknown subcommand '" << argv[1] << "'\n";
  usage();
  return 2;
}
