#pragma once
#include <cstdint>

#include "bsp/mps2-an386/fractional_period.hpp"
// The tick's interrupt on the Armv8-A generic timer: the EL1 physical timer (CNTP) compared
// against the system counter (CNTPCT_EL0, CNTFRQ_EL0 Hz: 62.5 MHz on QEMU 7.2). The compare
// value is absolute: each interrupt adds the next period to the previous deadline, so a late
// interrupt never shifts the grid (unlike a reload of the down-counting CNTP_TVAL). The periods
// alternate between two whole counts so that the average rate is exactly the rig's tick rate
// (fractional_period.hpp; 61035 and 61036 counts at 1024 Hz). The counter itself is the
// free-running clock the tick's time stamps are taken on.
namespace rths::target {

inline std::uint64_t counter_now() {
  std::uint64_t value;
  asm volatile("isb\n\tmrs %0, cntpct_el0" : "=r"(value)::"memory");
  return value;
}

inline std::uint32_t counter_frequency_hz() {
  std::uint64_t value;
  asm volatile("mrs %0, cntfrq_el0" : "=r"(value));
  return static_cast<std::uint32_t>(value);
}

class GenericTickTimer {
 public:
  void start(std::uint32_t tick_rate_hz) {
    clock_hz_ = counter_frequency_hz();
    periods_ = FractionalPeriod(clock_hz_, tick_rate_hz);
    deadline_ = counter_now() + periods_.next();
    write_compare(deadline_);
    asm volatile("msr cntp_ctl_el0, %0\n\tisb" ::"r"(std::uint64_t(kEnable)));  // enabled, not masked
  }

  // From the interrupt: the deadline of the next tick, `extra_periods` periods later still (a
  // stalled timer, for watchdog tests). Also clears the condition (the compare value moves past now).
  void program_next_period(std::uint32_t extra_periods = 0) {
    deadline_ += periods_.next();
    for (std::uint32_t i = 0; i < extra_periods; ++i) deadline_ += periods_.next();
    write_compare(deadline_);
  }

  void stop() { asm volatile("msr cntp_ctl_el0, %0\n\tisb" ::"r"(std::uint64_t(kMask))); }

  std::uint32_t clock_hz() const { return clock_hz_; }
  std::uint32_t period_counts() const { return periods_.whole(); }
  // The deadline the current tick was due at (before program_next_period moved it on).
  std::uint64_t deadline() const { return deadline_; }

 private:
  static void write_compare(std::uint64_t value) { asm volatile("msr cntp_cval_el0, %0\n\tisb" ::"r"(value)); }
  static constexpr std::uint32_t kEnable = 1;
  static constexpr std::uint32_t kMask = 2;
  FractionalPeriod periods_{62500000, 1024};
  std::uint64_t deadline_ = 0;
  std::uint32_t clock_hz_ = 0;
};

}  // namespace rths::target
