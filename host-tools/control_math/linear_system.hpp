#pragma once
#include <Eigen/Dense>
#include <complex>

#include "host-tools/control_math/polynomial.hpp"
// Linear time-invariant systems in state space, continuous (x' = A x + B u) or discrete
// (x(k+1) = A x(k) + B u(k)), with the few operations the design and the analysis need.
// Everything is dense Eigen: the systems here have at most a few dozen states.
namespace rths::host {

struct StateSpace {
  Eigen::MatrixXd a, b, c, d;
  int states() const { return static_cast<int>(a.rows()); }
  int inputs() const { return static_cast<int>(b.cols()); }
  int outputs() const { return static_cast<int>(c.rows()); }
};

// A static gain (no states).
StateSpace gain_system(double gain);

// Controllable canonical realisation of num/den (proper: deg num <= deg den), then balanced
// (diagonal similarity by powers of two) so that the thesis's coefficients, which span ten
// decades, give a well-conditioned A. Throws std::invalid_argument if improper.
StateSpace realise(const Polynomial& numerator, const Polynomial& denominator);

// Diagonal similarity T^-1 A T with T a power-of-two diagonal that equalises row and column
// norms (Osborne's iteration, as LAPACK's gebal); B, C follow. The transfer function is unchanged.
StateSpace balance_diagonally(const StateSpace& system);

// second(first(u)): the output of `first` drives `second`.
StateSpace series(const StateSpace& first, const StateSpace& second);

// Transfer matrix C (sI - A)^-1 B + D at a complex point (s, or z for a discrete system).
Eigen::MatrixXcd frequency_response(const StateSpace& system, std::complex<double> point);
std::complex<double> siso_response(const StateSpace& system, std::complex<double> point, int output = 0, int input = 0);

Eigen::VectorXcd poles(const StateSpace& system);
double max_real_part(const Eigen::MatrixXd& a);     // continuous stability: < 0
double spectral_radius(const Eigen::MatrixXd& a);   // discrete stability: < 1

// Tustin (bilinear) with pre-warping: s = k (z - 1)/(z + 1), k = w / tan(w T / 2), so the
// discrete response equals the continuous one exactly at w (w = 0: k = 2/T, no pre-warp).
StateSpace tustin(const StateSpace& continuous, double period, double prewarp_rad_per_s);
// The inverse map with the same k.
StateSpace inverse_tustin(const StateSpace& discrete, double period, double prewarp_rad_per_s);

// Zero-order-hold discretisation: exp([A B; 0 0] T) = [Phi Gamma; 0 I], C and D unchanged.
StateSpace zero_order_hold(const StateSpace& continuous, double period);

}  // namespace rths::host
