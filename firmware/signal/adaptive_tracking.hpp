#pragma once
#include <cstdint>

#include "firmware/coefficients/coefficient_image.hpp"
#include "firmware/core/real.hpp"
// Adaptive amplitude and lead correction of the reference (issue 14): the part of the tracking
// path that follows the plant actually present.
//
// The image is designed so that the measured displacement reaches the desired one one tick
// later: x_m(k+1) = x_d(k+1), given at tick k. The feedback alone leaves that loop 3 % low and
// 0.6 ms early on the design's plant, and on another plant (the SC6000 gain changed, a stiffer
// specimen) it is g e^(-j w delta) with other g and delta; the RTHS loop sees a lag as negative
// damping. This stage corrects the reference before the controller with two parameters,
//
//     r(k) = amplitude * x_d(k+1) + lead * (x_d(k+1) - x_d(k))        (lead in ticks).
//
// It identifies the tracking loop as it runs, as the two-parameter model
//
//     x_m(k) = g0 r(k-1) + g1 (r(k-1) - r(k-2))
//
// (g0 = 1, g1 = 0: exactly one tick), by a normalised gradient step on that model's prediction
// error every tick, and applies the model's first-order inverse, amplitude = 1 / g0 and
// lead = -g1 / g0^2. The regressors are references the stage computed itself: clean, and the
// model is of the actuator loop alone, so the fit is a plain regression whatever the RTHS loop
// around it does. (Adapting amplitude and lead directly on the tracking error x_d - x_m, tried
// first, is a gradient through the whole RTHS loop: near the coupled mode its phase turns past
// 90 degrees, and at 20 Hz the lead ran the wrong way, to its bound.) Each parameter's step is
// normalised by its own regressor's running power: a signal and its first difference are nearly
// orthogonal, so both converge at about 2^-gain_exponent per tick whatever the amplitude. The
// fit weights frequencies as the signal does; a fit weighted towards the structure's mode (the
// model differenced and low-passed on both sides) was tried and lost more at 1-5 Hz than it
// gained at 15-20 Hz, and made the 3-tap reference path unstable at 1-5 Hz.
//
// Bounded and supervised:
//   - amplitude stays in 1 +- amplitude_bound_percent / 100 and lead in +- lead_bound_sixteenths
//     / 16 tick: a wrong plant can push them to a bound, never past it;
//   - no step while the command is altered (rate- or magnitude-limited, held, tripped): the
//     plant then did not see what the reference asked for;
//   - no step while the sensor noise moves the loop about as much as the test: the RTHS loop
//     feeds that motion back into x_d, so r and the noise's part of x_m become correlated and
//     the fit would identify the RTHS loop instead of the actuator (it did: with the rig's 1e-4 in
//     LVDT noise at 25-30 Hz, where the reference peak is 0.001 in, the lead ran to +2 ticks).
//     The reference's power must be 2^kSignalToNoiseExponent times the noise power, which the
//     stage estimates from the second difference of x_m as the supervisor's sensor monitor does;
//   - fallback: if the one-tick tracking error x_d(k) - x_m(k) has a running power above a
//     quarter of the desired signal's (RMS error above half the signal's), the parameters return
//     to (1, 0), the verified linear design, and stay there until the next configuration. The
//     safety supervisor's own tracking check is untouched and still trips on a real fault.
// Written against `real` like the substructure: in the Q31 build the controller and filter are
// Q31 and this stage feeds the controller's Q31 input (which saturates, never wraps).
namespace rths {

class AdaptiveTracking {
 public:
  // The excitation floor is the rig's displacement limit times 2^-kExcitationFloorExponent
  // (4.4e-4 in for the thesis rig's 1.8 in): below it the normalisation divides by the floor,
  // so the step shrinks with the signal instead of amplifying a quiet one.
  static constexpr int kExcitationFloorExponent = 12;
  // Steps need a reference power 2^6 = 64 times the noise power (RMS 8 times the noise).
  static constexpr int kSignalToNoiseExponent = 6;

  void configure(const CoefficientImage& image, real max_displacement) {
    *this = AdaptiveTracking{};
    enabled_ = (image.flags & kFlagAdaptiveTracking) != 0;
    if (!enabled_) return;
    const TrackingAdaptation& p = image.adaptation;
    step_ = power_of_two_fraction(p.gain_exponent);
    memory_ = power_of_two_fraction(p.memory_exponent);
    amplitude_bound_ = real(p.amplitude_bound_percent) / real(100);
    lead_bound_ = real(p.lead_bound_sixteenths) / real(16);
    const real floor_amplitude = max_displacement * power_of_two_fraction(kExcitationFloorExponent);
    gain_floor_ = floor_amplitude * floor_amplitude;
    // A first difference of a signal in the RTHS band is w T of it (1/8 at 20 Hz and 1024 Hz).
    difference_floor_ = gain_floor_ * power_of_two_fraction(6);
  }

