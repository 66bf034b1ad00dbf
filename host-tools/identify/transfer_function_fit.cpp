#include "host-tools/identify/transfer_function_fit.hpp"

#include <Eigen/Dense>
#include <cmath>
#include <complex>
#include <stdexcept>
#include <string>

#include "host-tools/design/loop_analysis.hpp"

namespace rths::host {

FitResult fit_transfer_function(const std::vector<double>& command, const std::vector<double>& displacement,
                                double sample_rate_hz, const FitOptions& o) {
  const std::size_t samples = command.size();
  if (samples != displacement.size()) throw std::invalid_argument("command and displacement records differ in length");
  if (samples < 256) throw std::invalid_argument("record too short (at least 256 samples)");
  for (std::size_t i = 0; i < samples; ++i)
    if (!std::isfinite(command[i]) || !std::isfinite(displacement[i]))
      throw std::invalid_argument("non-finite sample at row " + std::to_string(i));
  if (!(sample_rate_hz > 0) || !(sample_rate_hz <= kMostSampleRateHz))
    throw std::invalid_argument("sample rate must be in (0, " + std::to_string(int(kMostSampleRateHz)) + "] Hz, found " +
                                std::to_string(sample_rate_hz));
  if (!(o.band_low_hz > 0) || !(o.band_high_hz > o.band_low_hz) || !(o.band_high_hz < sample_rate_hz / 2))
    throw std::invalid_argument("band must satisfy 0 < low < high < Nyquist");
  // More poles than this is no actuator model the emulation can take (kMaxPlantOrder), and a
  // least-squares problem that size on a log grid is ill-conditioned past any meaning.
  if (o.poles < 1 || o.poles > kMostFitPoles || o.zeros < 0 || o.zeros > o.poles)
    throw std::invalid_argument("need 1 <= poles <= " + std::to_string(kMostFitPoles) + " and 0 <= zeros <= poles");
  if (o.iterations < 1 || o.iterations > 1000 || o.frequencies < 2 * (o.poles + o.zeros + 1) || o.frequencies > 100000)
    throw std::invalid_argument("fit iterations must be 1..1000 and frequencies enough for the unknowns (at most 100000)");
  double command_range = 0;
  for (double value : command) command_range = std::max(command_range, std::fabs(value - command[0]));
  if (!(command_range > 0)) throw std::invalid_argument("the command is constant: nothing excites the actuator to identify");

  // 1. Empirical response by DFT sums (a rotating phasor, renormalised now and then).
  const double period = 1.0 / sample_rate_hz;
  const std::vector<double> grid = log_grid(o.band_low_hz, o.band_high_hz, o.frequencies);
  std::vector<std::complex<double>> response(grid.size());
  std::vector<double> weight(grid.size());
  double mean_command = 0, mean_displacement = 0;
  for (std::size_t i = 0; i < samples; ++i) {
    mean_command += command[i] / samples;
    mean_displacement += displacement[i] / samples;
  }
  for (std::size_t f = 0; f < grid.size(); ++f) {
    const double w = 2 * M_PI * grid[f];
    const std::complex<double> step = std::polar(1.0, -w * period);
    std::complex<double> phasor = 1.0, u = 0.0, y = 0.0;
    for (std::size_t i = 0; i < samples; ++i) {
      u += (command[i] - mean_command) * phasor;
      y += (displacement[i] - mean_displacement) * phasor;
      phasor *= step;
      if ((i & 1023) == 1023) phasor /= std::abs(phasor);
    }
    const double x = w * period / 2;
    const std::complex<double> hold = (std::sin(x) / x) * std::polar(1.0, -x);
    response[f] = y / u / hold;
    weight[f] = std::norm(u);
  }
  double weight_max = 0;
  for (double v : weight) weight_max = std::max(weight_max, v);
  for (double& v : weight) v = std::sqrt(v / weight_max);

  // 2. Levy + Sanathanan-Koerner in the scaled variable p = s / w_scale.
  const double w_scale = 2 * M_PI * o.band_high_hz;
  const int n = o.poles, m = o.zeros;
  const int unknowns = n + m + 1;  // a_0..a_{n-1}, b_0..b_m (a_n = 1)
  Eigen::VectorXd a = Eigen::VectorXd::Zero(n + 1), b = Eigen::VectorXd::Zero(m + 1);  // lowest power first
  a(n) = 1;
  const auto poly = [](const Eigen::VectorXd& c, std::complex<double> p) {
    std::complex<double> sum = 0;
    for (int i = static_cast<int>(c.size()) - 1; i >= 0; --i) sum = sum * p + c(i);
    return sum;
  };
  FitResult r;
  Eigen::VectorXd previous = Eigen::VectorXd::Zero(unknowns);
  for (int iteration = 0; iteration < o.iterations; ++iteration) {
    Eigen::MatrixXd m_matrix(2 * grid.size(), unknowns);
    Eigen::VectorXd rhs(2 * grid.size());
    for (std::size_t f = 0; f < grid.size(); ++f) {
      const std::complex<double> p(0, 2 * M_PI * grid[f] / w_scale);
      const double sk = iteration == 0 ? 1.0 : 1.0 / std::abs(poly(a, p));
      const double scale = weight[f] * sk;
      // a(p) H - b(p) = 0  =>  sum_{i<n} a_i p^i H - sum_j b_j p^j = -p^n H
      std::complex<double> power = 1.0;
      for (int i = 0; i < n; ++i) {
        const std::complex<double> v = scale * power * response[f];
        m_matrix(2 * f, i) = v.real();
        m_matrix(2 * f + 1, i) = v.imag();
        power *= p;
      }
      const std::complex<double> right = -scale * power * response[f];
      rhs(2 * f) = right.real();
      rhs(2 * f + 1) = right.imag();
      power = 1.0;
      for (int j = 0; j <= m; ++j) {
        const std::complex<double> v = -scale * power;
        m_matrix(2 * f, n + j) = v.real();
        m_matrix(2 * f + 1, n + j) = v.imag();
        power *= p;
      }
    }
    const Eigen::VectorXd solution = m_matrix.colPivHouseholderQr().solve(rhs);
    a.head(n) = solution.head(n);
    b = solution.tail(m + 1);
    r.iterations = iteration + 1;
    const double change = (solution - previous).norm() / std::max(1e-300, solution.norm());
    previous = solution;
    if (iteration > 0 && change < 1e-12) break;
  }
  // Back to s: coefficient of s^i is (scaled coefficient) / w_scale^i; normalise a monic.
  r.denominator.assign(n + 1, 0.0);
  r.numerator.assign(m + 1, 0.0);
  for (int i = 0; i <= n; ++i) r.denominator[n - i] = a(i) / std::pow(w_scale, i - n);
  for (int j = 0; j <= m; ++j) r.numerator[m - j] = b(j) / std::pow(w_scale, j - n);
  double error = 0, total = 0;
  for (std::size_t f = 0; f < grid.size(); ++f) {
    const std::complex<double> s(0, 2 * M_PI * grid[f]);
    const std::complex<double> fit = evaluate(r.numerator, s) / evaluate(r.denominator, s);
    error += weight[f] * std::norm((fit - response[f]) / response[f]);
    total += weight[f];
  }
  r.relative_error = std::sqrt(error / total);
  for (double c : r.numerator)
    if (!std::isfinite(c)) throw std::runtime_error("the fit diverged: a numerator coefficient is not finite");
  for (double c : r.denominator)
    if (!std::isfinite(c)) throw std::runtime_error("the fit diverged: a denominator coefficient is not finite");
  if (!std::isfinite(r.relative_error)) throw std::runtime_error("the fit error is not finite (no response in the band?)");
  return r;
}

}  // namespace rths::host
