#pragma once
#include <cstdint>

#include "firmware/coefficients/coefficient_image.hpp"
#include "firmware/core/real.hpp"
#include "firmware/signal/mode_weighting.hpp"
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
// orthogonal, so both converge at about 2^-gain_exponent per tick whatever the amplitude.
//
// Where the fit looks: the prediction error it minimises is the plain one plus 2^kModeWeightExponent
// times the same model's error with both sides through a band-pass at the reference structure's
// first mode (firmware/signal/mode_weighting.hpp). Fitted over the plain signal alone, the model is
// right where the signal's power is, the quasi-static response below the mode; but the RTHS loop
// is most sensitive to a tracking error at the mode, and above 12 Hz T's gain rises (1.27 at 30
// Hz) so that one amplitude cannot be right both below and at the mode. The band-pass's output is
// about the signal's part within 5 % of the mode's frequency, so the weight makes the mode decide
// wherever the signal has some power there, and leaves the quasi-static fit where it has almost
// none (a high w driven by a record whose power is at 1-5 Hz). Measured with `rths analyze`'s
// equilibrium on the thesis rig (identified plant, El Centro, noise-free): the largest NRMS over
// 12-20 Hz goes from 0.037 to 0.0093, over 1-30 Hz from 0.041 to 0.019 (26 Hz). Weights 2^1.6 to
// 2^8.6 were compared; the mode alone (no plain part) gives 0.029 at 30 Hz, where the plain fit
// gives 0.006. (Two weightings tried before lost at 1-5 Hz: the model differenced and low-passed
// on both sides, and a pre-emphasis 1 - 0.9 z^-1.) Without a mode frequency (0 in the structure
// configuration) the fit is the plain one alone.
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
// The split stage (kFlagAdaptiveModeBand): one amplitude and one lead cannot be right both at the
// quasi-static response and at the mode, for T's gain rises from 0.967 at 1-5 Hz to 1.14 at 26 Hz
// (the best single pair's linear NRMS at 22-26 Hz is 0.011-0.013 on the robust feedback,
// docs/synthesis.md). So the split stage fits two models and applies both:
//   - the quasi-static pair, from the plain fit alone (the model over the whole signal);
//   - the mode pair, from the fit with both sides through a wider band-pass W_b at the mode
//     (kModeBandDamping, mode_weighting.hpp), alone;
//     r(k) = x_d(k+1) + (amplitude - 1) x_d(k+1) + lead D x_d(k+1) + alpha y(k) + beta D y(k),
//     y = W_b x_d(k+1),  D = 1 - z^-1,
//   with alpha, beta from the difference of the two pairs (mode_band_correction()), so that the
//   reference gets the quasi-static pair's correction far from the mode and the mode pair's at it.
// Both pairs are bounded as the single one is, and fall back together. Measured with `rths
// analyze` at the equilibrium (robust feedback, El Centro, noise-free, no rounding): the largest
// NRMS from 1 to 32 Hz is 0.0090 on the identified plant and 0.0091 on the physical model (at
// 14 Hz), where the single pair's reaches 0.0154 and 0.0168 (at 26 Hz); emulated at the record's
// scale, from (1, 0), at most 0.0086 and 0.0093 (docs/synthesis.md, "The split stage"). The
// split's gate also counts the DAC's rounding as noise, and its mode pair has a lower
// excitation floor (kModeBandFloorExponent); the single pair's stage is as it was.
// Arithmetic: single precision on every build (`adaptation_real`), whatever `real` is. The stage
// computes a correction of a few percent, for which 7 digits are plenty, and the Cortex-M4F has a
// single-precision FPU but does double in software: in double the stage took the M4F image's
// worst tick from 91 % to 118 % of the 1024 Hz period (target_adaptive_timer_driven). The
// correction is added to x_d in `real`, so x_d itself keeps its precision; IEEE single with
// contraction off gives the same bits on the host and every target. In the Q31 build the
// controller and filter are Q31 and the reference feeds the controller's Q31 input (which
// saturates, never wraps).
namespace rths {

using adaptation_real = float;

class AdaptiveTracking {
 public:
  // The excitation floor is the rig's displacement limit times 2^-kExcitationFloorExponent
  // (4.4e-4 in for the thesis rig's 1.8 in): below it the normalisation divides by the floor,
  // so the step shrinks with the signal instead of amplifying a quiet one.
  static constexpr int kExcitationFloorExponent = 12;
  // Steps need a reference power 2^6 = 64 times the noise power (RMS 8 times the noise).
  static constexpr int kSignalToNoiseExponent = 6;
  // The mode-weighted prediction error counts 2^7 = 128 times the plain one.
  static constexpr int kModeWeightExponent = 7;
  // The split stage's mode pair divides by a floor 2^-4 of the plain one: the band carries a
  // fraction of the signal's power, and with the plain floor its steps were too slow to converge
  // within a record's strong motion at the test matrix's scale (at 24 Hz, 0.2: NRMS 0.0154 with
  // the plain floor, 0.0108 with this one; 2^-6 drove the mode pair's lead further in the quiet
  // tail for little more: docs/synthesis.md, "The split stage").
  static constexpr int kModeBandFloorExponent = 4;

