#include "host-tools/analysis/rths_analysis.hpp"

#include <cmath>
#include <functional>

#include "host-tools/design/loop_analysis.hpp"

namespace rths::host {
namespace {

// H(point) for row 0 of a loop by modal sums when the eigenvectors are well conditioned (the
// sweep evaluates thousands of points), by LU otherwise.
class ResponseEvaluator {
 public:
  ResponseEvaluator(const StateSpace& system, int output) : system_(system), output_(output) {
    Eigen::EigenSolver<Eigen::MatrixXd> solver(system.a);
    const Eigen::MatrixXcd v = solver.eigenvectors();
    Eigen::PartialPivLU<Eigen::MatrixXcd> lu(v);
    lambda_ = solver.eigenvalues();
    left_ = system.c.row(output).cast<std::complex<double>>() * v;
    right_ = lu.solve(system.b.cast<std::complex<double>>());
    // Trust the modal form only if it reproduces LU at two test points.
    const std::complex<double> test[2] = {{0.3, 0.7}, {-0.2, 1.1}};
    modal_ = right_.allFinite() && left_.allFinite();
    for (const auto& point : test) {
      if (!modal_) break;
      const std::complex<double> exact = siso_response(system_, point * (system.a.norm() + 1.0), output_, 0);
      const std::complex<double> fast = modal(point * (system.a.norm() + 1.0));
      if (std::abs(fast - exact) > 1e-7 * (std::abs(exact) + 1e-300)) modal_ = false;
    }
  }
  std::complex<double> operator()(std::complex<double> point) const {
    return modal_ ? modal(point) : siso_response(system_, point, output_, 0);
  }

