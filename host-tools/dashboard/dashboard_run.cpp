#include "host-tools/dashboard/dashboard_run.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>

namespace rths::host {
namespace {

using Clock = std::chrono::steady_clock;

// The pacing piece: the run thread wakes this often.
constexpr std::chrono::microseconds kPiece(15625);  // 1/64 s
// As fast as the host goes: run for this long between looks at the controls.
constexpr std::chrono::milliseconds kFreeRunSlice(20);
// A paced run that has fallen this far behind its schedule (a slow host) does not try to catch
// up in one piece: the page would see a burst and the controls wait for it.
constexpr std::uint32_t kMaxTicksPerPiece = 1u << 16;

nlohmann::json cause_names(std::uint32_t mask) {
  nlohmann::json names = nlohmann::json::array();
  for (int i = 1; i < kTripCauseCount; ++i)
    if (mask & (std::uint32_t(1) << i)) names.push_back(cause_name(static_cast<TripCause>(i)));
  return names;
}

// A multi-storey structure's drawing needs every storey's displacement, which the tick records
// (the actuated DOF only) do not carry.
TestRunOptions options_for(const TestSetup& setup) {
  TestRunOptions options;
  options.keep_storey_history = setup.structure.dofs > 1;
  return options;
}

}  // namespace

DashboardRun::DashboardRun(std::unique_ptr<TestSetup> setup, std::string out_directory, std::uint64_t id)
    : setup_(std::move(setup)),
      out_directory_(std::move(out_directory)),
      id_(id),
      run_(*setup_, options_for(*setup_)),
      records_(setup_->ticks),
      storeys_(setup_->structure.dofs > 1 ? std::size_t(setup_->ticks) * std::size_t(setup_->structure.dofs) : 0) {
  status_ = make_status();
  thread_ = std::thread([this] { loop(); });
}

DashboardRun::~DashboardRun() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    quit_ = true;
  }
  wake_.notify_all();
  thread_.join();
}

void DashboardRun::queue(Request request) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    requests_.push_back(request);
  }
  wake_.notify_all();
}

void DashboardRun::start() { queue({Control::start, 0}); }
void DashboardRun::hold() { queue({Control::hold, 0}); }
void DashboardRun::reset() { queue({Control::reset, 0}); }
void DashboardRun::emergency_stop(bool open) {
  queue({open ? Control::emergency_stop_open : Control::emergency_stop_closed, 0});
}
void DashboardRun::set_speed(double factor) { queue({Control::speed, factor}); }

nlohmann::json DashboardRun::status() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return status_;
}

std::uint64_t DashboardRun::status_version() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return status_version_;
}

void DashboardRun::wait_for_news(std::size_t cursor, std::uint64_t version, std::chrono::milliseconds timeout) const {
  std::unique_lock<std::mutex> lock(mutex_);
  news_.wait_for(lock, timeout, [&] { return quit_ || published() > cursor || status_version_ != version; });
}

void DashboardRun::apply(const Request& request) {
  const SafetyState state = run_.safety().state();
  switch (request.control) {
    case Control::start:
      if (!paced_) {
        paced_ = true;
        base_tick_ = run_.ticks_run();
        base_time_ = Clock::now();
      }
      // Through the supervisor: from safe it must be armed first (start acts from armed or
      // hold); anything else, tripped included, is the supervisor's to accept or refuse.
      if (state == SafetyState::safe) {
        run_.request_safety(SafetyCommand::arm);
        start_after_arm_ = true;
      } else if (state != SafetyState::running) {
        run_.request_safety(SafetyCommand::start);
      }
      break;
    case Control::hold:
      run_.request_safety(SafetyCommand::hold);
      break;
    case Control::reset:
      run_.request_safety(SafetyCommand::reset);
      break;
    case Control::emergency_stop_open:
      run_.set_emergency_stop(true);
      break;
    case Control::emergency_stop_closed:
      run_.set_emergency_stop(false);
      break;
    case Control::speed:
      speed_ = request.speed;
      base_tick_ = run_.ticks_run();
      base_time_ = Clock::now();
      break;
  }
}

void DashboardRun::publish() {
  const std::size_t count = run_.ticks_run();
  const std::vector<TickRecord>& history = run_.history();
  for (std::size_t k = published_.load(std::memory_order_relaxed); k < count; ++k) {
    const TickRecord& r = history[k];
    records_[k] = {run_.reference()[k],         run_.rths_displacement(k), double(r.measured_displacement),
                   double(r.measured_force),    double(r.command),         static_cast<std::uint8_t>(r.safety_state)};
    if (!storeys_.empty())
      for (int j = 0; j < run_.storeys(); ++j)
        storeys_[k * std::size_t(run_.storeys()) + std::size_t(j)] = float(run_.storey_displacement(k, j));
  }
  published_.store(count, std::memory_order_release);
}