  // `weighting`: the band-pass at the reference structure's first mode (mode_weighting()), or
  // none (the default) for the plain fit alone. `band`: the split stage's wider band-pass there
  // (mode_weighting(..., kModeBandDamping)), used when the set asks for the split; without it (no
  // mode frequency) a split set runs as the plain fit alone.
  //
  // `command_step`: one count of the DAC in displacement units (0: not known). The split stage
  // counts the command's rounding, step^2 / 12, as noise in its gate: near a few counts the
  // rounding is not white, and fitted, it drove the mode pair's lead to its bound in a record's
  // quiet tail.
  void configure(const CoefficientImage& image, real max_displacement, const ModeWeighting& weighting = {},
                 const ModeWeighting& band = {}, real command_step = 0) {
    *this = AdaptiveTracking{};
    enabled_ = (image.flags & kFlagAdaptiveTracking) != 0;
    if (!enabled_) return;
    const bool split = (image.flags & kFlagAdaptiveModeBand) != 0;
    split_ = split && band.enabled;
    const ModeWeighting& fit_weighting = split ? band : weighting;
    reference_weighting_.configure(fit_weighting);
    measured_weighting_.configure(fit_weighting);
    if (split_) {
      const adaptation_real step = adaptation_real(command_step);
      rounding_power_ = step * step / adaptation_real(12);
      desired_band_.configure(band);
      const ModeBandCorrection m = mode_band_correction(band);
      alpha_per_amplitude_ = adaptation_real(m.alpha_per_amplitude);
      alpha_per_lead_ = adaptation_real(m.alpha_per_lead);
      beta_per_amplitude_ = adaptation_real(m.beta_per_amplitude);
      beta_per_lead_ = adaptation_real(m.beta_per_lead);
    }
    mode_weight_ = adaptation_real(1u << kModeWeightExponent);
    const TrackingAdaptation& p = image.adaptation;
    step_ = power_of_two_fraction(p.gain_exponent);
    memory_ = power_of_two_fraction(p.memory_exponent);
    const adaptation_real amplitude_bound = adaptation_real(p.amplitude_bound_percent) / adaptation_real(100);
    lowest_amplitude_ = adaptation_real(1) - amplitude_bound;
    highest_amplitude_ = adaptation_real(1) + amplitude_bound;
    lowest_gain_ = adaptation_real(1) / highest_amplitude_;
    highest_gain_ = adaptation_real(1) / lowest_amplitude_;
    lead_bound_ = adaptation_real(p.lead_bound_sixteenths) / adaptation_real(16);
    const adaptation_real floor_amplitude =
        adaptation_real(max_displacement) * power_of_two_fraction(kExcitationFloorExponent);
    gain_floor_ = floor_amplitude * floor_amplitude;
    // A first difference of a signal in the RTHS band is w T of it (1/8 at 20 Hz and 1024 Hz).
    difference_floor_ = gain_floor_ * power_of_two_fraction(6);
    band_gain_floor_ = gain_floor_ * power_of_two_fraction(kModeBandFloorExponent);
    band_difference_floor_ = difference_floor_ * power_of_two_fraction(kModeBandFloorExponent);
  }

  // One tick: the reference for the controller from x_d(k+1), after the step x_m(k) allows.
  real reference(real desired_next, real measured, bool may_adapt) {
    if (!enabled_) return desired_next;
    const adaptation_real desired = adaptation_real(desired_next);
    if (started_) {
      adapt(adaptation_real(measured), may_adapt);
    } else {
      // No difference before the first tick: the signals before it were these.
      previous_desired_ = previous_reference_ = previous_previous_reference_ = desired;
      previous_measured_ = previous_previous_measured_ = adaptation_real(measured);
      reference_weighting_.start_at(desired);
      measured_weighting_.start_at(adaptation_real(measured));
      desired_band_.start_at(desired);
      started_ = true;
    }
    adaptation_real correction = (amplitude_ - adaptation_real(1)) * desired + lead_ * (desired - previous_desired_);
    if (split_) {
      const adaptation_real band = desired_band_.step(desired);
      correction += alpha_ * band + beta_ * (band - previous_band_);
      previous_band_ = band;
    }
    previous_desired_ = desired;
    previous_previous_reference_ = previous_reference_;
    previous_reference_ = desired + correction;
    if (reference_weighting_.enabled()) {
      previous_weighted_reference_ = weighted_reference_;
      weighted_reference_ = reference_weighting_.step(previous_reference_);
    }
    return desired_next + real(correction);
  }

