#pragma once
#include <vector>

#include "firmware/coefficients/coefficient_image.hpp"
// A coefficient set's controller or feedback filter run in Q31 or in single precision, against
// the same system in double (the design): the step response and steady-state sines, as SNR in
// dB and as the gain and phase error of each sine. `rths arithmetic` prints it for a lab's own
// set before it is flashed into a Q31 or float image; tests/fixed-point holds the thesis sets
// to thresholds with it.
namespace rths::host {

enum class ComparedPart { controller, feedback_filter };
enum class ComparedArithmetic { q31, single_precision };

struct FrequencyComparison {
  double frequency_hz = 0;
  double snr_db = 0;
  double gain_error_db = 0;       // 20 log10 |H_test / H_double|
  double phase_error_degrees = 0;  // arg(H_test / H_double)
};

struct ArithmeticComparison {
  double step_snr_db = 0;
  std::vector<FrequencyComparison> frequencies;
  double worst_snr_db() const;
  double worst_gain_error_db() const;       // largest magnitude
  double worst_phase_error_degrees() const;  // largest magnitude
};

// The frequencies compared (Hz): every one has a whole number of periods in the one-second window.
const std::vector<double>& compared_frequencies_hz();

// Inputs, 1 in: a step of the desired displacement with the measurement at rest; sines of the
// desired displacement with a measurement 0.9 in and 30 degrees behind (both inputs in use).
// The filter sees the desired-displacement sequence. `image` must pass check_coefficient_image.
ArithmeticComparison compare_with_double(const CoefficientImage& image, ComparedPart part, ComparedArithmetic arithmetic);

}  // namespace rths::host
