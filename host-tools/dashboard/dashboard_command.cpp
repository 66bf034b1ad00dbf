#include "host-tools/dashboard/dashboard_command.hpp"

#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <pthread.h>
#include <thread>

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

int dashboard_command(const std::vector<std::string>& arguments) {
  DashboardSettings settings;
  settings.page_directory = RTHS_DASHBOARD_PAGE_DIR;
  settings.vendor_directory = RTHS_DASHBOARD_VENDOR_DIR;
  std::vector<std::string> allowed;
  for (std::size_t i = 0; i < arguments.size(); ++i) {
    const std::string& argument = arguments[i];
    const bool has_value = i + 1 < arguments.size();
    if (argument == "--port" && has_value) {
      const std::string& value = arguments[++i];
      char* end = nullptr;
      const long port = std::strtol(value.c_str(), &end, 10);
      if (value.empty() || *end != '\0' || port < 0 || port > 65535) {
        std::cerr << "rths dashboard: --port must be 0 to 65535 (0: any free port), found '" << value << "'\n";
        return 2;
      }
      settings.port = static_cast<int>(port);
    } else if (argument == "--bind" && has_value) {
      settings.bind = arguments[++i];
    } else if (argument == "--allow" && has_value) {
      allowed.push_back(arguments[++i]);
    } else if (argument == "--out" && has_value) {
      settings.out_directory = arguments[++i];
    } else {
      std::cerr << "rths dashboard: unknown option or missing value '" << argument << "'\n"
                << "usage: rths dashboard [--port N] [--bind ADDR] [--allow DIR]... [--out DIR]\n";
      return 2;
    }
  }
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
