#include "host-tools/control_math/minimum_phase.hpp"

#include <complex>
#include <stdexcept>
#include <unsupported/Eigen/FFT>

namespace rths::host {

std::vector<double> minimum_phase(const std::vector<double>& log_magnitude) {
  const std::size_t n = log_magnitude.size();
  if (n < 8 || (n & (n - 1)) != 0)
    throw std::invalid_argument("minimum_phase: the grid must be a power of two of at least 8 points");
  Eigen::FFT<double> fft;
  std::vector<std::complex<double>> spectrum(log_magnitude.begin(), log_magnitude.end());
  std::vector<std::complex<double>> cepstrum;
  fft.inv(cepstrum, spectrum);  // Eigen's inverse includes the 1/N
  std::vector<std::complex<double>> folded(n, 0.0);
  folded[0] = cepstrum[0].real();
  for (std::size_t k = 1; k < n / 2; ++k) folded[k] = 2 * cepstrum[k].real();
  folded[n / 2] = cepstrum[n / 2].real();
  std::vector<std::complex<double>> log_response;
  fft.fwd(log_response, folded);
  std::vector<double> phase(n);
  for (std::size_t k = 0; k < n; ++k) phase[k] = log_response[k].imag();
  return phase;
}

}  // namespace rths::host
