#include "host-tools/design/reference_prefilter.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "host-tools/analysis/rths_loop_model.hpp"
#include "host-tools/design/butterworth_filter.hpp"
#include "host-tools/design/fixed_point_scaling.hpp"

namespace rths::host {
namespace {

using Row = Eigen::RowVectorXd;
using Complex = std::complex<double>;

[[noreturn]] void bad_reference_path(const std::string& field, const std::string& what) {
  throw std::invalid_argument("reference_path." + field + ": " + what);
}

// Real factors of a root list (conjugate pairs kept together): quadratics z^2 - 2 Re z + |r|^2
// for complex pairs and for two real roots at a time, at most one linear factor left over;
// ordered by the roots' angle so that section i of the numerator meets a like denominator.
struct Factor {
  Polynomial polynomial;
  double angle;
};

std::vector<Factor> real_factors(std::vector<Complex> roots) {
  std::vector<Factor> quadratics;
  std::vector<double> reals;
  for (const Complex& r : roots) {
    if (std::abs(r.imag()) > 1e-9 * std::max(1.0, std::abs(r))) {
      if (r.imag() > 0) quadratics.push_back({{1.0, -2 * r.real(), std::norm(r)}, std::arg(r)});
    } else {
      reals.push_back(r.real());
    }
  }
  std::sort(reals.begin(), reals.end(), [](double a, double b) { return a > b; });  // near z = 1 first
  std::size_t i = 0;
  for (; i + 1 < reals.size(); i += 2) {
    const double a = reals[i], b = reals[i + 1];
    quadratics.push_back({{1.0, -(a + b), a * b}, a < 0 || b < 0 ? M_PI : 0.0});
  }
  std::stable_sort(quadratics.begin(), quadratics.end(), [](const Factor& x, const Factor& y) { return x.angle < y.angle; });
  if (i < reals.size()) quadratics.push_back({{1.0, -reals[i]}, reals[i] < 0 ? M_PI : 0.0});
  return quadratics;
}

// A discrete system's zeros for relative degree d (C A^k B = 0 for k < d - 1): the eigenvalues
// of A - B C A^d / (C A^(d-1) B), without the d that this projection puts at z = 0.
std::vector<Complex> zeros_of(const StateSpace& s, int d) {
  Eigen::MatrixXd power = Eigen::MatrixXd::Identity(s.states(), s.states());
  for (int k = 0; k < d - 1; ++k) power = power * s.a;
  const double markov = (s.c * power * s.b)(0, 0);
  const Eigen::MatrixXd zero_dynamics = s.a - s.b * (s.c * power * s.a) / markov;
  const Eigen::VectorXcd eigenvalues = zero_dynamics.eigenvalues();
  std::vector<Complex> all(eigenvalues.data(), eigenvalues.data() + eigenvalues.size());
  std::sort(all.begin(), all.end(), [](const Complex& a, const Complex& b) { return std::abs(a) < std::abs(b); });
  return std::vector<Complex>(all.begin() + d, all.end());
}

int relative_degree(const StateSpace& s) {
  const double scale = s.c.norm() * s.b.norm();
  Eigen::MatrixXd power = Eigen::MatrixXd::Identity(s.states(), s.states());
  for (int d = 1; d <= s.states(); ++d) {
    if (std::abs((s.c * power * s.b)(0, 0)) > 1e-12 * scale * std::pow(s.a.norm() + 1, d)) return d;
    power = power * s.a;
  }
  throw std::invalid_argument("the tracking transfer function is zero");
}

}  // namespace

StateSpace tracking_transfer(const StateSpace& plant_continuous, const CoefficientImage& image, int latency) {
  const double period = 1.0 / image.sample_rate_hz;
  const StateSpace plant = zero_order_hold(plant_continuous, period);
  const StateSpace filter = biquad_cascade_system(image.feedback_filter, image.filter_sections);
  const StateSpace controller = image_controller(image);
  const int np = plant.states(), nf = filter.states(), nc = controller.states();
  const int lp = 0, lf = np, lc = np + nf, ll = np + nf + nc, n = ll + latency, input = n;
  const auto zero = [&] { return Row::Zero(n + 1); };
  Row measured = zero();
  measured.segment(lp, np) = plant.c;
  Row filtered = filter.d(0, 0) * measured;
  if (nf) filtered.segment(lf, nf) += filter.c;
  Row desired = zero();
  desired(input) = 1;
  Row command = controller.d(0, 0) * desired + controller.d(0, 1) * filtered;
  if (nc) command.segment(lc, nc) += controller.c;
  Eigen::MatrixXd next = Eigen::MatrixXd::Zero(n, n + 1);
  Row applied = command;
  if (latency > 0) {
    applied = zero();
    applied(ll + latency - 1) = 1;
    next.row(ll) = command;
    for (int i = 1; i < latency; ++i) next(ll + i, ll + i - 1) = 1;
  }
  for (int i = 0; i < np; ++i) {
    Row r = plant.b(i, 0) * applied;
    r.segment(lp, np) += plant.a.row(i);
    next.row(lp + i) = r;
  }
  for (int i = 0; i < nf; ++i) {
    Row r = filter.b(i, 0) * measured;
    r.segment(lf, nf) += filter.a.row(i);
    next.row(lf + i) = r;
  }
  for (int i = 0; i < nc; ++i) {
    Row r = controller.b(i, 0) * desired + controller.b(i, 1) * filtered;
    r.segment(lc, nc) += controller.a.row(i);
    next.row(lc + i) = r;
  }
  StateSpace t;
  t.a = next.leftCols(n);
  t.b = next.rightCols(1);
  t.c = measured.head(n);
  t.d = Eigen::MatrixXd::Zero(1, 1);
  return t;
}

std::vector<double> phase_matching_fir(const std::vector<Complex>& not_inverted, int taps, double band_hz,
                                       double above_band_weight, double sample_rate_hz) {
  if (taps < 1 || taps > 16) bad_reference_path("fir_taps", "must be 1..16, found " + std::to_string(taps));
  if (!(band_hz > 0 && band_hz < sample_rate_hz / 2)) bad_reference_path("band_hz", "must be in (0, Nyquist)");
  if (!(above_band_weight >= 0)) bad_reference_path("above_band_weight", "must be >= 0");
  Complex static_gain = 1.0;
  for (const Complex& zeta : not_inverted) static_gain *= 1.0 - zeta;
  const auto b_u = [&](Complex q) {
    Complex v = 1.0;
    for (const Complex& zeta : not_inverted) v *= 1.0 - zeta * q;
    return v / static_gain;
  };
  const int in_band = 200, above = 400;
  Eigen::MatrixXd m(2 * (in_band + above), taps);
  Eigen::VectorXd target = Eigen::VectorXd::Zero(2 * (in_band + above));
  for (int k = 0; k < in_band + above; ++k) {
    const bool band = k < in_band;
    const double hz = band ? band_hz * k / (in_band - 1)
                           : band_hz + (sample_rate_hz / 2 - band_hz) * (k - in_band + 1) / above;
    const double weight = band ? 1.0 : std::sqrt(above_band_weight);
    const Complex q = std::polar(1.0, -2 * M_PI * hz / sample_rate_hz);
    const Complex base = b_u(q);
    for (int i = 0; i < taps; ++i) {
      const Complex a = weight * base * std::pow(q, i);
      m(2 * k, i) = a.real();
      m(2 * k + 1, i) = a.imag();
    }
    if (band) target(2 * k) = weight;
  }
  // min |M h - t|^2 subject to sum h = 1 (static gain exact): the KKT system.
  Eigen::MatrixXd kkt = Eigen::MatrixXd::Zero(taps + 1, taps + 1);
  kkt.topLeftCorner(taps, taps) = 2 * m.transpose() * m;
  kkt.block(0, taps, taps, 1).setOnes();
  kkt.block(taps, 0, 1, taps).setOnes();
  Eigen::VectorXd right(taps + 1);
  right.head(taps) = 2 * m.transpose() * target;
  right(taps) = 1;
  const Eigen::VectorXd solution = kkt.fullPivLu().solve(right);
  return std::vector<double>(solution.data(), solution.data() + taps);
}

ReferencePrefilter design_reference_prefilter(const StateSpace& plant_continuous, const CoefficientImage& image,
                                              int latency, const ReferencePathParameters& p) {
  if (!(p.invertible_radius > 0 && p.invertible_radius <= 1)) bad_reference_path("invertible_radius", "must be in (0, 1]");
  if (!(p.minimum_damping >= 0 && p.minimum_damping < 1)) bad_reference_path("minimum_damping", "must be in [0, 1)");
  const double rate = image.sample_rate_hz, period = 1.0 / rate;
  ReferencePrefilter r;
  r.tracking = tracking_transfer(plant_continuous, image, latency);
  if (spectral_radius(r.tracking.a) >= 1) throw std::invalid_argument("reference_path: the tracking loop is unstable");
  r.delay_ticks = relative_degree(r.tracking);
  const Eigen::VectorXcd poles_t = r.tracking.a.eigenvalues();
  r.tracking_poles.assign(poles_t.data(), poles_t.data() + poles_t.size());
  r.tracking_zeros = zeros_of(r.tracking, r.delay_ticks);
  std::vector<Complex> inverted;
  for (const Complex& zeta : r.tracking_zeros) {
    const Complex mode = std::log(zeta) * rate;  // s-plane equivalent of the zero
    const double damping = std::abs(zeta) > 0 ? -mode.real() / std::abs(mode) : 1.0;
    (std::abs(zeta) >= p.invertible_radius || damping < p.minimum_damping ? r.not_inverted : inverted).push_back(zeta);
  }
  r.fir = phase_matching_fir(r.not_inverted, p.fir_taps, p.band_hz, p.above_band_weight, rate);

  // P = K z^-d prod(z - p_i) / prod(z - zeta_inverted) * z^-m h(z^-1): the denominator gets
  // d + m roots at z = 0, so numerator and denominator have the degree n of T.
  std::vector<Complex> denominator_roots = inverted;
  denominator_roots.resize(r.tracking_poles.size(), Complex(0.0));
  const std::vector<Factor> numerator = real_factors(r.tracking_poles), denominator = real_factors(denominator_roots);
  if (numerator.size() != denominator.size()) throw std::logic_error("reference prefilter: unmatched factor counts");
  StateSpace chain = gain_system(1.0);
  for (std::size_t i = 0; i < numerator.size(); ++i)
    chain = series(chain, realise(numerator[i].polynomial, denominator[i].polynomial));
  Polynomial fir_denominator(r.fir.size(), 0.0);
  fir_denominator[0] = 1.0;  // z^(L-1): h0 + h1 z^-1 + ... over z^(L-1)
  chain = series(chain, realise(Polynomial(r.fir.begin(), r.fir.end()), fir_denominator));
  const Complex unit = siso_response(chain, 1.0) * siso_response(r.tracking, 1.0);
  chain.c /= unit.real();
  chain.d /= unit.real();
  r.exact = balance_diagonally(chain);
  if (spectral_radius(r.exact.a) >= 1) throw std::invalid_argument("reference_path: the prefilter came out unstable");

  const int room = kMaxControllerOrder - image.controller_order;
  const int order = p.order > 0 ? p.order : room;
  if (order > room)
    bad_reference_path("order", std::to_string(order) + " states do not fit beside the controller's " + std::to_string(image.controller_order) +
                     " (the image holds " + std::to_string(kMaxControllerOrder) + ")");
  if (order >= r.exact.states()) {
    r.used = r.exact;
    return r;
  }
  if (order < 1) bad_reference_path("order", "no room beside the controller's " + std::to_string(image.controller_order) + " states");
  // Balanced truncation in discrete time through the bilinear map (Hankel singular values and
  // the H-infinity error bound are invariant under it).
  const ReducedModel reduced = balanced_truncation(inverse_tustin(r.exact, period, 0.0), order);
  r.hankel_singular_values = reduced.hankel_singular_values;
  r.reduction_error_bound = reduced.error_bound;
  StateSpace used = tustin(reduced.system, period, 0.0);
  // Keep the static gain exact after the truncation (it is the one figure integral action
  // would otherwise be needed for).
  const Complex unit_used = siso_response(used, 1.0) * siso_response(r.tracking, 1.0);
  used.c /= unit_used.real();
  used.d /= unit_used.real();
  r.used = balance_diagonally(used);
  return r;
}

CoefficientImage with_reference_prefilter(const CoefficientImage& image, const StateSpace& prefilter) {
  const StateSpace c = image_controller(image);
  const int np = prefilter.states(), nc = c.states(), n = np + nc;
  if (n > kMaxControllerOrder)
    throw std::invalid_argument("reference_path.order: prefilter and controller have " + std::to_string(n) +
                                " states, the image holds " + std::to_string(kMaxControllerOrder));
  // x_c = C (P x_d - F x_m) with C's own two columns: the desired column now takes P's output.
  StateSpace m;
  m.a = Eigen::MatrixXd::Zero(n, n);
  m.b = Eigen::MatrixXd::Zero(n, 2);
  m.c = Eigen::MatrixXd::Zero(1, n);
  m.d = Eigen::MatrixXd::Zero(1, 2);
  m.a.topLeftCorner(np, np) = prefilter.a;
  m.a.bottomLeftCorner(nc, np) = c.b.col(0) * prefilter.c;
  m.a.bottomRightCorner(nc, nc) = c.a;
  m.b.block(0, 0, np, 1) = prefilter.b;
  m.b.block(np, 0, nc, 1) = c.b.col(0) * prefilter.d(0, 0);
  m.b.block(np, 1, nc, 1) = c.b.col(1);
  m.c.leftCols(np) = c.d(0, 0) * prefilter.c;
  m.c.rightCols(nc) = c.c;
  m.d << c.d(0, 0) * prefilter.d(0, 0), c.d(0, 1);
  CoefficientImage out = image;
  out.controller_order = static_cast<std::uint16_t>(n);
  for (int i = 0; i < kMaxControllerOrder; ++i) {
    for (int j = 0; j < kMaxControllerOrder; ++j) out.a[i][j] = i < n && j < n ? m.a(i, j) : 0.0;
    out.b[i][0] = i < n ? m.b(i, 0) : 0.0;
    out.b[i][1] = i < n ? m.b(i, 1) : 0.0;
    out.c[i] = i < n ? m.c(0, i) : 0.0;
    out.state_exponent[i] = 0;
  }
  out.d[0] = m.d(0, 0);
  out.d[1] = m.d(0, 1);
  scale_for_fixed_point(out);
  seal_coefficient_image(out);
  return out;
}

}  // namespace rths::host
