#include "host-tools/arithmetic/arithmetic_comparison.hpp"

#include <cmath>
#include <complex>
#include <functional>

#include "firmware/signal/biquad_cascade.hpp"
#include "firmware/signal/q31_biquad_cascade.hpp"
#include "firmware/signal/q31_state_space_controller.hpp"
#include "firmware/signal/state_space_controller.hpp"

namespace rths::host {
namespace {

constexpr double kRate = 1024.0;
constexpr std::size_t kSettle = 4096;  // ticks before the steady-state window
constexpr std::size_t kWindow = 1024;  // one second
constexpr std::size_t kStepTicks = 2048;

struct Inputs {
  std::vector<double> desired, measured;
};

Inputs step_inputs() {
  Inputs in{std::vector<double>(kStepTicks, 1.0), std::vector<double>(kStepTicks, 0.0)};
  in.desired[0] = 0.0;
  return in;
}

Inputs sine_inputs(double hz) {
  Inputs in;
  const double w = 2 * M_PI * hz / kRate;
  for (std::size_t k = 0; k < kSettle + kWindow; ++k) {
    in.desired.push_back(std::sin(w * double(k)));
    in.measured.push_back(0.9 * std::sin(w * double(k) - M_PI / 6));
  }
  return in;
}

// 10 log10(sum reference^2 / sum (test - reference)^2) from sample `from`; +inf when equal.
double snr_db(const std::vector<double>& reference, const std::vector<double>& test, std::size_t from) {
  double signal = 0, noise = 0;
  for (std::size_t k = from; k < reference.size(); ++k) {
    signal += reference[k] * reference[k];
    noise += (test[k] - reference[k]) * (test[k] - reference[k]);
  }
  return noise == 0 ? INFINITY : 10.0 * std::log10(signal / noise);
}

// The phasor of x(k) ~ A cos(w k + phi) over [from, end), a whole number of periods.
std::complex<double> phasor(const std::vector<double>& x, double w, std::size_t from) {
  std::complex<double> sum = 0;
  for (std::size_t k = from; k < x.size(); ++k) sum += x[k] * std::exp(std::complex<double>(0, -w * double(k)));
  return 2.0 * sum / double(x.size() - from);
}

using Response = std::function<std::vector<double>(const Inputs&)>;

template <class Controller>
Response controller_of(const CoefficientImage& image) {
  return [image](const Inputs& in) {
    Controller controller;
    controller.configure(image);
    std::vector<double> command(in.desired.size());
    for (std::size_t k = 0; k < in.desired.size(); ++k) {
      command[k] = double(controller.output(in.desired[k], in.measured[k]));
      controller.commit(in.desired[k], in.measured[k]);
    }
    return command;
  };
}

template <class Filter>
Response filter_of(const CoefficientImage& image) {
  return [image](const Inputs& in) {
    Filter filter;
    filter.configure(image);
    std::vector<double> output(in.desired.size());
    for (std::size_t k = 0; k < in.desired.size(); ++k) output[k] = double(filter.step(in.desired[k]));
    return output;
  };
}

ArithmeticComparison compare(const Response& reference_response, const Response& test_response) {
  ArithmeticComparison result;
  const Inputs step = step_inputs();
  result.step_snr_db = snr_db(reference_response(step), test_response(step), 0);
  for (double hz : compared_frequencies_hz()) {
    const Inputs sine = sine_inputs(hz);
    const std::vector<double> reference = reference_response(sine);
    const std::vector<double> test = test_response(sine);
    const double w = 2 * M_PI * hz / kRate;
    const std::complex<double> ratio = phasor(test, w, kSettle) / phasor(reference, w, kSettle);
    result.frequencies.push_back(
        {hz, snr_db(reference, test, kSettle), 20.0 * std::log10(std::abs(ratio)), std::arg(ratio) * 180 / M_PI});
  }
  return result;
}

}  // namespace

const std::vector<double>& compared_frequencies_hz() {
  static const std::vector<double> frequencies = {1, 2, 5, 10, 20, 35, 50, 100, 200};
  return frequencies;
}

double ArithmeticComparison::worst_snr_db() const {
  double worst = step_snr_db;
  for (const FrequencyComparison& f : frequencies) worst = std::fmin(worst, f.snr_db);
  return worst;
}

double ArithmeticComparison::worst_gain_error_db() const {
  double worst = 0;
  for (const FrequencyComparison& f : frequencies) worst = std::fmax(worst, std::fabs(f.gain_error_db));
  return worst;
}

double ArithmeticComparison::worst_phase_error_degrees() const {
  double worst = 0;
  for (const FrequencyComparison& f : frequencies) worst = std::fmax(worst, std::fabs(f.phase_error_degrees));
  return worst;
}

ArithmeticComparison compare_with_double(const CoefficientImage& image, ComparedPart part, ComparedArithmetic arithmetic) {
  const bool q31 = arithmetic == ComparedArithmetic::q31;
  if (part == ComparedPart::controller) {
    const Response reference = controller_of<FloatingPointStateSpaceController<double>>(image);
    return compare(reference, q31 ? controller_of<Q31StateSpaceController>(image)
                                  : controller_of<FloatingPointStateSpaceController<float>>(image));
  }
  const Response reference = filter_of<FloatingPointBiquadCascade<double>>(image);
  return compare(reference, q31 ? filter_of<Q31BiquadCascade>(image) : filter_of<FloatingPointBiquadCascade<float>>(image));
}

}  // namespace rths::host
