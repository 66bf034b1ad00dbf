#include "host-tools/control_math/riccati.hpp"

#include <unsupported/Eigen/KroneckerProduct>

#include <cmath>
#include <stdexcept>
#include <vector>

namespace rths::host {
namespace {

Eigen::MatrixXd hamiltonian(const Eigen::MatrixXd& a, const Eigen::MatrixXd& g, const Eigen::MatrixXd& q) {
  const int n = static_cast<int>(a.rows());
  Eigen::MatrixXd h(2 * n, 2 * n);
  h << a, -g, -q, -a.transpose();
  return h;
}

void check_dimensions(const Eigen::MatrixXd& a, const Eigen::MatrixXd& g, const Eigen::MatrixXd& q) {
  const auto n = a.rows();
  if (a.cols() != n || g.rows() != n || g.cols() != n || q.rows() != n || q.cols() != n)
    throw std::invalid_argument("riccati: A, G, Q must be square and of one size");
  if (!a.allFinite() || !g.allFinite() || !q.allFinite()) throw std::invalid_argument("riccati: non-finite data");
}

}  // namespace

void evaluate_riccati(const Eigen::MatrixXd& a, const Eigen::MatrixXd& g, const Eigen::MatrixXd& q, RiccatiSolution& s) {
  const Eigen::MatrixXd& x = s.x;
  const Eigen::MatrixXd r = a.transpose() * x + x * a - x * g * x + q;
  s.residual = r.norm();
  const double size = (a.transpose() * x).norm() + (x * a).norm() + (x * g * x).norm() + q.norm();
  s.relative_residual = size > 0 ? s.residual / size : s.residual;
  const Eigen::MatrixXd closed = a - g * x;
  s.closed_loop_max_real =
      closed.rows() ? Eigen::EigenSolver<Eigen::MatrixXd>(closed, false).eigenvalues().real().maxCoeff() : -INFINITY;
}

RiccatiSolution solve_riccati_eigenvectors(const Eigen::MatrixXd& a, const Eigen::MatrixXd& g, const Eigen::MatrixXd& q) {
  check_dimensions(a, g, q);
  const int n = static_cast<int>(a.rows());
  const Eigen::MatrixXd h = hamiltonian(a, g, q);
  Eigen::ComplexEigenSolver<Eigen::MatrixXcd> solver(h.cast<std::complex<double>>());
  if (solver.info() != Eigen::Success) throw std::runtime_error("riccati: Hamiltonian eigen-decomposition failed");
  const double scale = std::max(1.0, h.norm());
  Eigen::MatrixXcd stable(2 * n, n);
  int count = 0;
  for (int i = 0; i < 2 * n; ++i) {
    const double re = solver.eigenvalues()(i).real();
    // Round-off puts a truly imaginary eigenvalue within a few hundred eps of ||H|| of the axis;
    // a lightly damped mode of the shaped plant (a damping floor keeps one there: damping 0.004
    // at 400 Hz is a real part of 10 against ||H|| ~ 1e11) is far outside that.
    if (std::abs(re) < 1e-13 * scale)
      throw std::runtime_error("riccati: Hamiltonian has eigenvalues on the imaginary axis (not stabilisable/detectable)");
    if (re < 0) {
      if (count == n) throw std::runtime_error("riccati: more than n stable Hamiltonian eigenvalues");
      stable.col(count++) = solver.eigenvectors().col(i);
    }
  }
  if (count != n) throw std::runtime_error("riccati: fewer than n stable Hamiltonian eigenvalues");
  const Eigen::MatrixXcd u1 = stable.topRows(n), u2 = stable.bottomRows(n);
  const Eigen::FullPivLU<Eigen::MatrixXcd> lu(u1.transpose());
  if (!lu.isInvertible()) throw std::runtime_error("riccati: stable subspace is not a graph (U1 singular)");
  // X = U2 U1^-1  <=>  U1' X' = U2'
  const Eigen::MatrixXcd x_complex = lu.solve(u2.transpose()).transpose();
  RiccatiSolution s;
  s.x = x_complex.real();
  s.x = 0.5 * (s.x + s.x.transpose());
  evaluate_riccati(a, g, q, s);
  // Newton refinement (Kleinman): with Ac = A - G X and R(X) the residual, the correction
  // solves Ac' dX + dX Ac = -R(X). One or two steps take the eigenvector solution's round-off
  // (~1e-10 relative for the thesis's shaped plant) to near machine precision; a step is kept
  // only if it lowers the residual.
  for (int step = 0; step < 3; ++step) {
    const Eigen::MatrixXd closed = a - g * s.x;
    const Eigen::MatrixXd residual = a.transpose() * s.x + s.x * a - s.x * g * s.x + q;
    const Eigen::MatrixXd identity = Eigen::MatrixXd::Identity(n, n);
    const Eigen::MatrixXd big = Eigen::kroneckerProduct(identity, closed.transpose()) +
                                Eigen::kroneckerProduct(closed.transpose(), identity);
    const Eigen::VectorXd rhs = -Eigen::Map<const Eigen::VectorXd>(residual.data(), n * n);
    const Eigen::VectorXd delta = big.partialPivLu().solve(rhs);
    RiccatiSolution candidate;
    candidate.x = s.x + Eigen::Map<const Eigen::MatrixXd>(delta.data(), n, n);
    candidate.x = 0.5 * (candidate.x + candidate.x.transpose());
    evaluate_riccati(a, g, q, candidate);
    if (!(candidate.residual < s.residual)) break;
    candidate.iterations = step + 1;
    s = candidate;
  }
  return s;
}

RiccatiSolution solve_riccati_sign(const Eigen::MatrixXd& a, const Eigen::MatrixXd& g, const Eigen::MatrixXd& q) {
  check_dimensions(a, g, q);
  const int n = static_cast<int>(a.rows());
  Eigen::MatrixXd z = hamiltonian(a, g, q);
  RiccatiSolution s;
  constexpr int kMostIterations = 100;  // quadratic convergence takes ~10-20 from a scaled start
  bool converged = false;
  for (int iteration = 1; iteration <= kMostIterations; ++iteration) {
    const Eigen::PartialPivLU<Eigen::MatrixXd> lu(z);
    const double log_det = lu.matrixLU().diagonal().array().abs().log().sum();
    if (!std::isfinite(log_det)) throw std::runtime_error("riccati (sign): singular iterate (eigenvalues on the imaginary axis)");
    const double c = std::exp(-log_det / (2.0 * 2 * n));
    const Eigen::MatrixXd next = 0.5 * (c * z + lu.inverse() / c);
    const double change = (next - z).norm() / std::max(1.0, next.norm());
    z = next;
    s.iterations = iteration;
    if (!std::isfinite(change)) throw std::runtime_error("riccati (sign): the iteration overflowed");
    if (change < 1e-13) {
      converged = true;
      break;
    }
  }
  if (!converged)
    throw std::runtime_error("riccati (sign): did not converge in " + std::to_string(kMostIterations) + " iterations");
  Eigen::MatrixXd left(2 * n, n), right(2 * n, n);
  left << z.topRightCorner(n, n), z.bottomRightCorner(n, n) + Eigen::MatrixXd::Identity(n, n);
  right << -(z.topLeftCorner(n, n) + Eigen::MatrixXd::Identity(n, n)), -z.bottomLeftCorner(n, n);
  s.x = left.colPivHouseholderQr().solve(right);
  s.x = 0.5 * (s.x + s.x.transpose());
  evaluate_riccati(a, g, q, s);
  return s;
}

}  // namespace rths::host
