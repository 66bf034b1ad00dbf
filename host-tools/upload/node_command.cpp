#include "host-tools/upload/node_command.hpp"

#include <CLI/CLI.hpp>
#include <algorithm>
#include <iterator>
#include <memory>
#include <string>

#include "bsp/host-emu/xcp_node.hpp"
#include "host-tools/design/coefficient_image_file.hpp"
#include "host-tools/upload/can_options.hpp"

namespace rths::host {
namespace {

struct NodeArguments {
  CanArguments can;
  std::string store_directory;
  bool test_running = false;
  int session_timeout_s = 30;  // long enough for a loaded machine's stalls, short against a vanished master
};

int serve(const NodeArguments& arguments) {
  const CanOptions options = resolve_can_options(arguments.can);
  XcpNodeSettings settings;
  settings.interface = options.interface;
  settings.identifiers = options.identifiers;
  settings.format = options.format;
  std::copy(std::begin(options.secret), std::end(options.secret), std::begin(settings.secret));
  settings.store_directory = arguments.store_directory;
  settings.test_running = arguments.test_running;
  settings.session_timeout_s = arguments.session_timeout_s;
  settings.strategy_name = [](const CoefficientImage& image) {
    return std::string(strategy_name(static_cast<TrackingStrategy>(image.strategy)));
  };
  return run_xcp_node(settings);
}

}  // namespace

SubcommandAction add_node_subcommand(CLI::App& rths) {
  auto arguments = std::make_shared<NodeArguments>();
  CLI::App* node_app = rths.add_subcommand("node", "the host-emulation board's XCP calibration node on SocketCAN (until SIGINT/SIGTERM)");
  add_can_options(*node_app, arguments->can);
  node_app->add_option("--store", arguments->store_directory, "where the active set persists (DIR/active.img)")->required();
  node_app->add_flag("--test-running", arguments->test_running, "act as if a test runs: only bumpless sets may be activated");
  node_app->add_option("--session-timeout-s", arguments->session_timeout_s,
                       "an XCP session idle this long ends: locked, disconnected (0: never)")
      ->check(CLI::Range(0, 3600));
  return [arguments] { return serve(*arguments); };
}

int node_command(const std::vector<std::string>& arguments) { return run_single_subcommand(add_node_subcommand, arguments); }

}  // namespace rths::host