void DashboardRun::store_status(bool outputs_now_done) {
  nlohmann::json status = make_status();
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (status != status_) {
      status_ = std::move(status);
      ++status_version_;
    }
    // In the same critical section as the status that carries the outputs: whoever reads that
    // status (a stream, then the page asking for a plot) finds outputs_done() already true, and
    // whoever sees outputs_done() finds that status. Set after the lock, a preempted run thread
    // left a window in which the page's plot requests were refused with 409 (seen in CI).
    if (outputs_now_done) outputs_done_.store(true, std::memory_order_release);
  }
  news_.notify_all();
}

void DashboardRun::end_run() {
  // Every tick and "finished" first: the plots take gnuplot a while.
  lag_ticks_ = 0;
  publish();
  store_status();
  const TestOutcome outcome = run_.finish();
  try {
    for (const std::string& path : write_test_outputs(*setup_, outcome, out_directory_, true))
      plots_.push_back(std::filesystem::path(path).filename().string());
    std::ifstream summary(out_directory_ + "/summary.json");
    summary_ = nlohmann::json::parse(summary, nullptr, false);
  } catch (const std::exception& error) {
    output_error_ = error.what();
  }
  outputs_written_ = true;
  store_status(true);
}

void DashboardRun::loop() {
  for (;;) {
    std::vector<Request> requests;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      const bool running = paced_ && !run_.finished();
      wake_.wait_for(lock, running ? std::chrono::duration_cast<Clock::duration>(kPiece) : std::chrono::seconds(1),
                     [this] { return quit_ || !requests_.empty(); });
      if (quit_) break;
      requests.swap(requests_);
    }
    for (const Request& request : requests) apply(request);
    if (paced_ && !run_.finished()) {
      if (start_after_arm_) {
        // The arm acts in this tick; start is queued for the next.
        run_.step(1);
        start_after_arm_ = false;
        if (run_.safety().state() == SafetyState::armed) run_.request_safety(SafetyCommand::start);
      }
      if (speed_ <= 0) {
        const Clock::time_point until = Clock::now() + kFreeRunSlice;
        while (!run_.finished() && Clock::now() < until) run_.step(1024);
        lag_ticks_ = 0;
      } else {
        const double elapsed = std::chrono::duration<double>(Clock::now() - base_time_).count();
        const double due = double(base_tick_) + std::floor(elapsed * double(setup_->rate_hz()) * speed_);
        const double behind = due - double(run_.ticks_run());
        if (behind > 0) run_.step(static_cast<std::uint32_t>(std::min<double>(behind, kMaxTicksPerPiece)));
        lag_ticks_ = static_cast<std::int64_t>(std::max(0.0, due - double(run_.ticks_run())));
      }
      publish();
    }
    if (run_.finished() && !outputs_written_) end_run();
    store_status();
  }
  news_.notify_all();
}

nlohmann::json DashboardRun::make_status() const {
  const SafetySupervisor& safety = run_.safety();
  const InterlockOutputs& outputs = run_.interlock_outputs();
  nlohmann::json status = {
      {"run", id_},
      {"name", setup_->name},
      {"tick", run_.ticks_run()},
      {"ticks", setup_->ticks},
      {"tick_rate_hz", setup_->rate_hz()},
      {"speed", speed_},
      {"paced", paced_},
      {"finished", run_.finished()},
      {"lag_ticks", lag_ticks_},
      {"safety",
       {{"state", state_name(safety.state())},
        {"first_cause", cause_name(safety.cause())},
        {"latched", cause_names(safety.latched_causes())},
        {"active", cause_names(safety.active_causes())},
        {"last_command_result", command_result_name(safety.last_command_result())},
        {"command", double(safety.last_command())},
        {"safe_position", safety.limits().safe_position},
        {"program_hold", outputs.program_hold},
        {"hydraulics_off", outputs.hydraulics_off},
        {"emergency_stop", run_.emergency_stop()}}},
  };
  if (outputs_written_) {
    status["outputs"] = {{"plots", plots_}, {"summary", summary_}, {"error", output_error_}};
  }
  return status;
}

}  // namespace rths::host
