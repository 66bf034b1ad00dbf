#include "host-tools/analysis/reference_path_bound.hpp"

#include <cmath>
#include <stdexcept>

#include "host-tools/analysis/rths_analysis.hpp"
#include "host-tools/control_math/minimum_phase.hpp"

namespace rths::host {

namespace {
// 0.125 Hz at 1024 Hz: fine against the feedback's resonances (tens of Hz
// wide).
constexpr std::size_t kGridPoints = 8192;
}  // namespace

ReferencePathBound least_reference_path_lag(const StateSpace& plant_zoh, const CoefficientImage& image, double period,
                                            double band_hz, double cap_from_hz, double cap, double max_gain,
                                            const std::vector<double>& at_hz) {
  const double nyquist_hz = 0.5 / period;
  if (!(band_hz > 0 && band_hz < cap_from_hz && cap_from_hz < nyquist_hz && cap > 0 && max_gain >= cap))
    throw std::invalid_argument(
        "least_reference_path_lag: needs 0 < band < "
        "cap_from < Nyquist and 0 < cap <= max_gain");
  const std::size_t n = kGridPoints;
  const double spacing_hz = 1.0 / (period * double(n));
  std::vector<double> log_reference_gain(n);
  ReferencePathBound bound;
  bound.band_hz = band_hz, bound.cap_from_hz = cap_from_hz, bound.cap = cap, bound.max_gain = max_gain;
  std::vector<double> tracking_phase(n / 2 + 1);
  for (std::size_t k = 0; k <= n / 2; ++k) {
    const double hz = double(k) * spacing_hz;
    const std::complex<double> t = discrete_tracking(plant_zoh, image, hz, period);
    if (!std::isfinite(t.real()) || !std::isfinite(t.imag())) return bound;  // no bound: `at` stays empty
    tracking_phase[k] = std::arg(t);
    double allowed_tracking = 1;  // |T R| the reference path is held to
    if (hz >= cap_from_hz) {
      allowed_tracking = cap;
    } else if (hz > band_hz) {
      const double u = (hz - band_hz) / (cap_from_hz - band_hz);
      const double w = 0.5 - 0.5 * std::cos(M_PI * u);
      allowed_tracking = 1 + w * (cap - 1);
    }
    double gain = allowed_tracking / std::abs(t);
    if (gain >= max_gain) {
      gain = max_gain;
      if (std::isnan(bound.gain_ceiling_from_hz)) bound.gain_ceiling_from_hz = hz;
    }
    log_reference_gain[k] = std::log(gain);
    if (k > 0 && k < n / 2) log_reference_gain[n - k] = log_reference_gain[k];
  }
  const std::vector<double> phase = minimum_phase(log_reference_gain);
  for (double hz : at_hz) {
    const std::size_t k = std::size_t(std::lround(hz / spacing_hz));
    if (k == 0 || k >= n / 2) throw std::invalid_argument("least_reference_path_lag: a frequency outside (0, Nyquist)");
    const double at = double(k) * spacing_hz;
    const double needed = -tracking_phase[k];  // arg R for T R = 1
    bound.at.push_back({at, (needed - phase[k]) / (2 * M_PI * at) * 1e3, std::exp(log_reference_gain[k])});
  }
  return bound;
}

}  // namespace rths::host
