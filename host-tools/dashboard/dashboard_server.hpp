#pragma once
#include <atomic>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "host-tools/dashboard/allowed_folders.hpp"
#include "host-tools/dashboard/dashboard_run.hpp"
#include "host-tools/dashboard/node_watcher.hpp"

namespace httplib {
class Server;
}
// `rths dashboard`'s web server (cpp-httplib): the page's static files, a JSON API to choose,
// check and control a test, and a server-sent-events stream of its records and status.
//
//   GET  /                       the page (index.html, dashboard.js, dashboard.css, structure.js)
//   GET  /vendor/uPlot.*         uPlot from the npm install (host-tools/dashboard/node_modules)
//   GET  /api/files              test, rig and design files in the allowed folders
//   POST /api/validate           a choice (host-tools/dashboard/test_choice.hpp), read and checked
//   POST /api/run                the same, and it becomes the current run (not yet started)
//   POST /api/run/start|hold|reset|estop|release-estop    the operator's controls
//   POST /api/run/speed          {"speed": N}: times real time, 0 = as fast as the host goes
//   GET  /api/run/status         the run's status
//   GET  /api/run/stream?run=ID  server-sent events: "records", "status", "end"
//   GET  /api/run/history.csv, /api/run/summary.json, /api/run/plot/NAME.png   after the end
//
// What it refuses (each with a JSON {"error": ...}): unknown routes (404), bodies over the
// limit (413), POST bodies that are not JSON (415 for another content type, 400 for bad JSON),
// paths outside the allowed folders (403), a Host header that is not the server's own (403:
// a page of another site cannot reach it through DNS rebinding), too many streams (503).
namespace rths::host {

struct DashboardSettings {
  std::string bind = "127.0.0.1";
  int port = 8080;  // 0: any free port (bind() says which)
  std::vector<std::string> allowed_folders;
  std::string page_directory;    // index.html and its neighbours
  std::string vendor_directory;  // node_modules (uplot/dist inside)
  std::string out_directory = "out/dashboard";
  std::size_t max_body_bytes = 64 * 1024;
  int max_streams = 4;
  std::string node_interface;  // watch the calibration node on this CAN interface from the start ("": not)
};

class DashboardServer {
 public:
  // Reads the page's files; throws std::runtime_error naming a file that is missing.
  explicit DashboardServer(DashboardSettings settings);
  ~DashboardServer();

  // Binds the socket; returns the port, or throws naming the address.
  int bind();
  // Serves until stop() (from another thread or a signal handler's thread).
  void serve();
  void stop();

 private:
  void add_routes();
  std::shared_ptr<DashboardRun> current_run() const;

  DashboardSettings settings_;
  AllowedFolders folders_;
  std::unique_ptr<httplib::Server> server_;
  std::map<std::string, std::pair<std::string, std::string>> static_files_;  // route -> (type, body)
  int port_ = 0;
  mutable std::mutex run_mutex_;
  std::shared_ptr<DashboardRun> run_;
  std::uint64_t next_run_id_ = 1;
  std::atomic<int> streams_{0};
  NodeWatcher node_;
  std::atomic<bool> stopping_{false};
  std::atomic<bool> serving_{false};
};

}  // namespace rths::host
