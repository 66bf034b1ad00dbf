// The H-infinity loop-shaping synthesis (host-tools/design/ncf_loop_shaping) against SLICOT,
// the reference library of MATLAB's and Octave's robust-control tools: gamma_min from the two
// Riccati equations solved by SB02OD (deflating subspaces, a method of its own), and the central
// controller's frequency response against SB10ID's (the McFarlane-Glover procedure), for the
// thesis design and two other plants. Agreement to 1e-6 relative.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "host-tools/design/design_file.hpp"
#include "host-tools/design/h_infinity_design.hpp"
#include "host-tools/design/ncf_loop_shaping.hpp"
#include "tests/slicot/slicot_routines.hpp"

namespace rths::host {
namespace {

constexpr double kRelativeTolerance = 1e-6;

// The stabilising solution of A'X + XA - X B B' X + C'C = 0 (R = I) from SB02OD.
Eigen::MatrixXd slicot_riccati(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, const Eigen::MatrixXd& c) {
  const int n = int(a.rows()), m = int(b.cols()), p = int(c.rows());
  const Eigen::MatrixXd q = c.transpose() * c;
  const Eigen::MatrixXd r = Eigen::MatrixXd::Identity(m, m);
  const double l = 0, tol = 0;
  Eigen::MatrixXd x(n, n), s(2 * n + m, 2 * n + m), t(2 * n + m, 2 * n), u(2 * n, 2 * n);
  std::vector<double> alfar(2 * n), alfai(2 * n), beta(2 * n);
  const int ldwork = std::max({7 * (2 * n + 1) + 16, 16 * n, 2 * n + m, 3 * m}) * 50;
  std::vector<double> dwork(ldwork);
  std::vector<int> iwork(std::max({1, m, 2 * n})), bwork(2 * n);
  const int lds = 2 * n + m, ldt = 2 * n + m, ldu = 2 * n, ldl = 1;
  double rcond = 0;
  int info = -99;
  sb02od_("C", "B", "N", "U", "Z", "S", &n, &m, &p, a.data(), &n, b.data(), &n, q.data(), &n, r.data(), &m, &l, &ldl, &rcond,
          x.data(), &n, alfar.data(), alfai.data(), beta.data(), s.data(), &lds, t.data(), &ldt, u.data(), &ldu, &tol,
          iwork.data(), dwork.data(), &ldwork, bwork.data(), &info, 1, 1, 1, 1, 1, 1);
  EXPECT_EQ(info, 0) << "SB02OD failed";
  return x;
}

// gamma_min = sqrt(1 + lambda_max(X Z)) with X (control) and Z (filter) both from SB02OD.
double slicot_gamma_min(const StateSpace& g) {
  const Eigen::MatrixXd x = slicot_riccati(g.a, g.b, g.c);
  const Eigen::MatrixXd z = slicot_riccati(g.a.transpose(), g.c.transpose(), g.b.transpose());
  const Eigen::VectorXcd eigenvalues = Eigen::EigenSolver<Eigen::MatrixXd>(x * z).eigenvalues();
  double largest = 0;
  for (const auto& value : eigenvalues) largest = std::max(largest, value.real());
  return std::sqrt(1 + largest);
}

// SB10ID's central controller at gamma = factor * gamma_min, in its positive-feedback convention.
StateSpace slicot_controller(const StateSpace& g, double factor) {
  const int n = g.states(), m = g.inputs(), np = g.outputs();
  Eigen::MatrixXd ak(n, n), bk(n, np), ck(m, n), dk(m, np);
  const int ldwork = 10 * n * n + m * m + np * np + 2 * m * n + 2 * n * np + 4 * n + 5 + std::max(1, 4 * n * n + 8 * n);
  std::vector<double> dwork(std::size_t(ldwork) * 4);
  const int ldwork_given = int(dwork.size());
  std::vector<int> iwork(std::max({2 * n, n * n, m, np})), bwork(2 * n);
  double rcond[2] = {0, 0};
  int nk = 0, info = -99;
  sb10id_(&n, &m, &np, g.a.data(), &n, g.b.data(), &n, g.c.data(), &np, g.d.data(), &np, &factor, &nk, ak.data(), &n, bk.data(), &n,
          ck.data(), &m, dk.data(), &m, rcond, iwork.data(), dwork.data(), &ldwork_given, bwork.data(), &info);
  EXPECT_EQ(info, 0) << "SB10ID failed";
  StateSpace k;
  k.a = ak.topLeftCorner(nk, nk);
  k.b = bk.topRows(nk);
  k.c = ck.leftCols(nk);
  k.d = dk;
  return k;
}

std::vector<double> log_spaced_hz(double from, double to, int count) {
  std::vector<double> hz;
  for (int i = 0; i < count; ++i) hz.push_back(from * std::pow(to / from, double(i) / (count - 1)));
  return hz;
}

// gamma_min and the controller of ours against SLICOT's on the shaped plant `g`.
void expect_agreement(const std::string& name, const StateSpace& g, const NcfResult& ours) {
  SCOPED_TRACE(name);
  const double reference_gamma_min = slicot_gamma_min(g);
  EXPECT_NEAR(ours.gamma_min, reference_gamma_min, kRelativeTolerance * reference_gamma_min);
  const StateSpace reference = slicot_controller(g, ours.gamma / ours.gamma_min);
  EXPECT_EQ(reference.states(), ours.controller.states());
  // Ours is in the negative-feedback convention (u = -K y), SLICOT's in the positive one.
  double worst = 0;
  for (double hz : log_spaced_hz(1e-2, 1e3, 61)) {
    const std::complex<double> s(0, 2 * M_PI * hz);
    const std::complex<double> expected = -siso_response(reference, s);
    const std::complex<double> found = siso_response(ours.controller, s);
    const double relative = std::abs(found - expected) / std::abs(expected);
    worst = std::max(worst, relative);
    EXPECT_LT(relative, kRelativeTolerance) << "at " << hz << " Hz: ours " << found << ", SLICOT " << expected;
  }
  std::printf("%s: gamma_min %.10f (SLICOT %.10f), worst relative controller difference %.2e over 0.01-1000 Hz\n",
              name.c_str(), ours.gamma_min, reference_gamma_min, worst);
}

TEST(SlicotCrossCheck, ThesisDesign) {
  const HInfinityDesign design = design_h_infinity_from_file(std::string(RTHS_SOURCE_DIR) + "/examples/designs/thesis-hinf.json");
  expect_agreement("thesis design", design.shaped_plant, design.ncf);
}

TEST(SlicotCrossCheck, OpenLoopUnstablePlant) {
  // G = 40 / ((s - 2)(s^2 + 6 s + 25)): one unstable pole, a lightly damped pair.
  const StateSpace g = realise({40.0}, multiply({1.0, -2.0}, {1.0, 6.0, 25.0}));
  expect_agreement("unstable plant", g, ncf_synthesis(g, 1.2));
}

TEST(SlicotCrossCheck, TwoModePlantWithLagWeight) {
  // Gs = W G with W = 5 (s + 2) / (s + 0.01) (a lag: high gain at low frequency) and G two
  // lightly damped modes (3 and 11 Hz, damping 0.05 and 0.02).
  const double w1 = 2 * M_PI * 3, w2 = 2 * M_PI * 11;
  const Polynomial plant_denominator = multiply({1.0, 2 * 0.05 * w1, w1 * w1}, {1.0, 2 * 0.02 * w2, w2 * w2});
  const Polynomial numerator = scale(multiply({1.0, 2.0}, {w1 * w1 * w2 * w2}), 5.0);
  const StateSpace g = realise(numerator, multiply(plant_denominator, {1.0, 0.01}));
  expect_agreement("two-mode plant with lag weight", g, ncf_synthesis(g, 1.1));
}

}  // namespace
}  // namespace rths::host