  // One tick: the reference for the controller from x_d(k+1), after the step x_m(k) allows.
  real reference(real desired_next, real measured, bool may_adapt) {
    if (!enabled_) return desired_next;
    if (started_) {
      adapt(measured, may_adapt);
    } else {
      // No difference before the first tick: the signals before it were these.
      previous_desired_ = previous_reference_ = previous_previous_reference_ = desired_next;
      previous_measured_ = previous_previous_measured_ = measured;
      started_ = true;
    }
    const real reference = amplitude_ * desired_next + lead_ * (desired_next - previous_desired_);
    previous_desired_ = desired_next;
    previous_previous_reference_ = previous_reference_;
    previous_reference_ = reference;
    return reference;
  }

  bool enabled() const { return enabled_; }
  real amplitude() const { return amplitude_; }
  real lead_ticks() const { return lead_; }
  // The identified model x_m(k) = g0 r(k-1) + g1 (r(k-1) - r(k-2)): g0, and g1, which is about
  // g0 times how many ticks x_m runs ahead of one tick (negative: behind).
  real model_gain() const { return gain_; }
  real model_difference_gain() const { return difference_gain_; }
  bool fallen_back() const { return fallen_back_; }
  std::uint32_t bound_hits() const { return bound_hits_; }

 private:
  static real power_of_two_fraction(int exponent) {
    real value = 1;
    for (int i = 0; i < exponent; ++i) value *= real(0.5);
    return value;
  }

  void adapt(real measured, bool may_adapt) {
    // The last tick's reference aimed at x_m(k); the one before gives its difference.
    const real gain_regressor = previous_reference_;
    const real difference_regressor = previous_reference_ - previous_previous_reference_;
    const real tracking_error = previous_desired_ - measured;
    gain_power_ += memory_ * (gain_regressor * gain_regressor - gain_power_);
    difference_power_ += memory_ * (difference_regressor * difference_regressor - difference_power_);
    desired_power_ += memory_ * (previous_desired_ * previous_desired_ - desired_power_);
    error_power_ += memory_ * (tracking_error * tracking_error - error_power_);
    // White noise of RMS s gives a second difference of mean square 6 s^2; a signal in the band
    // adds only (w T)^4 of its power.
    const real second_difference = measured - real(2) * previous_measured_ + previous_previous_measured_;
    noise_power_ += memory_ * (second_difference * second_difference / real(6) - noise_power_);
    previous_previous_measured_ = previous_measured_;
    previous_measured_ = measured;

    if (fallen_back_) return;
    if (error_power_ > real(0.25) * (desired_power_ + gain_floor_)) {
      fallen_back_ = true;
      amplitude_ = 1;
      lead_ = 0;
      return;
    }
    const real noise_limit = real(1u << kSignalToNoiseExponent) * noise_power_;
    if (!may_adapt || gain_power_ <= noise_limit) return;
    const real prediction_error = measured - gain_ * gain_regressor - difference_gain_ * difference_regressor;
    gain_ += step_ * prediction_error * gain_regressor / (gain_power_ + gain_floor_);
    difference_gain_ += step_ * prediction_error * difference_regressor / (difference_power_ + difference_floor_);
    // The model's gain stays where its inverse is inside the amplitude bound (and far from 0).
    gain_ = clamp(gain_, real(1) / (real(1) + amplitude_bound_), real(1) / (real(1) - amplitude_bound_));
    amplitude_ = clamp(real(1) / gain_, real(1) - amplitude_bound_, real(1) + amplitude_bound_);
    lead_ = clamp(-difference_gain_ * amplitude_ * amplitude_, -lead_bound_, lead_bound_);
  }

  real clamp(real value, real low, real high) {
    if (value < low) {
      ++bound_hits_;
      return low;
    }
    if (value > high) {
      ++bound_hits_;
      return high;
    }
    return value;
  }

  bool enabled_ = false;
  bool started_ = false;
  bool fallen_back_ = false;
  real step_ = 0, memory_ = 0, amplitude_bound_ = 0, lead_bound_ = 0;
  real gain_floor_ = 0, difference_floor_ = 0;
  real gain_ = 1, difference_gain_ = 0;        // the identified model
  real amplitude_ = 1, lead_ = 0;  // its inverse, applied
  real gain_power_ = 0, difference_power_ = 0, desired_power_ = 0, error_power_ = 0, noise_power_ = 0;
  real previous_desired_ = 0, previous_reference_ = 0, previous_previous_reference_ = 0;
  real previous_measured_ = 0, previous_previous_measured_ = 0;
  std::uint32_t bound_hits_ = 0;
};

}  // namespace rths
