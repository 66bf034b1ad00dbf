#pragma once
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <nlohmann/json.hpp>
#include <thread>

#include "host-tools/upload/can_options.hpp"
// The dashboard's view of a calibration node over CAN (`rths node`, or a target with the XCP
// slave): every second it reads what `rths status` reads (identity, active set, state) and keeps
// the newest answer for the page.
//
// XCP has one master at a time: a CONNECT during another master's session ends that session
// (an `rths upload` in progress stops with exit 6). So the watcher also listens to the command
// identifier, and while another master has sent commands within the last period it does not
// read, and says so. What remains is a window of a few milliseconds between that check and its
// own CONNECT, and a session another master holds without sending anything (docs/dashboard.md).
namespace rths::host {

class NodeWatcher {
 public:
  NodeWatcher() = default;
  ~NodeWatcher();
  NodeWatcher(const NodeWatcher&) = delete;
  NodeWatcher& operator=(const NodeWatcher&) = delete;

  // Starts watching (stops watching another node first). The options are checked already
  // (resolve_can_options); an interface that cannot be opened shows as an error in state().
  void watch(const CanOptions& options);
  void stop();
  // {"watching", "interface", "ok", "error", "reads", "failures", "deferred", "last_answer_age_s",
  //  "node": what `rths status --json` prints (the newest answer; null before the first)}
  nlohmann::json state() const;

 private:
  void loop(CanOptions options);

  void stop_watching();  // with control_ held

  // watch() and stop() one at a time (two pages may ask at once): a second thread must never
  // be started over a running one.
  std::mutex control_;
  mutable std::mutex mutex_;  // state_ and quit_
  std::condition_variable wake_;
  std::thread thread_;
  bool quit_ = false;
  nlohmann::json state_ = {{"watching", false}};
};

}  // namespace rths::host
