#include "firmware/signal/mode_weighting.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <complex>

#include "firmware/signal/adaptive_tracking.hpp"

// The adaptive stage's band-pass at the structure's mode (firmware/signal/mode_weighting.hpp),
// and the stage's fit weighted by it, against closed forms: the band-pass's frequency response,
// and the fixed point of the stage's weighted least-squares fit on a two-tone signal through a
// plant outside the stage's model class (a first-order lag), computed in the frequency domain.
namespace mode_weighting_test {

using rths::ModeWeighting;
using rths::ModeWeightingFilter;
using Complex = std::complex<double>;

constexpr double kRate = 1024.0;
constexpr double kPi = 3.14159265358979323846;

// W(e^jw) from its definition: b (1 - z^-1) r sin(w0 T) z^-1 / (1 - 2 r cos(w0 T) z^-1 + r^2 z^-2).
Complex weighting_response(const ModeWeighting& w, double angle) {
  const Complex z_inverse = std::polar(1.0, -angle);
  const double radius_squared = w.rotation_cosine * w.rotation_cosine + w.rotation_sine * w.rotation_sine;
  return w.input_gain * (1.0 - z_inverse) * w.rotation_sine * z_inverse /
         (1.0 - 2.0 * w.rotation_cosine * z_inverse + radius_squared * z_inverse * z_inverse);
}

// The gain of a filter for a sinusoid at `hz`, measured on its output after it settled.
template <typename Real>
double measured_gain(const ModeWeighting& w, double hz) {
  ModeWeightingFilter<Real> filter;
  filter.configure(w);
  filter.start_at(Real(0));
  const int ticks = 200000;
  double peak = 0;
  for (int k = 0; k < ticks; ++k) {
    const double y = double(filter.step(Real(std::sin(2 * kPi * hz * k / kRate))));
    if (k > ticks / 2) peak = std::max(peak, std::abs(y));
  }
  return peak;
}

TEST(ModeWeighting, CoefficientsFromTheSeriesAreTheLibraryFunctions) {
  for (double hz : {0.5, 1.0, 5.0, 20.0, 45.0, 200.0}) {
    const ModeWeighting w = rths::mode_weighting(hz, 1 / kRate);
    const double angle = 2 * kPi * hz / kRate;
    const double radius = std::exp(-rths::kModeWeightingDamping * angle);
    ASSERT_TRUE(w.enabled) << hz;
    EXPECT_NEAR(w.rotation_cosine, radius * std::cos(angle), 1e-15) << hz;
    EXPECT_NEAR(w.rotation_sine, radius * std::sin(angle), 1e-15) << hz;
  }
  // Not given, or too near the tick rate to be a mode the band-pass can sit on: no weighting.
  EXPECT_FALSE(rths::mode_weighting(0, 1 / kRate).enabled);
  EXPECT_FALSE(rths::mode_weighting(256, 1 / kRate).enabled);
  EXPECT_FALSE(rths::mode_weighting(-3, 1 / kRate).enabled);
}

TEST(ModeWeighting, PassesTheModeAndLittleElse) {
  for (double mode_hz : {1.0, 5.0, 20.0, 40.0}) {
    const ModeWeighting w = rths::mode_weighting(mode_hz, 1 / kRate);
    const double angle = 2 * kPi * mode_hz / kRate;
    // Peak gain about 1 (b = 2 zeta makes it 1 to first order in w0 T).
    EXPECT_NEAR(std::abs(weighting_response(w, angle)), 1.0, 0.05) << mode_hz;
    // A decade away on either side: below 0.12 (a second-order band-pass of damping 0.05 gives
    // about 2 zeta / (w / w0 - w0 / w) = 0.10).
    EXPECT_LT(std::abs(weighting_response(w, angle / 10)), 0.12) << mode_hz;
    if (mode_hz * 10 < kRate / 2) {
      EXPECT_LT(std::abs(weighting_response(w, angle * 10)), 0.12) << mode_hz;
    }
    EXPECT_LT(std::abs(weighting_response(w, 1e-9)), 1e-6) << "zero at DC, " << mode_hz;
    // The recursion is the closed form, in double and in single precision.
    const double expected = std::abs(weighting_response(w, angle));
    EXPECT_NEAR(measured_gain<double>(w, mode_hz), expected, 1e-3 * expected) << mode_hz;
    EXPECT_NEAR(measured_gain<float>(w, mode_hz), expected, 2e-3 * expected) << mode_hz;
  }
}

// x_m(k) = a x_m(k-1) + (1 - a) r(k-1): M(z) = x_m(k) / r(k-1) = (1 - a) / (1 - a z^-1), a lag
// the stage's two-parameter model fits exactly only at one frequency.
struct LagPlant {
  double pole;
  double measured = 0;
  double measure() const { return measured; }
  void take(double reference) { measured = pole * measured + (1 - pole) * reference; }
  Complex model_response(double angle) const { return (1 - pole) / (1.0 - pole * std::polar(1.0, -angle)); }
};

struct Tone {
  double hz, amplitude;
};

// The fixed point of the stage's fit in the frequency domain: the real (g0, g1) minimising
// sum_i c_i |M_i - g0 - g1 D_i|^2, D_i = 1 - e^-jw_i, c_i = |R_i|^2 (1 + weight |W_i|^2), with
// R_i the reference's amplitude at tone i, which depends on the applied (amplitude, lead) and so
// on (g0, g1) itself: iterated to its fixed point.
struct Fit {
  double amplitude, lead;
};
Fit frequency_domain_fit(const LagPlant& plant, const Tone (&tones)[2], const ModeWeighting& weighting, double weight) {
  Fit fit{1, 0};
  for (int iteration = 0; iteration < 50; ++iteration) {
    double n00 = 0, n01 = 0, n11 = 0, r0 = 0, r1 = 0;
    for (const Tone& tone : tones) {
      const double angle = 2 * kPi * tone.hz / kRate;
      const Complex difference = 1.0 - std::polar(1.0, -angle);
      const Complex reference = tone.amplitude * (fit.amplitude + fit.lead * difference);
      const double w2 = weighting.enabled ? std::norm(weighting_response(weighting, angle)) : 0.0;
      const double c = std::norm(reference) * (1 + weight * w2);
      const Complex m = plant.model_response(angle);
      n00 += c;
      n01 += c * difference.real();
      n11 += c * std::norm(difference);
      r0 += c * m.real();
      r1 += c * (std::conj(difference) * m).real();
    }
    const double determinant = n00 * n11 - n01 * n01;
    const double g0 = (r0 * n11 - r1 * n01) / determinant;
    const double g1 = (n00 * r1 - n01 * r0) / determinant;
    fit = {1 / g0, -g1 / (g0 * g0)};
  }
  return fit;
}

Fit run_stage(const LagPlant& plant_model, const Tone (&tones)[2], const ModeWeighting& weighting) {
  rths::CoefficientImage image = rths::make_inner_loop_only_image(1024);
  image.flags |= rths::kFlagAdaptiveTracking;
  image.adaptation = {8, 8, 30, 48};
  rths::seal_coefficient_image(image);
  rths::AdaptiveTracking stage;
  stage.configure(image, 1.8, weighting);
  LagPlant plant = plant_model;
  for (std::uint32_t k = 0; k < 120 * 1024; ++k) {
    const double t = (k + 1) / kRate;
    double desired_next = 0;
    for (const Tone& tone : tones) desired_next += tone.amplitude * std::sin(2 * kPi * tone.hz * t);
    plant.take(stage.reference(desired_next, plant.measure(), true));
  }
  EXPECT_EQ(stage.mode_weighted(), weighting.enabled);
  EXPECT_EQ(stage.bound_hits(), 0u);
  EXPECT_FALSE(stage.fallen_back());
  return {stage.amplitude(), stage.lead_ticks()};
}

TEST(ModeWeighting, TheStageFitsThePlantWhereTheWeightSaysAsTheClosedFormDoes) {
  // Most of the signal at 2 Hz, a tenth of its amplitude at the mode, 30 Hz.
  const Tone tones[2] = {{2.0, 0.03}, {30.0, 0.003}};
  const LagPlant plant{0.6};
  const ModeWeighting at_mode = rths::mode_weighting(30.0, 1 / kRate);
  const double weight = double(1u << rths::AdaptiveTracking::kModeWeightExponent);

  const Fit plain_expected = frequency_domain_fit(plant, tones, ModeWeighting{}, 0);
  const Fit weighted_expected = frequency_domain_fit(plant, tones, at_mode, weight);
  // What a fit at each tone alone would give, to show where the weighted one lands.
  const Tone mode_only[2] = {{30.0, 0.003}, {30.0, 0.0}};
  const Fit mode_expected = frequency_domain_fit(plant, mode_only, ModeWeighting{}, 0);

  const Fit plain = run_stage(plant, tones, ModeWeighting{});
  const Fit weighted = run_stage(plant, tones, at_mode);
  EXPECT_NEAR(plain.amplitude, plain_expected.amplitude, 2e-3);
  EXPECT_NEAR(plain.lead, plain_expected.lead, 5e-3);
  EXPECT_NEAR(weighted.amplitude, weighted_expected.amplitude, 2e-3);
  EXPECT_NEAR(weighted.lead, weighted_expected.lead, 5e-3);
  // The weight moves the fit from the quasi-static tone's towards the mode's: the tone at the
  // mode has a hundredth of the 2 Hz tone's power, times 1 + 2^7 |W|^2 = 129, against the 2 Hz
  // tone's 1 + 2^7 |W(2 Hz)|^2 = 1.006, so the two weigh about 1.3 : 1 and the fit lands a little
  // over half way (0.56 by the closed form).
  const double moved = (weighted_expected.amplitude - plain_expected.amplitude) /
                       (mode_expected.amplitude - plain_expected.amplitude);
  EXPECT_GT(moved, 0.45);
  EXPECT_LT(moved, 0.7);
  const double moved_by_the_stage =
      (weighted.amplitude - plain.amplitude) / (mode_expected.amplitude - plain_expected.amplitude);
  EXPECT_NEAR(moved_by_the_stage, moved, 0.05);
  EXPECT_GT(std::abs(weighted.amplitude - plain.amplitude), 10 * 2e-3);
  std::printf("plain %.5f %.4f (expected %.5f %.4f); weighted %.5f %.4f (expected %.5f %.4f); mode alone %.5f %.4f\n",
              plain.amplitude, plain.lead, plain_expected.amplitude, plain_expected.lead, weighted.amplitude,
              weighted.lead, weighted_expected.amplitude, weighted_expected.lead, mode_expected.amplitude,
              mode_expected.lead);
}

}  // namespace mode_weighting_test
