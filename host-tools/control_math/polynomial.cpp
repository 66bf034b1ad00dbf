#include "host-tools/control_math/polynomial.hpp"

#include <Eigen/Dense>
#include <algorithm>

namespace rths::host {

Polynomial trim_leading_zeros(const Polynomial& p) {
  std::size_t first = 0;
  while (first + 1 < p.size() && p[first] == 0.0) ++first;
  return Polynomial(p.begin() + static_cast<long>(first), p.end());
}

int degree(const Polynomial& p) { return static_cast<int>(trim_leading_zeros(p).size()) - 1; }

Polynomial multiply(const Polynomial& a, const Polynomial& b) {
  Polynomial result(a.size() + b.size() - 1, 0.0);
  for (std::size_t i = 0; i < a.size(); ++i)
    for (std::size_t j = 0; j < b.size(); ++j) result[i + j] += a[i] * b[j];
  return result;
}

Polynomial add(const Polynomial& a, const Polynomial& b) {
  const std::size_t n = std::max(a.size(), b.size());
  Polynomial result(n, 0.0);
  for (std::size_t i = 0; i < a.size(); ++i) result[n - a.size() + i] += a[i];
  for (std::size_t i = 0; i < b.size(); ++i) result[n - b.size() + i] += b[i];
  return result;
}

Polynomial scale(const Polynomial& p, double factor) {
  Polynomial result = p;
  for (double& c : result) c *= factor;
  return result;
}

std::complex<double> evaluate(const Polynomial& p, std::complex<double> x) {
  std::complex<double> sum = 0.0;
  for (double c : p) sum = sum * x + c;  // Horner
  return sum;
}

std::vector<std::complex<double>> roots(const Polynomial& p) {
  const Polynomial q = trim_leading_zeros(p);
  const int n = static_cast<int>(q.size()) - 1;
  std::vector<std::complex<double>> result;
  if (n < 1) return result;
  Eigen::MatrixXd companion = Eigen::MatrixXd::Zero(n, n);
  for (int j = 0; j < n; ++j) companion(0, j) = -q[j + 1] / q[0];
  for (int i = 1; i < n; ++i) companion(i, i - 1) = 1.0;
  Eigen::EigenSolver<Eigen::MatrixXd> solver(companion, false);
  for (int i = 0; i < n; ++i) result.push_back(solver.eigenvalues()(i));
  return result;
}

Polynomial from_roots(const std::vector<std::complex<double>>& roots) {
  std::vector<std::complex<double>> p{1.0};
  for (const auto& r : roots) {
    std::vector<std::complex<double>> next(p.size() + 1, 0.0);
    for (std::size_t i = 0; i < p.size(); ++i) {
      next[i] += p[i];
      next[i + 1] -= r * p[i];
    }
    p = next;
  }
  Polynomial result;
  for (const auto& c : p) result.push_back(c.real());
  return result;
}

Polynomial roll_off(double corner_rad_per_s, int count) {
  Polynomial result{1.0};
  for (int i = 0; i < count; ++i) result = multiply(result, {1.0 / corner_rad_per_s, 1.0});
  return result;
}

}  // namespace rths::host
