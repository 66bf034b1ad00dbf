#include "host-tools/run/rths_metrics.hpp"

#include <algorithm>
#include <cmath>
#include <complex>

namespace rths::host {
namespace {

double peak(const std::vector<double>& values, std::size_t count) {
  double result = 0;
  for (std::size_t i = 0; i < count; ++i) result = std::max(result, std::fabs(values[i]));
  return result;
}

double correlation_at(const std::vector<double>& desired, const std::vector<double>& measured, int lag) {
  double sum = 0;
  const std::size_t count = std::min(desired.size(), measured.size());
  for (std::size_t k = 0; k < count; ++k) {
    const long source = static_cast<long>(k) - lag;
    if (source < 0 || source >= static_cast<long>(count)) continue;
    sum += measured[k] * desired[static_cast<std::size_t>(source)];
  }
  return sum;
}

double standard_deviation(const std::vector<double>& values, std::size_t count) {
  double mean = 0, squares = 0;
  for (std::size_t i = 0; i < count; ++i) mean += values[i] / double(count);
  for (std::size_t i = 0; i < count; ++i) squares += (values[i] - mean) * (values[i] - mean);
  return std::sqrt(squares / double(count));
}

std::complex<double> dft_at(const std::vector<double>& record, double hz, double period) {
  const std::complex<double> step = std::polar(1.0, -2 * M_PI * hz * period);
  std::complex<double> phasor = 1.0, sum = 0.0;
  for (std::size_t i = 0; i < record.size(); ++i) {
    sum += record[i] * phasor;
    phasor *= step;
    if ((i & 1023) == 1023) phasor /= std::abs(phasor);
  }
  return sum;
}

}  // namespace

double cross_spectrum_delay(const std::vector<double>& desired, const std::vector<double>& measured, double period,
                            double* band_low_hz, double* band_high_hz) {
  const std::size_t count = std::min(desired.size(), measured.size());
  if (count < 16) return NAN;
  const std::vector<double> d(desired.begin(), desired.begin() + static_cast<long>(count));
  const std::vector<double> m(measured.begin(), measured.begin() + static_cast<long>(count));
  const double low = 2.0 / (count * period), high = 0.45 / period;
  const int points = 96;
  std::vector<double> hz, energy;
  std::vector<std::complex<double>> cross;
  double peak = 0;
  for (int i = 0; i < points; ++i) {
    const double f = low * std::pow(high / low, double(i) / (points - 1));
    const std::complex<double> xd = dft_at(d, f, period), xm = dft_at(m, f, period);
    hz.push_back(f);
    energy.push_back(std::norm(xd));
    cross.push_back(xm * std::conj(xd));
    peak = std::max(peak, energy.back());
  }
  if (!(peak > 0)) return NAN;
  double numerator = 0, denominator = 0, first = NAN, last = NAN;
  for (int i = 0; i < points; ++i) {
    if (energy[i] < 1e-2 * peak) continue;
    const double omega = 2 * M_PI * hz[i];
    numerator += energy[i] * std::arg(cross[i]) * omega;
    denominator += energy[i] * omega * omega;
    if (std::isnan(first)) first = hz[i];
    last = hz[i];
  }
  if (band_low_hz) *band_low_hz = first;
  if (band_high_hz) *band_high_hz = last;
  return denominator > 0 ? -numerator / denominator : NAN;
}

double cross_correlation_lag(const std::vector<double>& desired, const std::vector<double>& measured,
                             int max_lag_ticks) {
  int best_lag = 0;
  double best = -INFINITY;
  for (int lag = -max_lag_ticks; lag <= max_lag_ticks; ++lag) {
    const double value = correlation_at(desired, measured, lag);
    if (value > best) {
      best = value;
      best_lag = lag;
    }
  }
  if (best_lag == -max_lag_ticks || best_lag == max_lag_ticks) return best_lag;
  const double left = correlation_at(desired, measured, best_lag - 1);
  const double right = correlation_at(desired, measured, best_lag + 1);
  const double curvature = left - 2.0 * best + right;
  return curvature < 0 ? best_lag + 0.5 * (left - right) / curvature : best_lag;
}

RthsMetrics compute_rths_metrics(const std::vector<double>& rths, const std::vector<double>& reference,
                                 const std::vector<double>& desired, const std::vector<double>& measured,
                                 double period, int max_lag_ticks) {
  RthsMetrics metrics;
  const std::size_t count = std::min({rths.size(), reference.size(), desired.size(), measured.size()});
  if (count == 0) return metrics;
  metrics.reference_peak = peak(reference, count);
  metrics.rths_peak = peak(rths, count);
  double error_squares = 0, error_peak = 0, tracking_squares = 0, tracking_peak = 0;
  for (std::size_t k = 0; k < count; ++k) {
    const double error = rths[k] - reference[k];
    error_squares += error * error;
    error_peak = std::max(error_peak, std::fabs(error));
    const double tracking = measured[k] - desired[k];
    tracking_squares += tracking * tracking;
    tracking_peak = std::max(tracking_peak, std::fabs(tracking));
  }
  const double reference_scale = metrics.reference_peak > 0 ? metrics.reference_peak : 1.0;
  metrics.normalised_rms_rths_error = std::sqrt(error_squares / count) / reference_scale;
  metrics.normalised_peak_rths_error = error_peak / reference_scale;
  metrics.rms_tracking_error = std::sqrt(tracking_squares / count);
  metrics.peak_tracking_error = tracking_peak;
  const double desired_peak = peak(desired, count);
  metrics.normalised_rms_tracking_error = desired_peak > 0 ? metrics.rms_tracking_error / desired_peak : 0.0;
  std::vector<double> desired_part(desired.begin(), desired.begin() + static_cast<long>(count));
  std::vector<double> measured_part(measured.begin(), measured.begin() + static_cast<long>(count));
  metrics.delay_s = cross_correlation_lag(desired_part, measured_part, max_lag_ticks) * period;
  const double reference_deviation = standard_deviation(reference, count), desired_deviation = standard_deviation(desired, count);
  metrics.rms_rths_error_over_reference_std = reference_deviation > 0 ? std::sqrt(error_squares / count) / reference_deviation : 0.0;
  metrics.rms_tracking_error_over_desired_std = desired_deviation > 0 ? metrics.rms_tracking_error / desired_deviation : 0.0;
  metrics.normalised_peak_tracking_error = desired_peak > 0 ? tracking_peak / desired_peak : 0.0;
  metrics.cross_spectrum_delay_s = cross_spectrum_delay(desired_part, measured_part, period, &metrics.cross_spectrum_band_low_hz,
                                                        &metrics.cross_spectrum_band_high_hz);
  return metrics;
}

}  // namespace rths::host
