#pragma once
#include <cstdint>
// A loop held in a limit cycle by the command rate limiter (issue 14, session 14): the
// supervisor's `divergence` cause beside the substructure's growth.
//
// The rate limiter bounds every step written, so a loop mode that leaves the unit circle (an RTHS
// test beyond its stability limit) does not grow without end: it settles into a triangle wave
// at the rate limit, the actuator driven back and forth at the limit's speed, and no other check
// sees it (on the physical rig model at 29 Hz, past the thesis design's 28.8 Hz limit: the
// request beyond the limit on nearly every tick, NRMS RTHS error 0.33, peak error below twice
// the reference peak). The signature is the request beyond the rate limit on most ticks, on
// alternating sides. Sensor noise clips a few per cent of the ticks, on either side; a large
// step, or the take-up after hold -> running, clips every tick, but on one side.
//
// The measure: a score that gains 3 on a clipped tick and loses 1 on any other (so it grows
// while more than a quarter of the ticks clip), and the number of times the clipped side changed
// since the score was last zero. The oscillation is found when the score reaches twice a window
// of 1/8 s (128 ticks at 1024 Hz; reached after 86 ticks when every tick clips, after about 300
// when 46 % do, as at 29 Hz above) with at least two side changes. The window is long enough
// that a noisy LVDT, which also makes the command chatter at the limit, is named by the sensor
// noise check first (within 64 ticks at twice its limit).
namespace rths {

class RateLimitOscillation {
 public:
  static constexpr std::uint32_t kWindowsPerSecond = 8;  // the window: 1/8 s in ticks

  void configure(std::uint32_t persistence_ticks) {
    threshold_ = 2 * (persistence_ticks > 0 ? persistence_ticks : 1);
    reset();
  }

  void reset() {
    score_ = 0;
    side_changes_ = 0;
    last_side_ = 0;
  }

  // One running tick. `side`: +1 when the request was beyond the rate limit above the last
  // command, -1 below it, 0 when it was within the limit. True while the oscillation is found.
  bool update(int side) {
    if (side != 0) {
      // The cap keeps the score from outlasting the clipping: one tick within the limit takes it
      // below the threshold again.
      score_ = score_ + 3 > threshold_ ? threshold_ : score_ + 3;
      if (last_side_ != 0 && side != last_side_ && side_changes_ < 2) ++side_changes_;
      last_side_ = side;
    } else if (score_ > 0) {
      --score_;
      if (score_ == 0) reset();
    }
    return score_ >= threshold_ && side_changes_ >= 2;
  }

 private:
  std::uint32_t threshold_ = 2;
  std::uint32_t score_ = 0;
  std::uint32_t side_changes_ = 0;
  int last_side_ = 0;
};

}  // namespace rths
