#include "host-tools/dashboard/node_watcher.hpp"

#include <chrono>
#include <exception>
#include <memory>
#include <string>

#include "host-tools/upload/can_port.hpp"
#include "host-tools/upload/node_status.hpp"
#include "host-tools/upload/xcp_master.hpp"

namespace rths::host {
namespace {

constexpr std::chrono::milliseconds kPeriod{1000};

// Frames on the command identifier that arrived since the last call: another master's, when
// this watcher has not been reading in between (its own are drained after each read).
int commands_heard(CanPort& sniffer) {
  int count = 0;
  CanFrame frame;
  while (sniffer.receive(frame, 0)) ++count;
  return count;
}

}  // namespace

NodeWatcher::~NodeWatcher() { stop(); }

void NodeWatcher::watch(const CanOptions& options) {
  std::lock_guard<std::mutex> control(control_);
  stop_watching();
  std::lock_guard<std::mutex> lock(mutex_);
  quit_ = false;
  state_ = {{"watching", true}, {"interface", options.interface}, {"ok", false}, {"error", "not read yet"},
            {"reads", 0},       {"failures", 0},                  {"deferred", 0}, {"last_answer_age_s", nullptr},
            {"node", nullptr}};
  thread_ = std::thread([this, options] { loop(options); });
}

void NodeWatcher::stop() {
  std::lock_guard<std::mutex> control(control_);
  stop_watching();
}

void NodeWatcher::stop_watching() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    quit_ = true;
  }
  wake_.notify_all();
  if (thread_.joinable()) thread_.join();
  std::lock_guard<std::mutex> lock(mutex_);
  state_["watching"] = false;
}

nlohmann::json NodeWatcher::state() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return state_;
}

void NodeWatcher::loop(CanOptions options) {
  // A watcher gives up a read quickly: the next one follows within a second.
  options.retries = 1;
  options.total_timeout_s = 3;
  using Clock = std::chrono::steady_clock;
  Clock::time_point last_answer{};
  bool answered = false;
  std::unique_ptr<CanPort> sniffer;
  for (;;) {
    std::string error;
    bool deferred = false;
    nlohmann::json node;
    try {
      if (!sniffer)
        sniffer = open_socketcan_port(options.interface, options.identifiers.command_id, options.identifiers.extended,
                                      options.format.fd);
      if (commands_heard(*sniffer) > 0) {
        deferred = true;
      } else {
        node = node_state_json(read_node_state(options));
        commands_heard(*sniffer);  // our own commands of this read
      }
    } catch (const std::exception& failure) {
      error = failure.what();
      if (sniffer) commands_heard(*sniffer);
    }
    {
      std::unique_lock<std::mutex> lock(mutex_);
      const Clock::time_point now = Clock::now();
      if (deferred) {
        state_["deferred"] = state_["deferred"].get<int>() + 1;
        state_["error"] = "another master is talking to the node: not reading (a CONNECT would end its session)";
        state_["ok"] = false;
      } else if (error.empty()) {
        state_["reads"] = state_["reads"].get<int>() + 1;
        state_["node"] = node;
        state_["ok"] = true;
        state_["error"] = "";
        last_answer = now;
        answered = true;
      } else {
        state_["failures"] = state_["failures"].get<int>() + 1;
        state_["ok"] = false;
        state_["error"] = error;
      }
      if (answered) state_["last_answer_age_s"] = std::chrono::duration<double>(now - last_answer).count();
      if (wake_.wait_for(lock, kPeriod, [this] { return quit_; })) return;
    }
  }
}

}  // namespace rths::host
