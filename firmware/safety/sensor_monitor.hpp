#pragma once
#include <cstdint>

#include "drivers/adc/adc_frame.hpp"
#include "firmware/core/real.hpp"
// Validity of one ADC channel (LVDT or load cell), checked every tick from the raw counts and
// the scaled value:
//  - range: the counts sit at (or within a margin of) the converter's end codes: the sensor
//    is beyond its range or its wire is broken, and the value means nothing;
//  - stuck: the counts have not changed for N ticks while the command moved away by at least
//    a set distance from where it was when they last changed (a frozen converter or a
//    disconnected sensor reads a constant; a rig at rest also reads a constant when its noise
//    is below one count, which is why motion is required). The distance is the command's net
//    excursion, not its path length: a feedback controller's command chatters around a
//    quantised, noise-free reading, and that chatter moves no actuator.
//  - noise: an estimate of the white-noise RMS from the second difference of the value,
//    e(k) = v(k) - 2 v(k-1) + v(k-2). For white noise of RMS s, E[e^2] = 6 s^2, while a test
//    signal contributes (w T)^2 times its amplitude, negligible in band (5 Hz: 1e-3). The mean
//    of e^2 is an exponential average over a configured number of ticks (a fixed time, so
//    the reader converts it for the rig's tick rate).
namespace rths {

struct SensorFindings {
  bool out_of_range;
  bool stuck;
  bool noisy;
};

class SensorMonitor {
 public:
  // stuck_ticks = 0 or max_noise_rms = 0 switch that check off.
  void configure(std::int32_t rail_margin_counts, std::uint32_t stuck_ticks, real stuck_travel,
                 real max_noise_rms, std::uint32_t noise_average_ticks) {
    noise_average_weight_ = real(1) / real(noise_average_ticks);
    rail_margin_counts_ = rail_margin_counts;
    stuck_ticks_ = stuck_ticks;
    stuck_travel_ = stuck_travel;
    noise_limit_squared_times_six_ = real(6) * max_noise_rms * max_noise_rms;
    noise_check_on_ = max_noise_rms > real(0);
    reset();
  }

  void reset() {
    samples_seen_ = 0;
    unchanged_ticks_ = 0;
    excursion_while_unchanged_ = real(0);
    motion_when_changed_ = real(0);
    previous_counts_ = 0;
    previous_value_ = real(0);
    older_value_ = real(0);
    mean_square_difference_ = real(0);
  }

  // `motion` is the signal whose travel shows the rig was asked to move (the command).
  SensorFindings update(std::int32_t counts, real value, real motion) {
    SensorFindings findings{};
    const std::int32_t top = (std::int32_t(1) << (kAdcBits - 1)) - 1;
    const std::int32_t bottom = -(std::int32_t(1) << (kAdcBits - 1));
    findings.out_of_range = counts >= top - rail_margin_counts_ || counts <= bottom + rail_margin_counts_;

    if (samples_seen_ > 0 && counts == previous_counts_) {
      ++unchanged_ticks_;
      const real away = motion - motion_when_changed_;
      const real distance = away < 0 ? -away : away;
      if (distance > excursion_while_unchanged_) excursion_while_unchanged_ = distance;
    } else {
      unchanged_ticks_ = 0;
      excursion_while_unchanged_ = real(0);
      motion_when_changed_ = motion;
    }
    findings.stuck =
        stuck_ticks_ > 0 && unchanged_ticks_ >= stuck_ticks_ && excursion_while_unchanged_ >= stuck_travel_;

    if (samples_seen_ >= 2) {
      const real difference = value - real(2) * previous_value_ + older_value_;
      // Exponential average; a non-finite value must not poison it (non_finite catches that).
      if (difference - difference == real(0))
        mean_square_difference_ +=
            (difference * difference - mean_square_difference_) * noise_average_weight_;
    }
    findings.noisy = noise_check_on_ && mean_square_difference_ > noise_limit_squared_times_six_;

    older_value_ = previous_value_;
    previous_value_ = value;
    previous_counts_ = counts;
    if (samples_seen_ < 2) ++samples_seen_;
    return findings;
  }

  // The current noise RMS estimate (for logs and tests): sqrt(mean e^2 / 6), squared here.
  real noise_variance_estimate() const { return mean_square_difference_ / real(6); }

 private:
  std::int32_t rail_margin_counts_ = 0;
  std::uint32_t stuck_ticks_ = 0;
  real stuck_travel_ = 0;
  real noise_limit_squared_times_six_ = 0;
  bool noise_check_on_ = false;
  real noise_average_weight_ = real(1) / real(64);

  std::uint32_t samples_seen_ = 0;
  std::uint32_t unchanged_ticks_ = 0;
  real excursion_while_unchanged_ = 0;  // largest |motion - motion_when_changed_| since then
  real motion_when_changed_ = 0;        // the motion signal on the tick the counts last changed
  std::int32_t previous_counts_ = 0;
  real previous_value_ = 0;
  real older_value_ = 0;
  real mean_square_difference_ = 0;
};

}  // namespace rths
