#include "host-tools/control_math/linear_system.hpp"

#include <cmath>
#include <stdexcept>
#include <unsupported/Eigen/MatrixFunctions>

namespace rths::host {

StateSpace gain_system(double gain) {
  StateSpace s;
  s.a = Eigen::MatrixXd::Zero(0, 0);
  s.b = Eigen::MatrixXd::Zero(0, 1);
  s.c = Eigen::MatrixXd::Zero(1, 0);
  s.d = Eigen::MatrixXd::Constant(1, 1, gain);
  return s;
}

StateSpace realise(const Polynomial& numerator_in, const Polynomial& denominator_in) {
  const Polynomial den = trim_leading_zeros(denominator_in);
  const Polynomial num_trimmed = trim_leading_zeros(numerator_in);
  const int n = static_cast<int>(den.size()) - 1;
  const int m = static_cast<int>(num_trimmed.size()) - 1;
  if (den[0] == 0.0) throw std::invalid_argument("denominator is zero");
  if (m > n) throw std::invalid_argument("improper transfer function (numerator degree " + std::to_string(m) +
                                         " > denominator degree " + std::to_string(n) + ")");
  // Pad the numerator to n + 1 coefficients, normalise to a monic denominator.
  Polynomial num(n + 1, 0.0);
  for (int i = 0; i <= m; ++i) num[n - m + i] = num_trimmed[i] / den[0];
  StateSpace s;
  s.a = Eigen::MatrixXd::Zero(n, n);
  s.b = Eigen::MatrixXd::Zero(n, 1);
  s.c = Eigen::MatrixXd::Zero(1, n);
  s.d = Eigen::MatrixXd::Constant(1, 1, num[0]);
  // States x_i = s^i v (i = 0..n-1), v = u / den: x_{n-1}' = -sum a_i x_i + u.
  for (int i = 0; i + 1 < n; ++i) s.a(i, i + 1) = 1.0;
  for (int i = 0; i < n; ++i) {
    const double a_i = den[n - i] / den[0];  // coefficient of s^i
    s.a(n - 1, i) = -a_i;
    // y = b_n u + sum (b_i - b_n a_i) x_i
    s.c(0, i) = num[n - i] - num[0] * a_i;
  }
  if (n > 0) s.b(n - 1, 0) = 1.0;
  return balance_diagonally(s);
}

StateSpace balance_diagonally(const StateSpace& system) {
  StateSpace s = system;
  const int n = s.states();
  if (n == 0) return s;
  // A non-finite entry (coefficients so large or small that the realisation overflowed) would
  // spin the power-of-two search below for ever (inf / 2 is inf).
  if (!s.a.allFinite() || !s.b.allFinite() || !s.c.allFinite() || !s.d.allFinite())
    throw std::invalid_argument("balancing: the state-space model is not finite (coefficients out of range?)");
  // Finite row and column sums differ by at most 2^2100, so the factor is found in fewer than
  // kMostFactorSteps halvings; 100 sweeps are far more than balancing needs (each sweep that
  // changes something lowers the norm by 5 %).
  constexpr int kMostSweeps = 100;
  constexpr int kMostFactorSteps = 1100;
  Eigen::VectorXd t = Eigen::VectorXd::Ones(n);
  for (int sweep = 0;; ++sweep) {
    if (sweep == kMostSweeps)
      throw std::runtime_error("balancing did not converge in " + std::to_string(kMostSweeps) + " sweeps");
    bool changed = false;
    for (int i = 0; i < n; ++i) {
      double row = 0, column = 0;
      for (int j = 0; j < n; ++j) {
        if (j == i) continue;
        row += std::abs(s.a(i, j));
        column += std::abs(s.a(j, i));
      }
      if (row == 0 || column == 0) continue;
      if (!std::isfinite(row) || !std::isfinite(column))
        throw std::invalid_argument("balancing: a row or column sum of the state matrix overflows");
      double f = 1.0;
      const double target = row + column;
      for (int step = 0; column < row / 2 && step < kMostFactorSteps; ++step) { column *= 2; row /= 2; f *= 2; }
      for (int step = 0; column >= row * 2 && step < kMostFactorSteps; ++step) { column /= 2; row *= 2; f /= 2; }
      if ((row + column) < 0.95 * target) {
        changed = true;
        t(i) *= f;
        // x_i -> x_i / f: row i scaled by 1/f, column i by f.
        s.a.row(i) /= f;
        s.a.col(i) *= f;
        s.b.row(i) /= f;
        s.c.col(i) *= f;
      }
    }
    if (!changed) break;
  }
  if (!s.a.allFinite() || !s.b.allFinite() || !s.c.allFinite())
    throw std::invalid_argument("balancing: the balanced model is not finite (coefficients out of range?)");
  return s;
}

StateSpace series(const StateSpace& first, const StateSpace& second) {
  if (first.outputs() != second.inputs()) throw std::invalid_argument("series: dimension mismatch");
  const int n1 = first.states(), n2 = second.states();
  StateSpace s;
  s.a = Eigen::MatrixXd::Zero(n1 + n2, n1 + n2);
  s.a.topLeftCorner(n1, n1) = first.a;
  s.a.bottomLeftCorner(n2, n1) = second.b * first.c;
  s.a.bottomRightCorner(n2, n2) = second.a;
  s.b = Eigen::MatrixXd(n1 + n2, first.inputs());
  s.b.topRows(n1) = first.b;
  s.b.bottomRows(n2) = second.b * first.d;
  s.c = Eigen::MatrixXd(second.outputs(), n1 + n2);
  s.c.leftCols(n1) = second.d * first.c;
  s.c.rightCols(n2) = second.c;
  s.d = second.d * first.d;
  return s;
}

Eigen::MatrixXcd frequency_response(const StateSpace& system, std::complex<double> point) {
  const int n = system.states();
  Eigen::MatrixXcd result = system.d.cast<std::complex<double>>();
  if (n == 0) return result;
  Eigen::MatrixXcd m = -system.a.cast<std::complex<double>>();
  m.diagonal().array() += point;
  result += system.c.cast<std::complex<double>>() * m.partialPivLu().solve(system.b.cast<std::complex<double>>());
  return result;
}

std::complex<double> siso_response(const StateSpace& system, std::complex<double> point, int output, int input) {
  const int n = system.states();
  std::complex<double> result = system.d(output, input);
  if (n == 0) return result;
  Eigen::MatrixXcd m = -system.a.cast<std::complex<double>>();
  m.diagonal().array() += point;
  const Eigen::VectorXcd x = m.partialPivLu().solve(system.b.col(input).cast<std::complex<double>>());
  return result + (system.c.row(output).cast<std::complex<double>>() * x)(0, 0);
}

Eigen::VectorXcd poles(const StateSpace& system) {
  if (system.states() == 0) return Eigen::VectorXcd(0);
  return Eigen::EigenSolver<Eigen::MatrixXd>(system.a, false).eigenvalues();
}

double max_real_part(const Eigen::MatrixXd& a) {
  if (a.rows() == 0) return -INFINITY;
  return Eigen::EigenSolver<Eigen::MatrixXd>(a, false).eigenvalues().real().maxCoeff();
}

double spectral_radius(const Eigen::MatrixXd& a) {
  if (a.rows() == 0) return 0.0;
  return Eigen::EigenSolver<Eigen::MatrixXd>(a, false).eigenvalues().cwiseAbs().maxCoeff();
}

namespace {
double tustin_constant(double period, double prewarp) {
  if (!(period > 0)) throw std::invalid_argument("tustin: period must be positive");
  if (prewarp <= 0) return 2.0 / period;
  if (prewarp * period / 2 >= M_PI / 2) throw std::invalid_argument("tustin: pre-warp frequency at or above Nyquist");
  return prewarp / std::tan(prewarp * period / 2);
}
}  // namespace

StateSpace tustin(const StateSpace& c, double period, double prewarp) {
  const double k = tustin_constant(period, prewarp);
  const int n = c.states();
  StateSpace d = c;
  if (n == 0) return d;
  const Eigen::MatrixXd identity = Eigen::MatrixXd::Identity(n, n);
  const Eigen::PartialPivLU<Eigen::MatrixXd> lu(identity - c.a / k);
  d.a = lu.solve(identity + c.a / k);
  const Eigen::MatrixXd m_b = lu.solve(c.b);
  d.b = (2.0 / k) * m_b;
  d.c = c.c * lu.inverse();
  d.d = c.d + c.c * m_b / k;
  return d;
}

StateSpace inverse_tustin(const StateSpace& d, double period, double prewarp) {
  const double k = tustin_constant(period, prewarp);
  const int n = d.states();
  StateSpace c = d;
  if (n == 0) return c;
  const Eigen::MatrixXd identity = Eigen::MatrixXd::Identity(n, n);
  const Eigen::PartialPivLU<Eigen::MatrixXd> lu(d.a + identity);  // (Ad + I)^-1
  const Eigen::MatrixXd inverse = lu.inverse();
  c.a = k * (d.a - identity) * inverse;
  c.b = k * inverse * d.b;
  c.c = 2.0 * d.c * inverse;
  c.d = d.d - d.c * inverse * d.b;
  return c;
}

StateSpace zero_order_hold(const StateSpace& c, double period) {
  const int n = c.states(), m = c.inputs();
  Eigen::MatrixXd augmented = Eigen::MatrixXd::Zero(n + m, n + m);
  augmented.topLeftCorner(n, n) = c.a * period;
  augmented.topRightCorner(n, m) = c.b * period;
  const Eigen::MatrixXd exponential = augmented.exp();
  StateSpace d = c;
  d.a = exponential.topLeftCorner(n, n);
  d.b = exponential.topRightCorner(n, m);
  return d;
}

}  // namespace rths::host
