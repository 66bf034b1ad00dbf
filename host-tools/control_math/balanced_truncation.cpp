#include "host-tools/control_math/balanced_truncation.hpp"

#include <cmath>
#include <stdexcept>
#include <string>
#include <unsupported/Eigen/KroneckerProduct>

namespace rths::host {

Eigen::MatrixXd solve_lyapunov(const Eigen::MatrixXd& a, const Eigen::MatrixXd& q) {
  const int n = static_cast<int>(a.rows());
  const Eigen::MatrixXd identity = Eigen::MatrixXd::Identity(n, n);
  // vec(A X + X A') = (I kron A + A kron I) vec(X)
  const Eigen::MatrixXd big = Eigen::kroneckerProduct(identity, a) + Eigen::kroneckerProduct(a, identity);
  const Eigen::VectorXd rhs = -Eigen::Map<const Eigen::VectorXd>(q.data(), n * n);
  const Eigen::VectorXd solution = big.partialPivLu().solve(rhs);
  Eigen::MatrixXd x = Eigen::Map<const Eigen::MatrixXd>(solution.data(), n, n);
  return 0.5 * (x + x.transpose());
}

namespace {
// A factor L with M = L L' for a symmetric positive semi-definite M (eigenvalues clipped at 0).
Eigen::MatrixXd square_root_factor(const Eigen::MatrixXd& m) {
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver(m);
  const Eigen::VectorXd values = solver.eigenvalues().cwiseMax(0.0).cwiseSqrt();
  return solver.eigenvectors() * values.asDiagonal();
}
}  // namespace

ReducedModel balanced_truncation(const StateSpace& s, int order) {
  const int n = s.states();
  if (order < 1 || order > n)
    throw std::invalid_argument("reduced order must be 1.." + std::to_string(n) + ", found " + std::to_string(order));
  if (!(max_real_part(s.a) < 0))
    throw std::invalid_argument("balanced truncation needs a stable system (the controller has a pole in the right half-plane)");
  const Eigen::MatrixXd p = solve_lyapunov(s.a, s.b * s.b.transpose());
  const Eigen::MatrixXd q = solve_lyapunov(s.a.transpose(), s.c.transpose() * s.c);
  const Eigen::MatrixXd lp = square_root_factor(p), lq = square_root_factor(q);
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(lq.transpose() * lp, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Eigen::VectorXd sigma = svd.singularValues();
  ReducedModel r;
  for (int i = 0; i < n; ++i) r.hankel_singular_values.push_back(sigma(i));
  for (int i = order; i < n; ++i) r.error_bound += 2 * sigma(i);
  if (!(sigma(order - 1) > 0)) throw std::invalid_argument("reduced order exceeds the minimal order");
  const Eigen::VectorXd inverse_root = sigma.head(order).cwiseSqrt().cwiseInverse();
  const Eigen::MatrixXd t = lp * svd.matrixV().leftCols(order) * inverse_root.asDiagonal();
  const Eigen::MatrixXd t_left = inverse_root.asDiagonal() * svd.matrixU().leftCols(order).transpose() * lq.transpose();
  r.system.a = t_left * s.a * t;
  r.system.b = t_left * s.b;
  r.system.c = s.c * t;
  r.system.d = s.d;
  return r;
}

}  // namespace rths::host
