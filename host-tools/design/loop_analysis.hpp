#pragma once
#include <functional>
#include <vector>

#include "host-tools/control_math/linear_system.hpp"
// The tracking loop of Figure 4: e = x_d - F x_m, x_c = C e (or, for any strategy, the two-input
// form x_c = C1 x_d + C2 F x_m), x_m = G x_c. Frequency responses, margins, closed-loop poles.
namespace rths::host {

// Closed loop from the reference r to the plant output y for a strictly proper plant, a
// two-input controller ([r, filtered y] -> command) and a filter. The same algebra holds for
// continuous systems and for discrete ones (then all three must be discrete at one period).
StateSpace close_tracking_loop(const StateSpace& plant, const StateSpace& controller, const StateSpace& filter);

// A one-input controller C as the two-input [C, -C] of the loop x_c = C (x_d - F x_m).
StateSpace error_feedback_form(const StateSpace& controller);

struct Margins {
  double gain_margin_db = INFINITY;      // at the phase crossover (-180 deg); inf if none
  double phase_crossover_hz = 0;
  double phase_margin_deg = INFINITY;    // at the (last) gain crossover |L| = 1
  double gain_crossover_hz = 0;
  double peak_sensitivity = 0;           // max |S|: 1/distance of L from -1
  double peak_sensitivity_hz = 0;
  double peak_complementary = 0;         // max |T|
};

// Margins of a loop transfer function sampled on a logarithmic grid from f_low to f_high (Hz).
// `loop` returns L at a frequency in Hz. Phase is unwrapped along the grid.
Margins loop_margins(const std::function<std::complex<double>(double)>& loop, double f_low, double f_high, int points);

std::vector<double> log_grid(double f_low, double f_high, int points);

struct Mode {
  double frequency_hz;  // natural frequency |s| / 2 pi
  double damping_ratio;
};
// Modes of a continuous pole set (complex pairs once, real poles as frequency with ratio 1).
std::vector<Mode> modes_of_continuous(const Eigen::VectorXcd& poles);
// Modes of discrete poles, mapped by s = ln(z) / T.
std::vector<Mode> modes_of_discrete(const Eigen::VectorXcd& poles, double period);

}  // namespace rths::host
