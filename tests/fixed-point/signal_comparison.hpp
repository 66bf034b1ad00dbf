#pragma once
#include <cmath>
#include <complex>
#include <cstddef>
#include <vector>
// Comparing a response against the double-precision one: SNR in dB, and the complex amplitude
// of a steady-state sinusoid (least squares on a whole number of periods).
namespace rths::fixed_point_test {

// 10 log10(sum reference^2 / sum (test - reference)^2); +inf when they are equal.
inline double snr_db(const std::vector<double>& reference, const std::vector<double>& test, std::size_t from = 0) {
  double signal = 0, noise = 0;
  for (std::size_t k = from; k < reference.size(); ++k) {
    signal += reference[k] * reference[k];
    noise += (test[k] - reference[k]) * (test[k] - reference[k]);
  }
  return noise == 0 ? INFINITY : 10.0 * std::log10(signal / noise);
}

// The phasor A e^{j phi} of x(k) ~ A cos(w k + phi) over samples [from, end), w in rad/sample;
// the window must span whole periods (then cos and sin are orthogonal over it).
inline std::complex<double> phasor(const std::vector<double>& x, double w, std::size_t from) {
  std::complex<double> sum = 0;
  for (std::size_t k = from; k < x.size(); ++k) sum += x[k] * std::exp(std::complex<double>(0, -w * double(k)));
  return 2.0 * sum / double(x.size() - from);
}

}  // namespace rths::fixed_point_test