  bool enabled() const { return enabled_; }
  adaptation_real amplitude() const { return amplitude_; }
  adaptation_real lead_ticks() const { return lead_; }
  // The identified model x_m(k) = g0 r(k-1) + g1 (r(k-1) - r(k-2)): g0, and g1, which is about
  // g0 times how many ticks x_m runs ahead of one tick (negative: behind).
  adaptation_real model_gain() const { return gain_; }
  adaptation_real model_difference_gain() const { return difference_gain_; }
  bool fallen_back() const { return fallen_back_; }
  bool mode_weighted() const { return reference_weighting_.enabled(); }
  // The split stage: its mode pair (the quasi-static pair is amplitude() and lead_ticks()).
  bool mode_band() const { return split_; }
  adaptation_real mode_amplitude() const { return mode_amplitude_; }
  adaptation_real mode_lead_ticks() const { return mode_lead_; }
  std::uint32_t bound_hits() const { return bound_hits_; }

 private:
  static adaptation_real power_of_two_fraction(int exponent) {
    adaptation_real value = 1;
    for (int i = 0; i < exponent; ++i) value *= adaptation_real(0.5);
    return value;
  }

  void adapt(adaptation_real measured, bool may_adapt) {
    // The last tick's reference aimed at x_m(k); the one before gives its difference.
    const adaptation_real gain_regressor = previous_reference_;
    const adaptation_real difference_regressor = previous_reference_ - previous_previous_reference_;
    const adaptation_real tracking_error = previous_desired_ - measured;
    gain_power_ += memory_ * (gain_regressor * gain_regressor - gain_power_);
    difference_power_ += memory_ * (difference_regressor * difference_regressor - difference_power_);
    desired_power_ += memory_ * (previous_desired_ * previous_desired_ - desired_power_);
    error_power_ += memory_ * (tracking_error * tracking_error - error_power_);
    // White noise of RMS s gives a second difference of mean square 6 s^2; a signal in the band
    // adds only (w T)^4 of its power.
    const adaptation_real second_difference =
        measured - adaptation_real(2) * previous_measured_ + previous_previous_measured_;
    noise_power_ += memory_ * (second_difference * second_difference / adaptation_real(6) - noise_power_);
    previous_previous_measured_ = previous_measured_;
    previous_measured_ = measured;
    // The same model through the band-pass at the mode: W x_m(k) = g0 W r(k-1) + g1 (W r(k-1) - W r(k-2)).
    const bool weighted = reference_weighting_.enabled();
    adaptation_real weighted_measured = 0, weighted_gain_regressor = 0, weighted_difference_regressor = 0;
    if (weighted) {
      weighted_measured = measured_weighting_.step(measured);
      weighted_gain_regressor = weighted_reference_;
      weighted_difference_regressor = weighted_reference_ - previous_weighted_reference_;
      weighted_gain_power_ += memory_ * (weighted_gain_regressor * weighted_gain_regressor - weighted_gain_power_);
      weighted_difference_power_ +=
          memory_ * (weighted_difference_regressor * weighted_difference_regressor - weighted_difference_power_);
    }

    if (fallen_back_) return;
    if (error_power_ > adaptation_real(0.25) * (desired_power_ + gain_floor_)) {
      fallen_back_ = true;
      amplitude_ = mode_amplitude_ = 1;
      lead_ = mode_lead_ = 0;
      alpha_ = beta_ = 0;
      return;
    }
    const adaptation_real noise_limit = adaptation_real(1u << kSignalToNoiseExponent) * (noise_power_ + rounding_power_);
    if (!may_adapt || gain_power_ <= noise_limit) return;
    const adaptation_real prediction_error = measured - gain_ * gain_regressor - difference_gain_ * difference_regressor;
    if (weighted && !split_) {
      // The gradient of e^2 + 2^kModeWeightExponent e_w^2, each parameter normalised by its two
      // regressors' powers weighted the same way.
      const adaptation_real weighted_error =
          weighted_measured - gain_ * weighted_gain_regressor - difference_gain_ * weighted_difference_regressor;
      gain_ += step_ * (prediction_error * gain_regressor + mode_weight_ * weighted_error * weighted_gain_regressor) /
               (gain_power_ + mode_weight_ * weighted_gain_power_ + gain_floor_);
      difference_gain_ +=
          step_ * (prediction_error * difference_regressor + mode_weight_ * weighted_error * weighted_difference_regressor) /
          (difference_power_ + mode_weight_ * weighted_difference_power_ + difference_floor_);
    } else {
      // The plain fit: the single stage without a mode, or the split stage's quasi-static pair.
      gain_ += step_ * prediction_error * gain_regressor / (gain_power_ + gain_floor_);
      difference_gain_ += step_ * prediction_error * difference_regressor / (difference_power_ + difference_floor_);
    }
    invert(gain_, difference_gain_, amplitude_, lead_);
    if (split_) {
      // The mode pair: the same regression on both sides through the band, normalised by the
      // band's own regressor powers.
      const adaptation_real band_error = weighted_measured - mode_gain_ * weighted_gain_regressor -
                                         mode_difference_gain_ * weighted_difference_regressor;
      mode_gain_ += step_ * band_error * weighted_gain_regressor / (weighted_gain_power_ + band_gain_floor_);
      mode_difference_gain_ +=
          step_ * band_error * weighted_difference_regressor / (weighted_difference_power_ + band_difference_floor_);
      invert(mode_gain_, mode_difference_gain_, mode_amplitude_, mode_lead_);
      const adaptation_real amplitude_difference = mode_amplitude_ - amplitude_, lead_difference = mode_lead_ - lead_;
      alpha_ = alpha_per_amplitude_ * amplitude_difference + alpha_per_lead_ * lead_difference;
      beta_ = beta_per_amplitude_ * amplitude_difference + beta_per_lead_ * lead_difference;
    }
  }

