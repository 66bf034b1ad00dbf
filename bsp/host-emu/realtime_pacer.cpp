#include "bsp/host-emu/realtime_pacer.hpp"

#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>
#include <time.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

namespace rths {
namespace {

std::int64_t monotonic_now_ns() {
  timespec now{};
  clock_gettime(CLOCK_MONOTONIC, &now);
  return std::int64_t(now.tv_sec) * kNanosecondsPerSecond + now.tv_nsec;
}

timespec to_timespec(std::int64_t ns) {
  timespec result{};
  result.tv_sec = static_cast<time_t>(ns / kNanosecondsPerSecond);
  result.tv_nsec = static_cast<long>(ns % kNanosecondsPerSecond);
  return result;
}

int histogram_bin(std::int64_t lateness_ns) {
  for (int bin = 0; bin < kLatenessBins - 1; ++bin)
    if (lateness_ns < kLatenessBinUpperMicroseconds[bin] * 1000) return bin;
  return kLatenessBins - 1;
}

}  // namespace

std::int64_t RealtimePacer::schedule_offset_ns(std::uint64_t tick, std::uint32_t tick_rate_hz) {
  // Whole seconds and the remainder separately: tick * 1e9 would overflow 64 bits after 18e9
  // ticks; this form is exact for every k.
  const std::uint64_t seconds = tick / tick_rate_hz;
  const std::uint64_t remainder = tick % tick_rate_hz;
  return std::int64_t(seconds) * kNanosecondsPerSecond +
         std::int64_t(remainder * std::uint64_t(kNanosecondsPerSecond) / tick_rate_hz);
}

std::int64_t RealtimePacer::now_ns() { return monotonic_now_ns(); }

PacerStartReport RealtimePacer::start() {
  report_ = {};
  if (settings_.tick_rate_hz == 0) {
    report_.problems = "tick rate must be positive";
    return report_;
  }
  if (settings_.fifo_priority != 0) {
    const int lowest = sched_get_priority_min(SCHED_FIFO), highest = sched_get_priority_max(SCHED_FIFO);
    if (settings_.fifo_priority < lowest || settings_.fifo_priority > highest) {
      report_.problems = "SCHED_FIFO priority " + std::to_string(settings_.fifo_priority) + " is outside " +
                         std::to_string(lowest) + ".." + std::to_string(highest);
      return report_;  // a configuration mistake, never run degraded because of it
    }
    sched_param previous{};
    int policy = 0;
    pthread_getschedparam(pthread_self(), &policy, &previous);
    sched_param wanted{};
    wanted.sched_priority = settings_.fifo_priority;
    const int error = pthread_setschedparam(pthread_self(), SCHED_FIFO, &wanted);
    if (error == 0) {
      report_.realtime_scheduling = true;
      changed_scheduling_ = true;
      previous_policy_ = policy;
      previous_priority_ = previous.sched_priority;
    } else {
      report_.problems += "SCHED_FIFO priority " + std::to_string(settings_.fifo_priority) +
                          " refused: " + std::strerror(error) +
                          (error == EPERM ? " (needs root, CAP_SYS_NICE or an RLIMIT_RTPRIO allowance)" : "") + "; ";
    }
  }
  if (settings_.lock_memory) {
    if (mlockall(MCL_CURRENT | MCL_FUTURE) == 0) {
      report_.memory_locked = true;
      locked_memory_ = true;
    } else {
      const int error = errno;
      report_.problems += std::string("mlockall(MCL_CURRENT | MCL_FUTURE) refused: ") + std::strerror(error) +
                          (error == ENOMEM || error == EPERM ? " (RLIMIT_MEMLOCK too small, or no CAP_IPC_LOCK)" : "") +
                          "; ";
    }
  }
  const bool granted = (settings_.fifo_priority == 0 || report_.realtime_scheduling) &&
                       (!settings_.lock_memory || report_.memory_locked);
  report_.started = granted || settings_.allow_degraded;
  if (!report_.started) stop();  // give back whatever was granted: nothing half-applied
  return report_;
}

void RealtimePacer::begin_schedule() {
  statistics_ = {};
  t0_ns_ = monotonic_now_ns() + schedule_offset_ns(1, settings_.tick_rate_hz);
  scheduled_ = true;
}

void RealtimePacer::wait_for_tick(std::uint64_t tick) {
  if (!scheduled_) begin_schedule();
  if (settings_.before_wait != nullptr) settings_.before_wait(tick, settings_.before_wait_context);
  const std::int64_t due = t0_ns_ + schedule_offset_ns(tick, settings_.tick_rate_hz);
  if (monotonic_now_ns() > due) {
    ++statistics_.overruns;
  } else {
    const timespec deadline = to_timespec(due);
    while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &deadline, nullptr) == EINTR) {
    }
  }
  const std::int64_t lateness = monotonic_now_ns() - due;
  if (statistics_.ticks == 0 || lateness < statistics_.min_lateness_ns) statistics_.min_lateness_ns = lateness;
  if (statistics_.ticks == 0 || lateness > statistics_.max_lateness_ns) statistics_.max_lateness_ns = lateness;
  statistics_.total_lateness_ns += lateness;
  ++statistics_.histogram[histogram_bin(lateness)];
  ++statistics_.ticks;
}

void RealtimePacer::stop() {
  if (changed_scheduling_) {
    sched_param previous{};
    previous.sched_priority = previous_priority_;
    pthread_setschedparam(pthread_self(), previous_policy_, &previous);
    changed_scheduling_ = false;
  }
  if (locked_memory_) {
    munlockall();
    locked_memory_ = false;
  }
}

std::string RealtimePacer::describe() const {
  char line[256];
  std::string text;
  std::snprintf(line, sizeof line, "pacing: %u Hz, SCHED_FIFO %s, memory %s\n", settings_.tick_rate_hz,
                report_.realtime_scheduling ? ("priority " + std::to_string(settings_.fifo_priority)).c_str()
                                            : "not in effect",
                report_.memory_locked ? "locked" : "not locked");
  text += line;
  if (!report_.problems.empty()) text += "pacing problems: " + report_.problems + "\n";
  const PacingStatistics& s = statistics_;
  std::snprintf(line, sizeof line,
                "pacing: %llu ticks, %llu overruns, wake-up lateness min %.1f us, mean %.1f us, max %.1f us\n",
                static_cast<unsigned long long>(s.ticks), static_cast<unsigned long long>(s.overruns),
                s.min_lateness_ns / 1e3, s.mean_lateness_ns() / 1e3, s.max_lateness_ns / 1e3);
  text += line;
  text += "pacing: lateness histogram (us):";
  for (int bin = 0; bin < kLatenessBins; ++bin) {
    if (bin < kLatenessBins - 1)
      std::snprintf(line, sizeof line, " <%lld:%llu", static_cast<long long>(kLatenessBinUpperMicroseconds[bin]),
                    static_cast<unsigned long long>(s.histogram[bin]));
    else
      std::snprintf(line, sizeof line, " >=%lld:%llu",
                    static_cast<long long>(kLatenessBinUpperMicroseconds[kLatenessBins - 2]),
                    static_cast<unsigned long long>(s.histogram[bin]));
    text += line;
  }
  text += "\n";
  return text;
}

}  // namespace rths
