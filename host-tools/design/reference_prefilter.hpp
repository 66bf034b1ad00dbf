#pragma once
#include <complex>
#include <vector>

#include "firmware/coefficients/coefficient_image.hpp"
#include "host-tools/control_math/balanced_truncation.hpp"
#include "host-tools/control_math/linear_system.hpp"
// The reference path (issue 14): a prefilter P(z) on the desired displacement, ahead of the
// H-infinity controller, x_c = C(z) (P(z) x_d - F(z) x_m). The feedback C F is not touched, so
// every margin of the loop that runs is the same; only the tracking transfer function changes,
// from T(z) (x_d(k+1) -> x_m(k) of the tick) to T(z) P(z).
//
// The best a tick can do is T P = z^-d, d the tick's own delay (d = 1: the command for x_d(k+1)
// leaves in tick k and is measured in tick k+1; d = 1 + io latency). P inverts T towards it:
//   T(z) = g prod(z - zeta_j) / prod(z - p_i)  (poles p: the tracking loop's closed-loop poles)
//   P(z) = z^-d / T  with every zero |zeta| >= invertible_radius left out of the inversion
//          (on the thesis loop: the plant's ZOH sampling zero at z = -8.77 and the Tustin zero of
//          the controller at z = -1, which no causal stable filter inverts), and every zero whose
//          mode ln(zeta)/T is damped below minimum_damping (the plant's second sampling zero
//          near z = -0.9: inverted, it would be a pole of P ringing near the Nyquist frequency
//          and a huge gain from x_d to the command there),
//   their factor b_u(q) = prod(1 - zeta_u q) / prod(1 - zeta_u)  (q = z^-1, b_u(1) = 1) is a lag
//   of about 1.9 ticks at low frequency on the thesis loop (z = -8.77, -1, -0.89), matched in
//   phase over the band by a short FIR h(q):
//   least squares of b_u(q) h(q) - 1 over 0..band_hz plus above_band_weight |b_u h|^2 above it,
//   with sum h = 1 (exact static gain); the overall gain makes T(1) P(1) = 1 exactly.
// So T P = z^-d b_u(q) h(q): one tick of delay, times the FIR's residual in the band.
//
// In the image P is merged into the controller's desired-displacement column (a two-input
// system already: x_c = C1 x_d + C2 F x_m), so the firmware, the Q31 build and the CAN layout
// run it unchanged. The image holds kMaxControllerOrder states: the exact P (order of T plus
// taps - 1) is reduced by balanced truncation (discrete, through the bilinear map, which keeps
// the Hankel singular values) to what is left beside the controller, and the report prints the
// reduced and exact tracking errors side by side.
namespace rths::host {

struct ReferencePathParameters {
  bool enabled = false;
  int fir_taps = 2;                 // h(q): taps of the phase-matching FIR
  double band_hz = 30;              // where b_u h = 1 is fitted
  double above_band_weight = 0;     // weight of |b_u h|^2 from band_hz to Nyquist (keeps |T P| down there)
  double invertible_radius = 0.95;  // zeros of T at or beyond this radius are not inverted
  double minimum_damping = 0.2;     // nor zeros whose mode ln(z)/T is damped below this (they would ring near Nyquist in P; 0.3 would also leave out the thesis loop's 59 Hz zero pair, damping 0.27)
  int order = 0;                    // states of P in the image; 0: all that fit beside the controller
};

struct ReferencePrefilter {
  StateSpace tracking;  // T: x_d(k+1) -> x_m(k), the loop of the tick without P
  int delay_ticks = 1;  // relative degree of T: the z^-d that P aims at
  std::vector<std::complex<double>> tracking_poles, tracking_zeros, not_inverted;
  std::vector<double> fir;             // h_0 .. h_{L-1}
  StateSpace exact;                    // P of full order
  std::vector<double> hankel_singular_values;  // of the exact P (empty when not reduced)
  double reduction_error_bound = 0;    // H-infinity bound of exact - used (2 sum of the discarded)
  StateSpace used;                     // P as the image carries it
};

// T of the tick (plant ZOH-discretised, io latency, the image's biquads and two-input
// controller): input x_d(k+1) fed to the controller in tick k, output x_m(k).
StateSpace tracking_transfer(const StateSpace& plant_continuous, const CoefficientImage& image, int io_latency_ticks);

// Throws std::invalid_argument naming the parameter ("reference_path.fir_taps: ...").
ReferencePrefilter design_reference_prefilter(const StateSpace& plant_continuous, const CoefficientImage& image,
                                              int io_latency_ticks, const ReferencePathParameters& parameters);

// The image with P in front of its desired-displacement input: states [P; controller]; the
// Q31 scaling is recomputed and the image sealed. Throws std::invalid_argument when the order
// does not fit.
CoefficientImage with_reference_prefilter(const CoefficientImage& image, const StateSpace& prefilter);

// The phase-matching FIR alone (exposed for its test): least squares of b_u(q) h(q) - 1, sum h = 1.
std::vector<double> phase_matching_fir(const std::vector<std::complex<double>>& not_inverted, int taps, double band_hz,
                                       double above_band_weight, double sample_rate_hz);

}  // namespace rths::host