  // A model's first-order inverse, bounded: its gain stays where the inverse is inside the
  // amplitude bound (and far from 0), amplitude = 1 / g0, lead = -g1 / g0^2 within the lead bound.
  void invert(adaptation_real& model_gain, adaptation_real model_difference_gain, adaptation_real& amplitude,
              adaptation_real& lead) {
    model_gain = clamp(model_gain, lowest_gain_, highest_gain_);
    amplitude = clamp(adaptation_real(1) / model_gain, lowest_amplitude_, highest_amplitude_);
    lead = clamp(-model_difference_gain * amplitude * amplitude, -lead_bound_, lead_bound_);
  }

  adaptation_real clamp(adaptation_real value, adaptation_real low, adaptation_real high) {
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
  adaptation_real step_ = 0, memory_ = 0, lead_bound_ = 0;
  adaptation_real lowest_amplitude_ = 1, highest_amplitude_ = 1, lowest_gain_ = 1, highest_gain_ = 1;
  adaptation_real gain_floor_ = 0, difference_floor_ = 0;
  adaptation_real gain_ = 1, difference_gain_ = 0;  // the identified model
  adaptation_real amplitude_ = 1, lead_ = 0;        // its inverse, applied
  adaptation_real gain_power_ = 0, difference_power_ = 0, desired_power_ = 0, error_power_ = 0, noise_power_ = 0;
  adaptation_real previous_desired_ = 0, previous_reference_ = 0, previous_previous_reference_ = 0;
  adaptation_real previous_measured_ = 0, previous_previous_measured_ = 0;
  // The band-pass at the mode, on the references and on x_m, and what it gives.
  ModeWeightingFilter<adaptation_real> reference_weighting_, measured_weighting_;
  adaptation_real mode_weight_ = 0;
  adaptation_real weighted_reference_ = 0, previous_weighted_reference_ = 0;
  adaptation_real weighted_gain_power_ = 0, weighted_difference_power_ = 0;
  std::uint32_t bound_hits_ = 0;
  // The split stage: the mode pair's model and its inverse, the band-pass on x_d and what the
  // two pairs' difference makes of its output.
  bool split_ = false;
  adaptation_real mode_gain_ = 1, mode_difference_gain_ = 0;
  adaptation_real mode_amplitude_ = 1, mode_lead_ = 0;
  ModeWeightingFilter<adaptation_real> desired_band_;
  adaptation_real previous_band_ = 0;
  adaptation_real alpha_ = 0, beta_ = 0;
  adaptation_real alpha_per_amplitude_ = 0, alpha_per_lead_ = 0, beta_per_amplitude_ = 0, beta_per_lead_ = 0;
  adaptation_real band_gain_floor_ = 0, band_difference_floor_ = 0;
  adaptation_real rounding_power_ = 0;  // the DAC's rounding as noise (split stage)
};

}  // namespace rths