 private:
  std::complex<double> modal(std::complex<double> point) const {
    std::complex<double> sum = system_.d(output_, 0);
    for (int i = 0; i < lambda_.size(); ++i) sum += left_(i) * right_(i, 0) / (point - lambda_(i));
    return sum;
  }
  const StateSpace& system_;
  int output_;
  Eigen::VectorXcd lambda_;
  Eigen::RowVectorXcd left_;
  Eigen::MatrixXcd right_;
  bool modal_ = false;
};

double es_of(double peak, double peak_hz, double reference_peak, double reference_hz) {
  return std::sqrt(std::pow(peak / reference_peak - 1, 2) + std::pow(peak_hz / reference_hz - 1, 2));
}

}  // namespace

void transfer_peak(const std::function<double(double)>& magnitude, double f_low, double f_high, double& peak_hz, double& peak) {
  const std::vector<double> grid = log_grid(f_low, f_high, 500);
  std::size_t best = 0;
  double best_value = -1;
  for (std::size_t i = 0; i < grid.size(); ++i) {
    const double value = magnitude(grid[i]);
    if (value > best_value) { best_value = value; best = i; }
  }
  double a = grid[best > 0 ? best - 1 : 0], b = grid[best + 1 < grid.size() ? best + 1 : best];
  const double ratio = (std::sqrt(5.0) - 1) / 2;
  double x1 = b - ratio * (b - a), x2 = a + ratio * (b - a);
  double f1 = magnitude(x1), f2 = magnitude(x2);
  for (int i = 0; i < 40; ++i) {
    if (f1 > f2) { b = x2; x2 = x1; f2 = f1; x1 = b - ratio * (b - a); f1 = magnitude(x1); }
    else { a = x1; x1 = x2; f1 = f2; x2 = a + ratio * (b - a); f2 = magnitude(x2); }
  }
  peak_hz = f1 > f2 ? x1 : x2;
  peak = std::max({f1, f2, best_value});
  if (best_value > std::max(f1, f2)) peak_hz = grid[best];
}

double linearised_delay_bound(const PartitionedStructure& s) {
  const double w = 2 * M_PI * s.reference_frequency_hz;
  const double denominator = s.physical_stiffness - s.physical_mass * w * w;
  return denominator > 0 ? s.damping() / denominator : INFINITY;
}

double exact_delay_bound(const PartitionedStructure& s) {
  // |N(jW)| = |P(jW)|:  (Mn^2 - Me^2) W^4 + (Cn^2 - Ce^2 - 2 Kn Mn + 2 Ke Me) W^2 + Kn^2 - Ke^2 = 0
  const double mn = s.numerical_mass, cn = s.numerical_damping, kn = s.numerical_stiffness;
  const double me = s.physical_mass, ce = s.physical_damping, ke = s.physical_stiffness;
  const double qa = mn * mn - me * me, qb = cn * cn - ce * ce - 2 * kn * mn + 2 * ke * me, qc = kn * kn - ke * ke;
  std::vector<double> squares;
  if (std::abs(qa) < 1e-300) {
    if (qb != 0) squares.push_back(-qc / qb);
  } else {
    const double disc = qb * qb - 4 * qa * qc;
    if (disc >= 0) {
      squares.push_back((-qb + std::sqrt(disc)) / (2 * qa));
      squares.push_back((-qb - std::sqrt(disc)) / (2 * qa));
    }
  }
  double best = INFINITY;
  for (double w2 : squares) {
    if (!(w2 > 0)) continue;
    const double w = std::sqrt(w2);
    const std::complex<double> n(kn - mn * w2, cn * w), p(ke - me * w2, ce * w);
    // e^(-j w dt) = -N/P
    double phase = std::arg(-n / p);  // = -w dt (mod 2 pi)
    double dt = -phase / w;
    while (dt <= 0) dt += 2 * M_PI / w;
    best = std::min(best, dt);
  }
  return best;
}

std::complex<double> discrete_tracking(const StateSpace& plant_zoh, const CoefficientImage& image, double hz, double period) {
  const std::complex<double> z = std::polar(1.0, 2 * M_PI * hz * period);
  const StateSpace c = image_controller(image);
  const Eigen::MatrixXcd k = frequency_response(c, z);
  const std::complex<double> g = siso_response(plant_zoh, z);
  const std::complex<double> f = siso_response(image_filter(image), z);
  return z * g * k(0, 0) / (1.0 - g * k(0, 1) * f);
}

std::vector<TrackingSample> tracking_response_above(const StateSpace& plant_zoh, const CoefficientImage& image, double from_hz,
                                                    double period) {
  std::vector<TrackingSample> response;
  for (double hz = from_hz; hz < 0.5 / period; hz += 0.25) response.push_back({hz, discrete_tracking(plant_zoh, image, hz, period)});
  return response;
}

TrackingPeak tracking_peak(const std::vector<TrackingSample>& response, double period, double amplitude, double lead_ticks) {
  TrackingPeak peak;
  for (const TrackingSample& sample : response) {
    const std::complex<double> stage = amplitude + lead_ticks * (1.0 - std::polar(1.0, -2 * M_PI * sample.hz * period));
    const double gain = std::abs(sample.response * stage);
    if (gain > peak.gain) peak = {gain, sample.hz};
  }
  return peak;
}

TrackingPeak tracking_peak_above(const StateSpace& plant_zoh, const CoefficientImage& image, double from_hz, double period) {
  return tracking_peak(tracking_response_above(plant_zoh, image, from_hz, period), period);
}

std::complex<double> continuous_tracking(const StateSpace& plant, const StrategyModel& strategy, double hz) {
  const std::complex<double> s(0, 2 * M_PI * hz);
  const Eigen::MatrixXcd k = frequency_response(strategy.continuous_controller, s);
  const std::complex<double> g = siso_response(plant, s);
  const std::complex<double> f = siso_response(strategy.continuous_filter, s);
  return g * k(0, 0) / (1.0 - g * k(0, 1) * f);
}

AnalysisPoint analyse_point(const PartitionedStructure& structure, const StateSpace& plant, const StrategyModel& strategy,
                            const AnalysisSettings& settings) {
  AnalysisPoint r;
  r.frequency_hz = structure.reference_frequency_hz;
  const double period = settings.period;
  const double nyquist = 0.5 / period;
  const StateSpace discrete = discrete_rths_loop(structure, plant, strategy.image, period, settings.io_latency_ticks);
  const StateSpace continuous = continuous_rths_loop(structure, plant, strategy.continuous_controller, strategy.continuous_filter);
  r.spectral_radius = spectral_radius(discrete.a);
  r.max_real_part = max_real_part(continuous.a);
  r.stable_discrete = r.spectral_radius < 1.0;
  r.stable_continuous = r.max_real_part < 0.0;

  const double w = r.frequency_hz;
  const double f_low = std::max(0.01, 0.2 * w), f_high = std::min(0.98 * nyquist, std::max(5 * w, 100.0));
  const double m = structure.mass(), c = structure.damping(), k = structure.stiffness();
  transfer_peak(
      [&](double hz) {
        const std::complex<double> s(0, 2 * M_PI * hz);
        return std::abs(m / (m * s * s + c * s + k));
      },
      f_low, f_high, r.peak_reference_hz, r.peak_reference);
  if (r.stable_discrete) {
    const ResponseEvaluator h(discrete, 0);
    transfer_peak([&](double hz) { return std::abs(h(std::polar(1.0, 2 * M_PI * hz * period))); }, f_low, f_high,
                  r.peak_rths_discrete_hz, r.peak_rths_discrete);
    r.es_discrete = es_of(r.peak_rths_discrete, r.peak_rths_discrete_hz, r.peak_reference, r.peak_reference_hz);
  }
  if (r.stable_continuous) {
    const ResponseEvaluator h(continuous, 0);
    transfer_peak([&](double hz) { return std::abs(h({0.0, 2 * M_PI * hz})); }, f_low, f_high, r.peak_rths_continuous_hz,
                  r.peak_rths_continuous);
    r.es_continuous = es_of(r.peak_rths_continuous, r.peak_rths_continuous_hz, r.peak_reference, r.peak_reference_hz);
  }
  const StateSpace plant_zoh = zero_order_hold(plant, period);
  const std::complex<double> t = discrete_tracking(plant_zoh, strategy.image, w, period);
  r.tracking_amplitude = std::abs(t);
  r.tracking_delay_ms = -std::arg(t) / (2 * M_PI * w) * 1e3;
  const std::complex<double> tc = continuous_tracking(plant, strategy, w);
  r.tracking_amplitude_continuous = std::abs(tc);
  r.tracking_delay_continuous_ms = -std::arg(tc) / (2 * M_PI * w) * 1e3;
  r.delay_bound_ms = linearised_delay_bound(structure) * 1e3;
  r.exact_delay_bound_ms = exact_delay_bound(structure) * 1e3;

  // Second mode: the least-damped discrete mode whose frequency is away from the fundamental.
  double least = INFINITY;
  for (const Mode& mode : modes_of_discrete(poles(discrete), period)) {
    if (std::abs(mode.frequency_hz - r.peak_reference_hz) < 0.25 * r.peak_reference_hz) continue;
    if (mode.frequency_hz < 1.0 || mode.damping_ratio >= 0.99) continue;
    if (mode.damping_ratio < least) {
      least = mode.damping_ratio;
      r.second_mode_hz = mode.frequency_hz;
      r.second_mode_damping = mode.damping_ratio;
    }
  }
  return r;
}

MdofAnalysisPoint analyse_mdof_point(const MdofPartition& p, const StateSpace& plant, const StrategyModel& strategy,
                                     const AnalysisSettings& settings) {
  MdofAnalysisPoint r;
  r.first_mode_hz = p.mode_frequencies_hz.front();
  const double period = settings.period;
  const StateSpace discrete = discrete_rths_loop(p, plant, strategy.image, period, settings.io_latency_ticks);
  r.spectral_radius = spectral_radius(discrete.a);
  r.stable = r.spectral_radius < 1.0;
  const double f_low = 0.5 * r.first_mode_hz;
  const double between = p.mode_frequencies_hz.size() > 1 ? std::sqrt(p.mode_frequencies_hz[0] * p.mode_frequencies_hz[1])
                                                         : 2 * r.first_mode_hz;
  const double f_high = std::min(0.98 * 0.5 / period, between);
  const Eigen::VectorXcd load = (-(p.mass * p.influence)).cast<std::complex<double>>();
  transfer_peak(
      [&](double hz) {
        const std::complex<double> s(0, 2 * M_PI * hz);
        const Eigen::MatrixXcd dynamic = p.mass.cast<std::complex<double>>() * s * s +
                                         p.damping.cast<std::complex<double>>() * s + p.stiffness.cast<std::complex<double>>();
        return std::abs(dynamic.partialPivLu().solve(load)(p.actuated_dof));
      },
      f_low, f_high, r.peak_reference_hz, r.peak_reference);
  if (r.stable) {
    const ResponseEvaluator h(discrete, 0);
    transfer_peak([&](double hz) { return std::abs(h(std::polar(1.0, 2 * M_PI * hz * period))); }, f_low, f_high,
                  r.peak_rths_hz, r.peak_rths);
    r.es = es_of(r.peak_rths, r.peak_rths_hz, r.peak_reference, r.peak_reference_hz);
  }
  return r;
}

StabilityLimit stability_limit(const std::vector<double>& sweep, const std::vector<bool>& stable,
                               const std::function<bool(double)>& is_stable, int bisections) {
  StabilityLimit l;
  std::size_t i = 0;
  while (i < sweep.size() && stable[i]) ++i;
  if (i == 0) {
    l.unstable_at_first = true;
    l.first_unstable_hz = sweep.empty() ? NAN : sweep[0];
    return l;
  }
  l.last_stable_hz = sweep[i - 1];
  if (i == sweep.size()) {
    l.stable_everywhere = true;
    l.refined_hz = sweep.back();
    return l;
  }
  l.first_unstable_hz = sweep[i];
  double low = sweep[i - 1], high = sweep[i];
  for (int b = 0; b < bisections && high - low > 1e-4; ++b) {
    const double mid = 0.5 * (low + high);
    (is_stable(mid) ? low : high) = mid;
  }
  l.refined_hz = low;
  return l;
}

}  // namespace rths::host
