#pragma once
#include <string>
#include <vector>

#include "firmware/coefficients/coefficient_image.hpp"
#include "host-tools/design/loop_analysis.hpp"
// The loop that runs (issue 13). The synthesis's own margins are those of the shaped plant
// Gs K: W = Gd/G/R cancels the plant, so they come out the same whatever the plant is, and a
// lightly damped plant mode that W cancels stays in the closed loop with its own damping while
// every margin of the loop transfer function looks fine. What the tick runs is:
//   - the plant G discretised by zero-order hold: the command x_c(k) leaves in tick k and is
//     held for one period, so it first moves the measurement read in tick k+1 (the one tick of
//     command latency of the README's tick order);
//   - optionally more whole ticks of I/O latency (a converter or bus that delays the command);
//   - the image's biquads F(z) on x_m and the image's two-input controller
//     x_c = C1(z) x_d + C2(z) F(z) x_m, exactly as the coefficient image holds them.
// The loop broken at the command is L(z) = -C2(z) F(z) z^-latency G_zoh(z). This file gives its
// closed-loop poles (time domain: eigenvalues of the tick's state matrix), the same count of
// unstable poles from the Nyquist argument principle on L (frequency domain, an independent
// route), the gain, phase and delay margins and max |S| of L, and the least-damped closed-loop
// mode, and checks them against a design's requirements.
namespace rths::host {

struct RealLoopRequirements {
  double minimum_gain_margin_db = 4;
  double minimum_phase_margin_deg = 35;
  double minimum_closed_loop_damping = 0.05;
  int io_latency_ticks = 0;  // whole ticks beyond the zero-order hold's one
};

struct RealLoopMargins {
  double gain_margin_db = INFINITY;        // smallest gain increase that reaches -1 (inf: none)
  double phase_crossover_hz = NAN;
  double lower_gain_margin_db = -INFINITY; // largest gain reduction that reaches -1 (-inf: none)
  double phase_margin_deg = INFINITY;      // smallest over every gain crossover |L| = 1
  double gain_crossover_hz = NAN;
  double delay_margin_s = INFINITY;        // smallest extra pure delay that reaches -1
  double delay_margin_hz = NAN;            // the crossover that sets it
  double peak_sensitivity = 0;             // max |1/(1+L)|
  double peak_sensitivity_hz = NAN;
  int gain_crossovers = 0;
};

struct RealLoop {
  RealLoopMargins margins;
  Eigen::VectorXcd closed_loop_poles;  // z-plane
  double spectral_radius = 0;
  int unstable_poles = 0;              // |z| >= 1, from the eigenvalues
  int unstable_poles_nyquist = 0;      // P_out - winding of 1 + L around 0 on the unit circle
  int open_loop_unstable_poles = 0;    // poles of L outside the unit circle
  std::vector<Mode> modes;             // closed loop, as s-plane modes
  Mode lightest_mode{NAN, NAN};        // least-damped closed-loop mode (complex pairs only)
  bool stable() const { return unstable_poles == 0; }
};

// The real loop of a continuous plant (SISO, strictly proper) with an image's controller and
// filter at the image's sample rate and `io_latency_ticks` extra ticks of latency.
RealLoop assess_real_loop(const StateSpace& plant_continuous, const CoefficientImage& image, int io_latency_ticks);

// L(e^{j 2 pi f T}) of that loop at f Hz.
std::complex<double> real_loop_response(const StateSpace& plant_zoh, const CoefficientImage& image, int io_latency_ticks,
                                        double hz);

// Why a loop does not meet the requirements, one sentence each (empty: it does). The mode's
// sentence names the nearest plant mode when the closed-loop mode is one W cancelled.
std::vector<std::string> real_loop_violations(const RealLoop& loop, const RealLoopRequirements& requirements,
                                              const StateSpace& plant_continuous);

// One line: "GM 4.35 dB at 65.9 Hz, PM 45.3 deg at 35.1 Hz, delay margin 3.58 ms, max|S| 2.61 ..."
std::string real_loop_summary(const RealLoop& loop);

}  // namespace rths::host
