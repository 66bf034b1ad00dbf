#include "host-tools/run/rths_error_prediction.hpp"

#include <algorithm>
#include <cmath>

#include "host-tools/analysis/rths_loop_model.hpp"
#include "host-tools/run/reference_solution.hpp"

namespace rths::host {

std::vector<double> simulate_output(const StateSpace& s, const std::vector<double>& input, int row, std::size_t ticks) {
  std::vector<double> out(ticks, 0.0);
  Eigen::VectorXd state = Eigen::VectorXd::Zero(s.states());
  for (std::size_t k = 0; k < ticks; ++k) {
    const double u = k < input.size() ? input[k] : 0.0;
    out[k] = s.c.row(row).dot(state) + s.d(row, 0) * u;
    state = s.a * state + s.b.col(0) * u;
  }
  return out;
}

double normalised_rms_error(const std::vector<double>& x, const std::vector<double>& reference, std::size_t ticks) {
  ticks = std::min({ticks, x.size(), reference.size()});
  double sum = 0, peak = 0;
  for (std::size_t k = 0; k < ticks; ++k) {
    const double e = x[k] - reference[k];
    sum += e * e;
    peak = std::max(peak, std::abs(reference[k]));
  }
  return ticks && peak > 0 ? std::sqrt(sum / double(ticks)) / peak : 0.0;
}

RthsErrorPrediction predict_rths_error(const PartitionedStructure& structure, const StateSpace& plant,
                                       const CoefficientImage& image, int latency,
                                       const std::vector<double>& ground, std::size_t ticks) {
  const double period = 1.0 / image.sample_rate_hz;
  const StateSpace loop = discrete_rths_loop(structure, plant, image, period, latency);
  RthsErrorPrediction p;
  p.spectral_radius = spectral_radius(loop.a);
  p.stable = p.spectral_radius < 1;
  const std::vector<double> x = simulate_output(loop, ground, 0, ticks);
  p.normalised_rms_rths_error = normalised_rms_error(x, reference_displacement(structure, ground, period, ticks), ticks);
  return p;
}

std::vector<double> one_tick_floor_displacement(const PartitionedStructure& s, const std::vector<double>& ground,
                                                double period, std::size_t ticks) {
  const double alpha = 4 * s.numerical_mass / (4 * s.numerical_mass + 2 * period * s.damping() + period * period * s.stiffness());
  std::vector<double> x(ticks, 0.0);
  double d = 0, v = 0;
  for (std::size_t k = 0; k < ticks; ++k) {
    x[k] = d;
    const double g = k < ground.size() ? ground[k] : 0.0;
    const double a = (-s.mass() * g - s.damping() * v - s.stiffness() * d) / s.mass();
    d += period * v + period * period * alpha * a;
    v += period * alpha * a;
  }
  return x;
}

double one_tick_floor_error(const PartitionedStructure& s, const std::vector<double>& ground, double period,
                            std::size_t ticks) {
  return normalised_rms_error(one_tick_floor_displacement(s, ground, period, ticks),
                              reference_displacement(s, ground, period, ticks), ticks);
}

}  // namespace rths::host
