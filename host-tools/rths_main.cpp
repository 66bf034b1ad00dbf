// `rths`: the host tools' one command. The subcommands are listed here, in the order
// `rths --help` lists them; each adds itself and its options (host-tools/command_line/).
#include <string>
#include <vector>

#include "host-tools/analysis/analysis_command.hpp"
#include "host-tools/arithmetic/arithmetic_command.hpp"
#include "host-tools/command_line/subcommand.hpp"
#include "host-tools/dashboard/dashboard_command.hpp"
#include "host-tools/design/design_command.hpp"
#include "host-tools/export_target/export_target_command.hpp"
#include "host-tools/export_target/target_summary_command.hpp"
#include "host-tools/identify/identify_command.hpp"
#include "host-tools/run/run_command.hpp"
#include "host-tools/seal_image/seal_image_command.hpp"
#include "host-tools/sweep/sweep_command.hpp"
#include "host-tools/upload/can_bus_time.hpp"
#include "host-tools/upload/node_command.hpp"
#include "host-tools/upload/upload_command.hpp"

int main(int argc, char** argv) {
  using namespace rths::host;
  // Add new subcommands here.
  const std::vector<SubcommandDefinition> subcommands = {
      add_run_subcommand,           add_sweep_subcommand,         add_design_subcommand,    add_arithmetic_subcommand,
      add_analyze_subcommand,       add_identify_subcommand,      add_upload_subcommand,    add_status_subcommand,
      add_node_subcommand,          add_bus_time_subcommand,      add_export_target_subcommand,
      add_target_summary_subcommand, add_seal_image_subcommand,   add_dashboard_subcommand,
  };
  return rths_command_line(subcommands, std::vector<std::string>(argv + 1, argv + argc));
}
