// The Q31 and single-precision controller and filter against the double-precision design, for
// every thesis strategy (issue 8): step responses and frequency responses, with SNR in dB.
//
// Thresholds (measured values in docs/target.md, "Fixed-point build"):
//   Q31 controller and filter: SNR >= 100 dB on every response, gain within 1e-4 dB and phase
//     within 1e-3 degrees at every frequency (measured worst: 106 dB, model-based feed-forward
//     and H-infinity);
//   float: SNR >= 75 dB (measured worst: 80 dB, model-based feed-forward).
// The SNR is against the double run of the same system, for 1 in inputs. The emulated LVDT's
// noise (1e-4 in rms, examples/rigs/thesis-rig.json) is 77 dB below such a signal: Q31 keeps
// the arithmetic's error more than 20 dB under the sensor's, float only just under it.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>

#include "firmware/signal/biquad_cascade.hpp"
#include "firmware/signal/q31_biquad_cascade.hpp"
#include "firmware/signal/q31_state_space_controller.hpp"
#include "firmware/signal/state_space_controller.hpp"
#include "tests/fixed-point/controller_runs.hpp"
#include "tests/fixed-point/signal_comparison.hpp"

namespace rths::fixed_point_test {
namespace {

constexpr double kQ31MinimumSnrDb = 100.0;
constexpr double kQ31GainToleranceDb = 1e-4;
constexpr double kQ31PhaseToleranceDegrees = 1e-3;
constexpr double kFloatMinimumSnrDb = 75.0;

constexpr double kRate = 1024.0;
constexpr std::size_t kSettle = 4096;  // ticks before the steady-state window
constexpr std::size_t kWindow = 1024;  // one second: whole periods of every integer frequency
const double kFrequenciesHz[] = {1, 2, 5, 10, 20, 35, 50, 100, 200};

using DoubleController = FloatingPointStateSpaceController<double>;
using FloatController = FloatingPointStateSpaceController<float>;

struct Inputs {
  std::vector<double> desired, measured;
};

// A 1 in step of the desired displacement with the measurement at rest.
Inputs step_inputs() {
  Inputs in{std::vector<double>(2048, 1.0), std::vector<double>(2048, 0.0)};
  in.desired[0] = 0.0;
  return in;
}

// A 1 in sinusoid of the desired displacement and a measurement that follows it at 0.9 in,
// 30 degrees late (as a tracking loop would): both inputs are exercised.
Inputs sine_inputs(double hz) {
  Inputs in;
  const double w = 2 * M_PI * hz / kRate;
  for (std::size_t k = 0; k < kSettle + kWindow; ++k) {
    in.desired.push_back(std::sin(w * double(k)));
    in.measured.push_back(0.9 * std::sin(w * double(k) - M_PI / 6));
  }
  return in;
}

double decibels(double ratio) { return 20.0 * std::log10(ratio); }

struct Comparison {
  double worst_snr_db = INFINITY;
  double worst_gain_db = 0;
  double worst_phase_degrees = 0;
};

using Response = std::function<std::vector<double>(const Inputs&)>;

// One arithmetic against double: the step and every frequency.
Comparison compare(const Response& reference_response, const Response& test_response) {
  Comparison result;
  const Inputs step = step_inputs();
  result.worst_snr_db = snr_db(reference_response(step), test_response(step));
  for (double hz : kFrequenciesHz) {
    const Inputs sine = sine_inputs(hz);
    const std::vector<double> reference = reference_response(sine);
    const std::vector<double> test = test_response(sine);
    result.worst_snr_db = std::fmin(result.worst_snr_db, snr_db(reference, test, kSettle));
    const double w = 2 * M_PI * hz / kRate;
    const std::complex<double> ratio = phasor(test, w, kSettle) / phasor(reference, w, kSettle);
    result.worst_gain_db = std::fmax(result.worst_gain_db, std::fabs(decibels(std::abs(ratio))));
    result.worst_phase_degrees = std::fmax(result.worst_phase_degrees, std::fabs(std::arg(ratio) * 180 / M_PI));
  }
  return result;
}

template <class Controller>
Response controller_of(const CoefficientImage& image) {
  return [image](const Inputs& in) { return controller_response<Controller>(image, in.desired, in.measured); };
}

// The filter is driven by the desired-displacement sequence.
template <class Filter>
Response filter_of(const CoefficientImage& image) {
  return [image](const Inputs& in) { return filter_response<Filter>(image, in.desired); };
}

template <class Controller>
Comparison compare_controller(const CoefficientImage& image) {
  return compare(controller_of<DoubleController>(image), controller_of<Controller>(image));
}

template <class Filter>
Comparison compare_filter(const CoefficientImage& image) {
  return compare(filter_of<FloatingPointBiquadCascade<double>>(image), filter_of<Filter>(image));
}

void print(const char* what, const std::string& name, const Comparison& c) {
  std::printf("%-10s %-28s worst SNR %6.1f dB, gain error %.2e dB, phase error %.2e deg\n", what, name.c_str(),
              c.worst_snr_db, c.worst_gain_db, c.worst_phase_degrees);
}

TEST(FixedPointAccuracy, Q31ControllerOfEveryStrategyMatchesTheDoubleDesign) {
  for (const host::StrategyModel& model : thesis_strategies()) {
    SCOPED_TRACE(model.name);
    ASSERT_NE(model.image.flags & kFlagFixedPointScaled, 0u) << "the host tool did not scale " << model.name;
    const Comparison q31 = compare_controller<Q31StateSpaceController>(model.image);
    print("Q31", model.name, q31);
    EXPECT_GE(q31.worst_snr_db, kQ31MinimumSnrDb);
    EXPECT_LE(q31.worst_gain_db, kQ31GainToleranceDb);
    EXPECT_LE(q31.worst_phase_degrees, kQ31PhaseToleranceDegrees);
  }
}

TEST(FixedPointAccuracy, FloatControllerOfEveryStrategyAgainstTheDoubleDesign) {
  for (const host::StrategyModel& model : thesis_strategies()) {
    SCOPED_TRACE(model.name);
    const Comparison single = compare_controller<FloatController>(model.image);
    print("float", model.name, single);
    EXPECT_GE(single.worst_snr_db, kFloatMinimumSnrDb);
  }
}

TEST(FixedPointAccuracy, Q31AndFloatFeedbackFilterMatchTheDoubleDesign) {
  bool any_filter = false;
  for (const host::StrategyModel& model : thesis_strategies()) {
    if (model.image.filter_sections == 0) continue;
    any_filter = true;
    SCOPED_TRACE(model.name);
    const Comparison q31 = compare_filter<Q31BiquadCascade>(model.image);
    const Comparison single = compare_filter<FloatingPointBiquadCascade<float>>(model.image);
    print("Q31 F", model.name, q31);
    print("float F", model.name, single);
    EXPECT_GE(q31.worst_snr_db, kQ31MinimumSnrDb);
    EXPECT_LE(q31.worst_gain_db, kQ31GainToleranceDb);
    EXPECT_LE(q31.worst_phase_degrees, kQ31PhaseToleranceDegrees);
    EXPECT_GE(single.worst_snr_db, kFloatMinimumSnrDb);
  }
  EXPECT_TRUE(any_filter) << "no strategy of the thesis file has a feedback filter: the filter was not tested";
}

// The comparison can fail: a Q31 controller whose scaling wastes 12 bits everywhere (every
// exponent + 12) loses about 72 dB and must fall below the threshold.
TEST(FixedPointAccuracy, TheThresholdCatchesAScalingThatWastesBits) {
  for (const host::StrategyModel& model : thesis_strategies()) {
    if (model.image.strategy != static_cast<std::uint16_t>(TrackingStrategy::h_infinity)) continue;
    CoefficientImage coarse = model.image;
    for (auto& e : coarse.state_exponent) e = static_cast<std::int8_t>(e + 12);
    for (auto& e : coarse.input_exponent) e = static_cast<std::int8_t>(e + 12);
    coarse.output_exponent = static_cast<std::int8_t>(coarse.output_exponent + 12);
    const Comparison q31 = compare_controller<Q31StateSpaceController>(coarse);
    print("Q31 +12", model.name, q31);
    EXPECT_LT(q31.worst_snr_db, kQ31MinimumSnrDb);
    return;
  }
  FAIL() << "no H-infinity strategy in the thesis file";
}

}  // namespace
}  // namespace rths::fixed_point_test
