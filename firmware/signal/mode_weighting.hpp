#pragma once
// The weighting of the adaptive stage's fit towards the structure's mode (issue 14).
//
// The stage fits a two-parameter model of the actuator loop (firmware/signal/adaptive_tracking.hpp).
// Fitted over the whole signal it is right where the signal's power is, the quasi-static response
// below the mode; but the RTHS loop is most sensitive to a tracking error at the reference
// structure's mode, where a lag is negative damping of a lightly damped mode. Both sides of the
// fit go through the same band-pass first, centred on that mode:
//
//     W(z) = b (1 - z^-1) r sin(w0 T) z^-1 / ((1 - p z^-1)(1 - conj(p) z^-1)),
//     p = r exp(j w0 T),  r = exp(-zeta w0 T),  b = 2 zeta
//
// (peak gain about 1 at w0; the zero at z = 1 removes the static offset, so a constant desired
// displacement carries no weight). Filtering both sides of a linear model leaves it the same model, so the fit still
// identifies the actuator loop, now as it is near w0. Measured with `rths analyze`'s equilibrium on
// the thesis rig (identified plant, El Centro): the largest noise-free NRMS from 12 to 20 Hz falls
// from 0.037 to about 0.009; what it costs above 25 Hz is in docs/synthesis.md.
//
// The pole pair runs in coupled (rotation) form, s <- r R(w0 T) s + input, rather than as a
// direct-form second-order section: for a mode at 1 Hz and 1024 Hz the poles are 3e-4 from z = 1,
// where a direct form in single precision loses most of its digits to the coefficients
// 2 r cos(w0 T) ~ 2 and r^2 ~ 1; the rotation keeps its round-off gain near 1 / (1 - r).
//
// The coefficients are computed in double from the frequency with series for exp and cos
// (series_exp, series_cos below), so that every board, whatever its libm, gets the same bits
// (the target images are checked against the host bit for bit).
namespace rths {

// The band-pass's damping ratio: half-power width about 2 zeta w0.
inline constexpr double kModeWeightingDamping = 0.05;
// The mode band of the split stage (kFlagAdaptiveModeBand, adaptive_tracking.hpp): wider, so that
// the band's own pair also covers the response beside the mode. Measured with the linear loop on
// the thesis rig (robust feedback, El Centro, noise-free, both plant models): the largest NRMS
// from 2 to 32 Hz is 0.0147 with 0.05 (at 22 Hz: the skirts of the mode keep the quasi-static
// pair), 0.0096 with 0.1, 0.0093 with 0.15, 0.0091 with 0.2 (at 14 Hz; 0.2 costs 0.001 at 26-28 Hz).
inline constexpr double kModeBandDamping = 0.2;

struct ModeWeighting {
  bool enabled = false;
  double rotation_cosine = 1;  // r cos(w0 T)
  double rotation_sine = 0;    // r sin(w0 T)
  double input_gain = 1;       // b: about 1 / the band-pass's peak gain (2 zeta)
  double angle = 0;            // w0 T, radians per tick
};

namespace mode_weighting_detail {
// For |x| up to a few: terms until they vanish in double (at most 40).
inline double series_exp(double x) {
  double sum = 1, term = 1;
  for (int n = 1; n < 40; ++n) {
    term *= x / double(n);
    const double next = sum + term;
    if (next == sum) break;
    sum = next;
  }
  return sum;
}
inline double series_cos(double x) {
  double sum = 1, term = 1;
  for (int n = 1; n < 40; ++n) {
    term *= -x * x / double((2 * n - 1) * (2 * n));
    const double next = sum + term;
    if (next == sum) break;
    sum = next;
  }
  return sum;
}
inline double series_sin(double x) {
  double sum = x, term = x;
  for (int n = 1; n < 40; ++n) {
    term *= -x * x / double((2 * n) * (2 * n + 1));
    const double next = sum + term;
    if (next == sum) break;
    sum = next;
  }
  return sum;
}
}  // namespace mode_weighting_detail

// The weighting for a mode at `frequency_hz` sampled every `period_s`. A frequency of 0 (not
// given), or one that is not below a quarter of the tick rate, gives no weighting (the fit over
// the whole signal). The structure check refuses a frequency that is negative, not finite or not
// below half the tick rate (numerical_substructure.cpp).
inline ModeWeighting mode_weighting(double frequency_hz, double period_s, double damping = kModeWeightingDamping) {
  ModeWeighting w;
  const double angle = 2 * 3.14159265358979323846 * frequency_hz * period_s;  // w0 T, radians per tick
  if (!(angle > 0 && angle < 3.14159265358979323846 / 2)) return w;
  const double radius = mode_weighting_detail::series_exp(-damping * angle);
  w.enabled = true;
  w.rotation_cosine = radius * mode_weighting_detail::series_cos(angle);
  w.rotation_sine = radius * mode_weighting_detail::series_sin(angle);
  w.input_gain = 2 * damping;
  w.angle = angle;
  return w;
}

// The split stage applies its mode pair through the band-pass, as alpha y + beta (y - y(k-1))
// with y = W x_d: chosen so that at the mode, where W is about 1 but not exactly (0.994 at -2 to
// +5 degrees for the mode band's damping), the reference gets exactly the mode pair's correction,
//     (alpha + beta D) W = d_amplitude + d_lead D,   D = 1 - e^(-j w0 T)
// (d_: the mode pair minus the quasi-static pair, which the reference already has). alpha and beta
// are linear in (d_amplitude, d_lead): these are the four coefficients, in double from the series.
struct ModeBandCorrection {
  double alpha_per_amplitude = 0, alpha_per_lead = 0;
  double beta_per_amplitude = 0, beta_per_lead = 0;
};

inline ModeBandCorrection mode_band_correction(const ModeWeighting& w) {
  ModeBandCorrection m;
  if (!w.enabled) return m;
  const double cosine = mode_weighting_detail::series_cos(w.angle), sine = mode_weighting_detail::series_sin(w.angle);
  // z^-1 = cos - j sin at the mode. The filter's state s(k) = R s(k-1) + e1 b (x(k) - x(k-1)) and
  // output e2' s(k) give W = e2' (I - z^-1 R)^-1 e1 b (1 - z^-1) = z^-1 rs b (1 - z^-1) / det,
  // det = (1 - z^-1 rc)^2 + (z^-1 rs)^2 (rc, rs: the rotation's cosine and sine).
  struct Complex {
    double re, im;
  };
  auto times = [](Complex a, Complex b) { return Complex{a.re * b.re - a.im * b.im, a.re * b.im + a.im * b.re}; };
  auto over = [](Complex a, Complex b) {
    const double n = b.re * b.re + b.im * b.im;
    return Complex{(a.re * b.re + a.im * b.im) / n, (a.im * b.re - a.re * b.im) / n};
  };
  const Complex delay{cosine, -sine};
  const Complex difference{1 - cosine, sine};  // D = 1 - z^-1
  const Complex delayed_sine{delay.re * w.rotation_sine, delay.im * w.rotation_sine};
  const Complex one_minus{1 - delay.re * w.rotation_cosine, -delay.im * w.rotation_cosine};
  const Complex a = times(one_minus, one_minus), b = times(delayed_sine, delayed_sine);
  const Complex determinant{a.re + b.re, a.im + b.im};
  const Complex numerator = times(times(delayed_sine, Complex{w.input_gain, 0}), difference);
  const Complex band = over(numerator, determinant);  // W at the mode
  const Complex per_amplitude = over(Complex{1, 0}, band), per_lead = over(difference, band);
  // alpha + beta D = q: beta = Im q / sin, alpha = Re q - beta (1 - cos).
  m.beta_per_amplitude = per_amplitude.im / sine;
  m.beta_per_lead = per_lead.im / sine;
  m.alpha_per_amplitude = per_amplitude.re - m.beta_per_amplitude * (1 - cosine);
  m.alpha_per_lead = per_lead.re - m.beta_per_lead * (1 - cosine);
  return m;
}

// W in `Real` arithmetic: the coefficients rounded once, the rotation's two states, the last input.
template <typename Real>
class ModeWeightingFilter {
 public:
  void configure(const ModeWeighting& w) {
    *this = ModeWeightingFilter{};
    enabled_ = w.enabled;
    cosine_ = Real(w.rotation_cosine);
    sine_ = Real(w.rotation_sine);
    input_gain_ = Real(w.input_gain);
  }

  // One sample through W: the weighted sample (the quadrature state after the rotation). Without
  // weighting, the sample itself.
  Real step(Real input) {
    if (!enabled_) return input;
    const Real drive = input_gain_ * (input - previous_input_);
    previous_input_ = input;
    const Real next_in_phase = cosine_ * in_phase_ - sine_ * quadrature_ + drive;
    quadrature_ = sine_ * in_phase_ + cosine_ * quadrature_;
    in_phase_ = next_in_phase;
    return quadrature_;
  }

  // Starts from a signal that has been at `input` for ever: nothing through the band-pass.
  void start_at(Real input) {
    in_phase_ = quadrature_ = 0;
    previous_input_ = input;
  }

  bool enabled() const { return enabled_; }

 private:
  bool enabled_ = false;
  Real cosine_ = 1, sine_ = 0, input_gain_ = 1;
  Real in_phase_ = 0, quadrature_ = 0, previous_input_ = 0;
};

}  // namespace rths
