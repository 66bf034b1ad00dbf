#pragma once
#include <cstdint>
// The QEMU images' arguments, given on the semihosting command line (QEMU:
// -semihosting-config ...,arg=long-tick=2000:120), so that the image under test is the image
// that is shipped: test hooks (timing faults for the board's tick watchdog, a shorter run) and
// the FreeRTOS image's run mode. Without arguments the image runs its exported test unchanged.
// The first word is the program's name, as in C's argv (QEMU gives the -kernel path when no
// arg= is set, so the test scripts give the image's name first): it is skipped.
//   long-tick=K:P   tick K's interrupt lasts P % of a period (busy-waits on the free-running
//                   clock after its work): the timer fires again while it still runs
//   stall=K:S       the timer's event for tick K comes S periods late (the period before it
//                   is programmed S + 1 periods long; SysTick's 24 bits allow S <= 600)
//   ticks=N         run only the first N ticks of the exported test (a shorter run)
//   hold=K          FreeRTOS image: once tick K has run, the transport's far end asks for an
//                   operator hold (through the supervisor task's operator queue)
//   stress          FreeRTOS image: the communication task activates coefficient sets over and
//                   over through its transport, with malformed and oversized frames between
//                   (bsp/rtos/scripted_xcp_master.hpp); without it, the transport carries
//                   status polls only and the test's coefficients never change
// The same faults as the host emulation's TimingFaults (bsp/host-emu/lockstep_emulation.hpp).
namespace rths::target {

struct ImageArguments {
  static constexpr std::uint32_t kNone = 0xFFFFFFFFu;
  std::uint32_t long_tick = kNone;
  std::uint32_t long_tick_percent = 0;
  std::uint32_t stalled_tick = kNone;
  std::uint32_t stall_periods = 0;
  std::uint32_t ticks = kNone;  // kNone: the test's own count
  bool stress = false;
  std::uint32_t hold_tick = kNone;

  // Extra periods to program in the interrupt of tick `index` (which sets the period two ticks
  // ahead: see TickTimer::program_next_period).
  std::uint32_t extra_periods_programmed_at(std::uint32_t index) const {
    return stalled_tick != kNone && stalled_tick >= 2 && index == stalled_tick - 2 ? stall_periods : 0;
  }
};

namespace injection_detail {
inline bool starts_with(const char* text, const char* prefix, const char*& rest) {
  while (*prefix != '\0')
    if (*text++ != *prefix++) return false;
  rest = text;
  return true;
}
inline bool number(const char*& text, std::uint32_t& value) {
  if (*text < '0' || *text > '9') return false;
  std::uint64_t v = 0;
  while (*text >= '0' && *text <= '9') {
    v = v * 10 + std::uint64_t(*text++ - '0');
    if (v > 0xFFFFFFFEu) return false;
  }
  value = std::uint32_t(v);
  return true;
}
}  // namespace injection_detail

// Parses the command line; false (and `problem` says which word) for anything it does not know.
inline bool parse_image_arguments(const char* line, ImageArguments& out, const char*& problem) {
  using namespace injection_detail;
  out = ImageArguments{};
  problem = nullptr;
  const char* p = line;
  while (*p == ' ') ++p;
  while (*p != ' ' && *p != '\0') ++p;  // the program's name
  while (*p != '\0') {
    while (*p == ' ') ++p;
    if (*p == '\0') break;
    const char* word = p;
    const char* rest = nullptr;
    bool ok = false;
    if (starts_with(p, "long-tick=", rest)) {
      ok = number(rest, out.long_tick) && *rest++ == ':' && number(rest, out.long_tick_percent);
    } else if (starts_with(p, "stall=", rest)) {
      ok = number(rest, out.stalled_tick) && *rest++ == ':' && number(rest, out.stall_periods) &&
           out.stall_periods <= 600 && out.stalled_tick >= 2;
    } else if (starts_with(p, "ticks=", rest)) {
      ok = number(rest, out.ticks);
    } else if (starts_with(p, "hold=", rest)) {
      ok = number(rest, out.hold_tick);
    } else if (starts_with(p, "stress", rest)) {
      ok = out.stress = true;
    }
    if (!ok || (*rest != ' ' && *rest != '\0')) {
      problem = word;
      return false;
    }
    p = rest;
  }
  return true;
}

}  // namespace rths::target
