#include "host-tools/dashboard/dashboard_command.hpp"

#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <pthread.h>
#include <thread>

#include <CLI/CLI.hpp>
#include <memory>

#include "host-tools/dashboard/dashboard_server.hpp"

namespace rths::host {
namespace {

// The repository's examples/, as a path the page can show: relative to where the command runs
// when it is below it.
std::string default_examples_folder() {
  const std::filesystem::path examples = std::filesystem::path(RTHS_SOURCE_DIR) / "examples";
  std::error_code error;
  const std::filesystem::path relative = std::filesystem::relative(examples, std::filesystem::current_path(), error);
  if (!error && !relative.empty() && relative.begin()->string() != "..") return relative.string();
  return examples.string();
}

}  // namespace

struct DashboardArguments {
  DashboardSettings settings;
  std::vector<std::string> allowed;
};

int serve_dashboard(DashboardArguments& arguments);

SubcommandAction add_dashboard_subcommand(CLI::App& rths) {
  auto arguments = std::make_shared<DashboardArguments>();
  DashboardSettings& settings = arguments->settings;
  CLI::App* app = rths.add_subcommand("dashboard", "the live dashboard in a browser (docs/dashboard.md; 127.0.0.1 by default)");
  app->add_option("--port", settings.port, "the TCP port (0: any free port)")->check(CLI::Range(0, 65535));
  app->add_option("--bind", settings.bind, "the address to listen on (anything but loopback is reachable by others)");
  app->add_option("--allow", arguments->allowed, "a further folder the page may read test, rig and design files from (repeatable)")
      ->default_str("examples/ only");
  app->add_option("--out", settings.out_directory, "where each run's results go");
  app->add_option("--node-iface", settings.node_interface,
                  "watch the calibration node (rths node, XCP on CAN) on this interface from the start; the page can also start it");
  return [arguments] { return serve_dashboard(*arguments); };
}

int dashboard_command(const std::vector<std::string>& arguments) {
  return run_single_subcommand(add_dashboard_subcommand, arguments);
}

int serve_dashboard(DashboardArguments& arguments) {
  DashboardSettings& settings = arguments.settings;
  settings.page_directory = RTHS_DASHBOARD_PAGE_DIR;
  settings.vendor_directory = RTHS_DASHBOARD_VENDOR_DIR;
  std::vector<std::string>& allowed = arguments.allowed;
  allowed.insert(allowed.begin(), default_examples_folder());
  settings.allowed_folders = allowed;

  // SIGINT and SIGTERM end the server cleanly: blocked in every thread, taken by one.
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGINT);
  sigaddset(&signals, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);

  DashboardServer server(settings);
  const int port = server.bind();
  const bool loopback = settings.bind == "127.0.0.1" || settings.bind == "localhost" || settings.bind == "::1";
  const std::string host = settings.bind.find(':') != std::string::npos ? "[" + settings.bind + "]" : settings.bind;
  std::cout << "rths dashboard: serving http://" << host << ":" << port << "/ (files from";
  for (const std::string& folder : allowed) std::cout << " " << folder;
  std::cout << "; results in " << settings.out_directory << ")" << std::endl;
  if (!loopback)
    std::cerr << "rths dashboard: warning: bound to " << settings.bind
              << ", not loopback: whoever reaches it can run and stop tests\n";

  std::thread waiter([&server, signals] {
    int received = 0;
    sigwait(&signals, &received);
    server.stop();
  });
  server.serve();
  // serve() also returns when the socket fails; wake the waiter so that it ends.
  pthread_kill(waiter.native_handle(), SIGTERM);
  waiter.join();
  std::cout << "rths dashboard: stopped" << std::endl;
  return 0;
}

}  // namespace rths::host
