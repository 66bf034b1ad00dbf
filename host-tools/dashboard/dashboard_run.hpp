#pragma once
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "host-tools/config/test_file.hpp"
#include "host-tools/run/rths_test_run.hpp"
// One test on the dashboard: the same SteppableTestRun as `rths run`, stepped by a thread of
// its own against the wall clock (real time, N times faster, or as fast as the host goes), with
// the operator's controls applied between pieces at a tick boundary, and every tick's record
// published for the page's streams. At the end it writes what `rths run` writes (history CSV,
// summary, plots, report) into its output folder.
//
// Pacing is by pieces: the thread wakes every 1/64 s of wall time and runs every tick that is
// due by then. The emulation is lockstep (what a tick computes does not depend on when it
// runs), so this changes only when the page sees a tick, at most 1/64 s late; a command from
// the page acts at the next piece's first tick.
namespace rths::host {

// What the page plots of one tick k (the columns of history.csv that it needs).
struct StreamRecord {
  double reference;     // x_ref(k), the whole structure solved without partition
  double desired;       // x_d(k) = x(k), the partitioned structure's displacement
  double measured;      // x_m(k), LVDT
  double force;         // f_m(k), load cell
  double command;       // x_c(k) written to the DAC
  std::uint8_t safety_state;
};

class DashboardRun {
 public:
  // Throws std::runtime_error when the firmware refuses the configuration.
  DashboardRun(std::unique_ptr<TestSetup> setup, std::string out_directory, std::uint64_t id);
  ~DashboardRun();
  DashboardRun(const DashboardRun&) = delete;
  DashboardRun& operator=(const DashboardRun&) = delete;

  // The operator's controls (any thread). Start begins or resumes the ticks and brings the
  // supervisor to running through its commands (arm from safe, then start; start from hold);
  // the supervisor's answer is in the status. Speed: times real time, 0 = as fast as it goes.
  void start();
  void hold();
  void reset();
  void emergency_stop(bool open);
  void set_speed(double factor);

  std::uint64_t id() const { return id_; }
  const TestSetup& setup() const { return *setup_; }
  const std::string& out_directory() const { return out_directory_; }
  // The status as the page shows it, and a number that changes whenever it does.
  nlohmann::json status() const;
  std::uint64_t status_version() const;
  // Records published so far; records below this count never change again.
  std::size_t published() const { return published_.load(std::memory_order_acquire); }
  const StreamRecord& record(std::size_t k) const { return records_[k]; }
  // A multi-storey structure: storey j's numerical displacement x_j(k) of a published tick k
  // (0 storeys for one DOF, whose displacement is the record's `desired`).
  int storeys() const { return storeys_.empty() ? 0 : setup_->structure.dofs; }
  double storey_displacement(std::size_t k, int storey) const {
    return storeys_[k * std::size_t(setup_->structure.dofs) + std::size_t(storey)];
  }
  // True once the run has ended and its files are written (or failed to be: see status).
  bool outputs_done() const { return outputs_done_.load(std::memory_order_acquire); }
  // Waits until more than `cursor` records are published, the status version differs from
  // `version`, or `timeout` passes.
  void wait_for_news(std::size_t cursor, std::uint64_t version, std::chrono::milliseconds timeout) const;

 private:
  enum class Control { start, hold, reset, emergency_stop_open, emergency_stop_closed, speed };
  struct Request {
    Control control;
    double speed;
  };
  void queue(Request request);
  void loop();
  void apply(const Request& request);
  void publish();
  void end_run();
  // Stores the status if it changed and wakes the streams; with `outputs_now_done`, also says
  // outputs_done() in the same critical section.
  void store_status(bool outputs_now_done = false);
  nlohmann::json make_status() const;

  std::unique_ptr<TestSetup> setup_;
  std::string out_directory_;
  std::uint64_t id_;
  SteppableTestRun run_;
  std::vector<StreamRecord> records_;  // sized once to every tick: never reallocated
  std::vector<float> storeys_;         // the same, dofs per tick, for more than one storey
  std::atomic<std::size_t> published_{0};
  std::atomic<bool> outputs_done_{false};

  // Run thread only.
  bool paced_ = false;
  bool start_after_arm_ = false;
  double speed_ = 1.0;
  std::uint32_t base_tick_ = 0;
  std::chrono::steady_clock::time_point base_time_{};
  std::int64_t lag_ticks_ = 0;
  std::vector<std::string> plots_;
  nlohmann::json summary_;
  std::string output_error_;
  bool outputs_written_ = false;

  mutable std::mutex mutex_;
  mutable std::condition_variable wake_;   // the run thread: a request or quit
  mutable std::condition_variable news_;   // the streams: records or status
  std::vector<Request> requests_;
  bool quit_ = false;
  nlohmann::json status_;
  std::uint64_t status_version_ = 0;
  std::thread thread_;
};

}  // namespace rths::host
