// The Riccati solvers by two independent routes, their residuals, and gamma_min two ways.
#include <gtest/gtest.h>

#include <random>

#include "host-tools/design/ncf_loop_shaping.hpp"
#include "host-tools/control_math/riccati.hpp"

namespace rths::host {
namespace {

TEST(Riccati, ScalarEquationHasTheClosedFormSolution) {
  // 2 a x - g x^2 + q = 0, stabilising root x = (a + sqrt(a^2 + g q)) / g.
  const double a = 0.7, g = 2.0, q = 3.0;
  Eigen::MatrixXd A(1, 1), G(1, 1), Q(1, 1);
  A << a;
  G << g;
  Q << q;
  const double expected = (a + std::sqrt(a * a + g * q)) / g;
  EXPECT_NEAR(solve_riccati_eigenvectors(A, G, Q).x(0, 0), expected, 1e-12);
  EXPECT_NEAR(solve_riccati_sign(A, G, Q).x(0, 0), expected, 1e-12);
}

TEST(Riccati, EigenvectorAndSignRoutesAgreeOnRandomSystems) {
  std::mt19937 random(7);
  std::normal_distribution<double> normal(0.0, 1.0);
  for (int trial = 0; trial < 20; ++trial) {
    const int n = 2 + trial % 6;
    Eigen::MatrixXd a(n, n), b(n, 1), c(1, n);
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < n; ++j) a(i, j) = normal(random);
      b(i, 0) = normal(random);
      c(0, i) = normal(random);
    }
    const Eigen::MatrixXd g = b * b.transpose(), q = c.transpose() * c + 0.1 * Eigen::MatrixXd::Identity(n, n);
    const RiccatiSolution first = solve_riccati_eigenvectors(a, g, q);
    const RiccatiSolution second = solve_riccati_sign(a, g, q);
    EXPECT_LT(first.relative_residual, 1e-10) << "trial " << trial;
    EXPECT_LT(second.relative_residual, 1e-10) << "trial " << trial;
    EXPECT_LT(first.closed_loop_max_real, 0) << "trial " << trial;
    EXPECT_LT(second.closed_loop_max_real, 0) << "trial " << trial;
    EXPECT_LT((first.x - second.x).norm(), 1e-8 * (1 + first.x.norm())) << "trial " << trial;
  }
}

TEST(Riccati, UncontrollableUnstableModeIsRefused) {
  Eigen::MatrixXd a(2, 2), g = Eigen::MatrixXd::Zero(2, 2), q = Eigen::MatrixXd::Zero(2, 2);
  a << 1, 0, 0, -1;  // unstable mode, no input at all: no stabilising solution
  EXPECT_THROW(solve_riccati_eigenvectors(a, g, q), std::runtime_error);
}

TEST(NcfGammaMin, FirstOrderPlantMatchesTheAnalyticValue) {
  // G = 1/(s + a): both Riccati equations read -2 a x - x^2 + 1 = 0, so
  // x = z = sqrt(a^2 + 1) - a and gamma_min = sqrt(1 + x z).
  const double a = 2.0;
  StateSpace g;
  g.a = Eigen::MatrixXd::Constant(1, 1, -a);
  g.b = Eigen::MatrixXd::Constant(1, 1, 1.0);
  g.c = Eigen::MatrixXd::Constant(1, 1, 1.0);
  g.d = Eigen::MatrixXd::Zero(1, 1);
  const double x = std::sqrt(a * a + 1) - a;
  const NcfResult r = ncf_synthesis(g, 1.1);
  EXPECT_NEAR(r.gamma_min, std::sqrt(1 + x * x), 1e-12);
  EXPECT_NEAR(ncf_gamma_min_sign_route(g), std::sqrt(1 + x * x), 1e-12);
}

}  // namespace
}  // namespace rths::host
