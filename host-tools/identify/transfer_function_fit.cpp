#include "host-tools/identify/transfer_function_fit.hpp"

#include <Eigen/Dense>
#include <cmath>
#include <complex>
#include <stdexcept>
#include <functional>
#include <string>

#include "host-tools/design/loop_analysis.hpp"

namespace rths::host {
namespace {

struct EmpiricalResponse {
  std::vector<double> hz;
  std::vector<std::complex<double>> response;
  std::vector<double> weight;
};

void check_records(const std::vector<double>& command, const std::vector<double>& displacement, double sample_rate_hz) {
  const std::size_t samples = command.size();
  if (samples != displacement.size()) throw std::invalid_argument("command and displacement records differ in length");
  if (samples < 256) throw std::invalid_argument("record too short (at least 256 samples)");
  for (std::size_t i = 0; i < samples; ++i)
    if (!std::isfinite(command[i]) || !std::isfinite(displacement[i]))
      throw std::invalid_argument("non-finite sample at row " + std::to_string(i));
  if (!(sample_rate_hz > 0) || !(sample_rate_hz <= kMostSampleRateHz))
    throw std::invalid_argument("sample rate must be in (0, " + std::to_string(int(kMostSampleRateHz)) + "] Hz, found " +
                                std::to_string(sample_rate_hz));
  double command_range = 0;
  for (double value : command) command_range = std::max(command_range, std::fabs(value - command[0]));
  if (!(command_range > 0)) throw std::invalid_argument("the command is constant: nothing excites the actuator to identify");
}

// DFT sums of a record at one frequency, mean removed (a rotating phasor, renormalised now and then).
std::complex<double> dft_at(const std::vector<double>& record, double mean, double hz, double period) {
  const std::complex<double> step = std::polar(1.0, -2 * M_PI * hz * period);
  std::complex<double> phasor = 1.0, sum = 0.0;
  for (std::size_t i = 0; i < record.size(); ++i) {
    sum += (record[i] - mean) * phasor;
    phasor *= step;
    if ((i & 1023) == 1023) phasor /= std::abs(phasor);
  }
  return sum;
}

double mean_of(const std::vector<double>& record) {
  double mean = 0;
  for (double v : record) mean += v / record.size();
  return mean;
}

// 1. Empirical response by DFT sums, ZOH corrected, weighted by |U|.
EmpiricalResponse empirical_response(const std::vector<double>& command, const std::vector<double>& displacement,
                                     double sample_rate_hz, const FitOptions& o) {
  const double period = 1.0 / sample_rate_hz;
  EmpiricalResponse e;
  e.hz = log_grid(o.band_low_hz, o.band_high_hz, o.frequencies);
  const double mean_command = mean_of(command), mean_displacement = mean_of(displacement);
  for (double hz : e.hz) {
    const std::complex<double> u = dft_at(command, mean_command, hz, period);
    const std::complex<double> y = dft_at(displacement, mean_displacement, hz, period);
    const double x = 2 * M_PI * hz * period / 2;
    const std::complex<double> hold = (std::sin(x) / x) * std::polar(1.0, -x);
    e.response.push_back(y / u / hold);
    e.weight.push_back(std::norm(u));
  }
  double weight_max = 0;
  for (double v : e.weight) weight_max = std::max(weight_max, v);
  for (double& v : e.weight) v = std::sqrt(v / weight_max);
  return e;
}

// Weighted RMS relative error of a model over the points selected by `use`.
double relative_error_over(const Polynomial& numerator, const Polynomial& denominator, const EmpiricalResponse& e,
                           const std::function<bool(std::size_t)>& use) {
  double error = 0, total = 0;
  for (std::size_t f = 0; f < e.hz.size(); ++f) {
    if (!use(f)) continue;
    const std::complex<double> s(0, 2 * M_PI * e.hz[f]);
    const std::complex<double> fit = evaluate(numerator, s) / evaluate(denominator, s);
    error += e.weight[f] * std::norm((fit - e.response[f]) / e.response[f]);
    total += e.weight[f];
  }
  return total > 0 ? std::sqrt(error / total) : NAN;
}

// 2. Levy + Sanathanan-Koerner in the scaled variable p = s / w_scale, on the points `use` selects.
FitResult fit_response(const EmpiricalResponse& e, const FitOptions& o, const std::function<bool(std::size_t)>& use) {
  std::vector<std::size_t> points;
  for (std::size_t f = 0; f < e.hz.size(); ++f)
    if (use(f)) points.push_back(f);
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
    Eigen::MatrixXd m_matrix(2 * points.size(), unknowns);
    Eigen::VectorXd rhs(2 * points.size());
    for (std::size_t row = 0; row < points.size(); ++row) {
      const std::size_t f = points[row];
      const std::complex<double> p(0, 2 * M_PI * e.hz[f] / w_scale);
      const double sk = iteration == 0 ? 1.0 : 1.0 / std::abs(poly(a, p));
      const double scale = e.weight[f] * sk;
      // a(p) H - b(p) = 0  =>  sum_{i<n} a_i p^i H - sum_j b_j p^j = -p^n H
      std::complex<double> power = 1.0;
      for (int i = 0; i < n; ++i) {
        const std::complex<double> v = scale * power * e.response[f];
        m_matrix(2 * row, i) = v.real();
        m_matrix(2 * row + 1, i) = v.imag();
        power *= p;
      }
      const std::complex<double> right = -scale * power * e.response[f];
      rhs(2 * row) = right.real();
      rhs(2 * row + 1) = right.imag();
      power = 1.0;
      for (int j = 0; j <= m; ++j) {
        const std::complex<double> v = -scale * power;
        m_matrix(2 * row, n + j) = v.real();
        m_matrix(2 * row + 1, n + j) = v.imag();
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
  r.relative_error = relative_error_over(r.numerator, r.denominator, e, use);
  r.poles = roots(r.denominator);
  r.stable = true;
  for (const auto& p : r.poles)
    if (!(p.real() < 0) || !std::isfinite(p.real())) r.stable = false;
  const double ratio = o.band_high_hz / o.band_low_hz;
  for (int band = 0; band < 4; ++band) {
    const double low = o.band_low_hz * std::pow(ratio, band / 4.0), high = o.band_low_hz * std::pow(ratio, (band + 1) / 4.0);
    r.band_errors.push_back({low, high, relative_error_over(r.numerator, r.denominator, e, [&](std::size_t f) {
                               return use(f) && e.hz[f] >= low * (1 - 1e-12) && e.hz[f] <= high * (1 + 1e-12);
                             })});
  }
  for (double c : r.numerator)
    if (!std::isfinite(c)) throw std::runtime_error("the fit diverged: a numerator coefficient is not finite");
  for (double c : r.denominator)
    if (!std::isfinite(c)) throw std::runtime_error("the fit diverged: a denominator coefficient is not finite");
  if (!std::isfinite(r.relative_error)) throw std::runtime_error("the fit error is not finite (no response in the band?)");
  return r;
}

void check_options(const FitOptions& o, double sample_rate_hz) {
  if (!(o.band_low_hz > 0) || !(o.band_high_hz > o.band_low_hz) || !(o.band_high_hz < sample_rate_hz / 2))
    throw std::invalid_argument("band must satisfy 0 < low < high < Nyquist");
  // More poles than this is no actuator model the emulation can take (kMaxPlantOrder), and a
  // least-squares problem that size on a log grid is ill-conditioned past any meaning.
  if (o.poles < 1 || o.poles > kMostFitPoles || o.zeros < 0 || o.zeros > o.poles)
    throw std::invalid_argument("need 1 <= poles <= " + std::to_string(kMostFitPoles) + " and 0 <= zeros <= poles");
  if (o.iterations < 1 || o.iterations > 1000 || o.frequencies < 2 * (o.poles + o.zeros + 1) || o.frequencies > 100000)
    throw std::invalid_argument("fit iterations must be 1..1000 and frequencies enough for the unknowns (at most 100000)");
  if (o.frequencies < 8 || o.frequencies > 20000) throw std::invalid_argument("frequencies must be 8..20000");
}

}  // namespace

FitResult fit_transfer_function(const std::vector<double>& command, const std::vector<double>& displacement,
                                double sample_rate_hz, const FitOptions& o) {
  check_records(command, displacement, sample_rate_hz);
  check_options(o, sample_rate_hz);
  const EmpiricalResponse e = empirical_response(command, displacement, sample_rate_hz, o);
  return fit_response(e, o, [](std::size_t) { return true; });
}

void band_with_energy(const std::vector<double>& command, double sample_rate_hz, double& low_hz, double& high_hz) {
  if (command.size() < 256 || !(sample_rate_hz > 0)) throw std::invalid_argument("record too short (at least 256 samples)");
  const double period = 1.0 / sample_rate_hz, duration = command.size() * period;
  const std::vector<double> grid = log_grid(2.0 / duration, 0.45 * sample_rate_hz, 300);
  const double mean = mean_of(command);
  std::vector<double> energy;
  double peak = 0;
  for (double hz : grid) {
    energy.push_back(std::norm(dft_at(command, mean, hz, period)));
    peak = std::max(peak, energy.back());
  }
  if (!(peak > 0)) throw std::invalid_argument("the command has no energy (a constant record)");
  std::size_t first = grid.size(), last = 0;
  for (std::size_t i = 0; i < grid.size(); ++i)
    if (energy[i] >= 1e-3 * peak) {
      first = std::min(first, i);
      last = i;
    }
  low_hz = grid[first];
  high_hz = grid[last];
  if (!(high_hz > low_hz)) high_hz = std::min(0.45 * sample_rate_hz, 2 * low_hz);
}

OrderSelection select_model_order(const std::vector<double>& command, const std::vector<double>& displacement,
                                  double sample_rate_hz, const FitOptions& options, int min_poles, int max_poles) {
  check_records(command, displacement, sample_rate_hz);
  if (min_poles < 1 || max_poles < min_poles || max_poles > 20) throw std::invalid_argument("orders must satisfy 1 <= min <= max <= 20");
  FitOptions o = options;
  o.poles = std::max(min_poles, o.zeros);
  check_options(o, sample_rate_hz);
  const EmpiricalResponse e = empirical_response(command, displacement, sample_rate_hz, o);
  const auto even = [](std::size_t f) { return f % 2 == 0; };
  const auto odd = [](std::size_t f) { return f % 2 == 1; };
  OrderSelection s;
  double best = INFINITY;
  for (int poles = min_poles; poles <= max_poles; ++poles) {
    if (poles < o.zeros) continue;
    o.poles = poles;
    FitResult fit = fit_response(e, o, even);
    fit.validation_error = relative_error_over(fit.numerator, fit.denominator, e, odd);
    if (fit.stable && fit.validation_error < best) best = fit.validation_error;
    s.candidates.push_back(fit);
    s.candidate_poles.push_back(poles);
  }
  if (!std::isfinite(best)) throw std::runtime_error("no model order from " + std::to_string(min_poles) + " to " +
                                                     std::to_string(max_poles) + " poles gives a stable fit");
  for (std::size_t i = 0; i < s.candidates.size(); ++i)
    if (s.candidates[i].stable && s.candidates[i].validation_error <= 1.05 * best) {
      s.chosen_poles = s.candidate_poles[i];
      break;
    }
  o.poles = s.chosen_poles;
  s.chosen = fit_response(e, o, [](std::size_t) { return true; });
  s.chosen.validation_error = s.candidates[static_cast<std::size_t>(s.chosen_poles - s.candidate_poles[0])].validation_error;
  // Refitted on all points it could still come out unstable: keep the stable half-grid fit then.
  if (!s.chosen.stable) s.chosen = s.candidates[static_cast<std::size_t>(s.chosen_poles - s.candidate_poles[0])];
  return s;
}

}  // namespace rths::host
