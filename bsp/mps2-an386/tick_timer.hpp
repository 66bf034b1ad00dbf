#pragma once
#include <cstdint>

#include "bsp/mps2-an386/fractional_period.hpp"
#include "bsp/mps2-an386/mps2_registers.hpp"
#include "firmware/tick/rig_configuration.hpp"
// The tick's interrupt: SysTick on the 25 MHz core clock, one interrupt per tick, with the
// period alternating between two whole counts (24414 and 24415 at 1024 Hz) so that the average
// rate is exactly the rig's tick rate (see fractional_period.hpp). SysTick takes a new reload value at its next wrap,
// so each interrupt programs the period after the one that has just begun.
//
// QEMU work-around (7.2, `-icount shift=0,sleep=off`, the deterministic mode the tests use):
// when the interrupt's deadline is the first timer event after the core enters WFI, QEMU warps
// virtual time to it but wakes the core only at the following timer event, one whole period
// late, so every other tick is lost (measured: 48828 counts between interrupts instead of
// 24414). Any other running timer with an event inside each sleep avoids it, so CMSDK timer 0
// runs alongside at half a tick's period with its interrupt disabled. It changes nothing on
// real hardware; tests/target/ checks the interval between ticks, so a QEMU that behaves
// otherwise is noticed.
namespace rths::target {

class TickTimer {
 public:
  // tick_rate_hz: the exported rig configuration's tick rate (checked by ControlTick::configure).
  // With `companion` false the CMSDK timer 0 is left alone (the FreeRTOS image runs the kernel's
  // tick on it, and its core never sleeps in WFI, so the QEMU work-around is not needed).
  void start(std::uint32_t tick_rate_hz, bool companion = true) {
    periods_ = FractionalPeriod(kBoardClockHz, tick_rate_hz);
    companion_ = companion;
    if (companion_) start_companion();
    register_at(kSysTickControl) = 0;
    register_at(kSysTickReload) = periods_.next() - 1;  // the first period
    register_at(kSysTickCurrent) = 0;                   // any write clears the counter
    register_at(kSysTickControl) = kSysTickEnable | kSysTickInterrupt | kSysTickProcessorClock;
    register_at(kSysTickReload) = periods_.next() - 1;  // taken at the first wrap
  }

  // From the interrupt: the period after the current one. `extra_periods` > 0 makes it that
  // many periods longer (a stalled timer, for the watchdog tests: image_arguments.hpp),
  // the sum of the next periods so that the grid after it is still exact.
  void program_next_period(std::uint32_t extra_periods = 0) {
    std::uint32_t counts = periods_.next();
    for (std::uint32_t i = 0; i < extra_periods; ++i) counts += periods_.next();
    register_at(kSysTickReload) = counts - 1;
  }

  // One period in counts, rounded down (the fractional part is kept by the reload pattern).
  std::uint32_t period_counts() const { return periods_.whole(); }

  void stop() {
    register_at(kSysTickControl) = 0;
    if (companion_) register_at(kTimer0Control) = 0;
    register_at(kInterruptControlState) = kPendSysTickClear;
  }

 private:
  void start_companion() {
    register_at(kTimer0Control) = 0;
    register_at(kTimer0Reload) = periods_.whole() / 2;
    register_at(kTimer0Value) = periods_.whole() / 2;
    register_at(kTimer0Control) = kTimerEnable;  // no interrupt: only its events matter to QEMU
  }

  static constexpr std::uintptr_t kInterruptControlState = 0xE000ED04;  // ICSR
  static constexpr std::uint32_t kPendSysTickClear = 1u << 25;
  FractionalPeriod periods_{kBoardClockHz, kMinTickRateHz};
  bool companion_ = true;
};

// CMSDK timer 1, free-running from 2^32 - 1 downwards at 25 MHz: counts elapsed since start()
// (wraps after 171 s, longer than any run the image makes).
class FreeRunningClock {
 public:
  void start() {
    register_at(kTimer1Control) = 0;
    register_at(kTimer1Reload) = 0xFFFFFFFFu;
    register_at(kTimer1Value) = 0xFFFFFFFFu;
    register_at(kTimer1Control) = kTimerEnable;
  }
  std::uint32_t elapsed() const { return 0xFFFFFFFFu - register_at(kTimer1Value); }
};

}  // namespace rths::target
