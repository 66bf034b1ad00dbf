#pragma once
#include <cstdint>

#include "firmware/core/real.hpp"
#include "firmware/io/dac_scaling.hpp"
// First-order noise shaping of the DAC's rounding (error feedback): each tick's rounding error,
// in counts, is added to the next tick's command before it is rounded. The counts written then
// differ from the exact command by e(k) - e(k-1) instead of e(k): the same white rounding, but
// through 1 - z^-1, which at w is 2 sin(pi w / f_tick) (0.16 at 26 Hz and 1024 Hz). The
// structure's mode, where rounding turns into RTHS error, sees that much less of it; the power
// goes toward the tick's Nyquist band, where the actuator does not follow. The running sum of
// what was written stays within half a count of the running sum of the exact command.
//
// Only a command that reached the DAC as the loop computed it carries an error on: any tick the
// supervisor holds, ramps, limits or replaces the command, the carried error is dropped, so a
// fault path writes exactly the supervisor's command, rounded. The shaped count never leaves the
// counts of the rig's command limit (+-max_command, rounded): there the plain rounding is written
// and nothing is carried on.
namespace rths {

class DacNoiseShaping {
 public:
  void configure(bool enabled, std::int32_t lowest_counts, std::int32_t highest_counts) {
    enabled_ = enabled;
    lowest_counts_ = lowest_counts;
    highest_counts_ = highest_counts;
    carried_counts_ = 0;
  }

  // The count to write for `command`; `carry` is false when the command is not the loop's own.
  std::int32_t to_counts(const DacChannelScaling& scaling, real command, bool carry) {
    const real exact = scaling.exact_counts(command);
    if (!enabled_ || !carry) {
      carried_counts_ = 0;
      return scaling.rounded(exact);
    }
    const real shaped = exact + carried_counts_;
    const std::int32_t counts = scaling.rounded(shaped);
    const real error = shaped - real(counts);
    // Within half a count unless the converter saturated or the command was NaN; outside the
    // limit's counts, or either of those: the plain rounding, nothing carried on.
    if (counts < lowest_counts_ || counts > highest_counts_ || !(error <= real(0.5) && error >= real(-0.5))) {
      carried_counts_ = 0;
      return scaling.rounded(exact);
    }
    carried_counts_ = error;
    return counts;
  }

  real carried_counts() const { return carried_counts_; }

 private:
  bool enabled_ = false;
  std::int32_t lowest_counts_ = 0, highest_counts_ = 0;
  real carried_counts_ = 0;
};

}  // namespace rths
