#pragma once
#include <cstdint>

#include "bsp/mps2-an386/run_report.hpp"
#include "bsp/mps2-an386/text_line.hpp"
#include "firmware/tick/tick_record.hpp"
// The history around a coefficient switch: the tick records of the kBefore ticks before the
// tick that took a newly published set, that tick, and the kAfter ticks after it, printed as
// "target: switch_record ..." lines once complete (the UML test checks the bumpless switch and
// the new controller's law on them). The tick interrupt fills it; the main loop prints it. One
// window at a time: a switch while one is being filled or printed is counted, not recorded.
namespace rths::target {

class SwitchWindow {
 public:
  static constexpr int kBefore = 8;
  static constexpr int kAfter = 8;

  // From the tick interrupt, after each tick. `switching`: this tick took a new set.
  void add(const TickRecord& record, bool switching, std::uint32_t design_id) {
    if (switching) ++switches_;
    if (state_ == kFilling) {
      window_[filled_++] = record;
      if (filled_ == kBefore + 1 + kAfter) state_ = kComplete;
    } else if (state_ == kIdle && switching && recent_count_ >= kBefore) {
      for (int i = 0; i < kBefore; ++i) window_[i] = recent_[(recent_next_ + i) % kBefore];
      window_[kBefore] = record;
      filled_ = kBefore + 1;
      design_id_ = design_id;
      state_ = kFilling;
    }
    recent_[recent_next_] = record;
    recent_next_ = (recent_next_ + 1) % kBefore;
    if (recent_count_ < kBefore) ++recent_count_;
  }

  // From the main loop.
  void print_completed() {
    if (state_ != kComplete) return;
    TextLine head;
    print_line(head.text("target: switch tick=").unsigned_decimal(window_[kBefore].tick).text(" design_id=0x").hex(design_id_, 8).c_str());
    for (int i = 0; i < kBefore + 1 + kAfter; ++i) {
      TextLine line;
      line.text("target: switch_record tick=").unsigned_decimal(window_[i].tick)
          .text(" desired=").general(window_[i].desired_displacement, 17)
          .text(" command=").general(window_[i].command, 17);
      print_line(line.c_str());
    }
    state_ = kIdle;
  }

  std::uint32_t switches() const { return switches_; }

 private:
  enum State : std::uint32_t { kIdle, kFilling, kComplete };
  TickRecord recent_[kBefore] = {};
  int recent_next_ = 0, recent_count_ = 0;
  TickRecord window_[kBefore + 1 + kAfter] = {};
  int filled_ = 0;
  std::uint32_t design_id_ = 0;
  volatile std::uint32_t state_ = kIdle;
  volatile std::uint32_t switches_ = 0;
};

}  // namespace rths::target
