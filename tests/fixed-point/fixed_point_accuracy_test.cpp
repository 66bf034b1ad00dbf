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
#include <string>

#include "firmware/tick/rig_configuration.hpp"
#include "host-tools/arithmetic/arithmetic_comparison.hpp"
#include "tests/fixed-point/controller_runs.hpp"

namespace rths::fixed_point_test {
namespace {

using host::ArithmeticComparison;
using host::ComparedArithmetic;
using host::ComparedPart;
using host::compare_with_double;

constexpr double kQ31MinimumSnrDb = 100.0;
constexpr double kQ31GainToleranceDb = 1e-4;
constexpr double kQ31PhaseToleranceDegrees = 1e-3;
constexpr double kFloatMinimumSnrDb = 75.0;

void print(const char* what, const std::string& name, const ArithmeticComparison& c) {
  std::printf("%-10s %-28s worst SNR %6.1f dB, gain error %.2e dB, phase error %.2e deg\n", what, name.c_str(),
              c.worst_snr_db(), c.worst_gain_error_db(), c.worst_phase_error_degrees());
}

TEST(FixedPointAccuracy, Q31ControllerOfEveryStrategyMatchesTheDoubleDesign) {
  for (const host::StrategyModel& model : thesis_strategies()) {
    SCOPED_TRACE(model.name);
    ASSERT_NE(model.image.flags & kFlagFixedPointScaled, 0u) << "the host tool did not scale " << model.name;
    const ArithmeticComparison q31 = compare_with_double(model.image, ComparedPart::controller, ComparedArithmetic::q31);
    print("Q31", model.name, q31);
    EXPECT_EQ(q31.frequencies.size(), host::compared_frequencies_hz().size());
    EXPECT_GE(q31.worst_snr_db(), kQ31MinimumSnrDb);
    EXPECT_LE(q31.worst_gain_error_db(), kQ31GainToleranceDb);
    EXPECT_LE(q31.worst_phase_error_degrees(), kQ31PhaseToleranceDegrees);
  }
}

TEST(FixedPointAccuracy, FloatControllerOfEveryStrategyAgainstTheDoubleDesign) {
  for (const host::StrategyModel& model : thesis_strategies()) {
    SCOPED_TRACE(model.name);
    const ArithmeticComparison single =
        compare_with_double(model.image, ComparedPart::controller, ComparedArithmetic::single_precision);
    print("float", model.name, single);
    EXPECT_GE(single.worst_snr_db(), kFloatMinimumSnrDb);
  }
}

TEST(FixedPointAccuracy, Q31AndFloatFeedbackFilterMatchTheDoubleDesign) {
  bool any_filter = false;
  for (const host::StrategyModel& model : thesis_strategies()) {
    if (model.image.filter_sections == 0) continue;
    any_filter = true;
    SCOPED_TRACE(model.name);
    const ArithmeticComparison q31 = compare_with_double(model.image, ComparedPart::feedback_filter, ComparedArithmetic::q31);
    const ArithmeticComparison single =
        compare_with_double(model.image, ComparedPart::feedback_filter, ComparedArithmetic::single_precision);
    print("Q31 F", model.name, q31);
    print("float F", model.name, single);
    EXPECT_GE(q31.worst_snr_db(), kQ31MinimumSnrDb);
    EXPECT_LE(q31.worst_gain_error_db(), kQ31GainToleranceDb);
    EXPECT_LE(q31.worst_phase_error_degrees(), kQ31PhaseToleranceDegrees);
    EXPECT_GE(single.worst_snr_db(), kFloatMinimumSnrDb);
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
    const ArithmeticComparison q31 = compare_with_double(coarse, ComparedPart::controller, ComparedArithmetic::q31);
    print("Q31 +12", model.name, q31);
    EXPECT_LT(q31.worst_snr_db(), kQ31MinimumSnrDb);
    return;
  }
  FAIL() << "no H-infinity strategy in the thesis file";
}

// The measure itself, on a system whose answer is known: x_c = g x_d (order 0), g = 1/3 in
// float: the gain error is float's rounding of g, and the phase error 0.
TEST(FixedPointAccuracy, TheMeasureGivesTheKnownErrorOfAStaticGain) {
  CoefficientImage image = make_inner_loop_only_image(kThesisTickRateHz);
  image.d[0] = 1.0 / 3.0;
  image.output_exponent = 1;  // |x_c| <= 4/3 < 2
  seal_coefficient_image(image);
  const ArithmeticComparison single =
      compare_with_double(image, ComparedPart::controller, ComparedArithmetic::single_precision);
  const double float_gain_error_db = 20 * std::log10(double(float(1.0 / 3.0)) * 3.0);
  for (const host::FrequencyComparison& f : single.frequencies) {
    // Within a half: the sines' own rounding to float adds to the gain's (measured: 29 % at
    // 200 Hz, where the window holds few distinct phases, a few % elsewhere).
    EXPECT_NEAR(f.gain_error_db, float_gain_error_db, 0.5 * std::fabs(float_gain_error_db)) << f.frequency_hz;
    EXPECT_NEAR(f.phase_error_degrees, 0.0, 1e-9);
  }
  // A gain error e of every sample is an SNR of -20 log10 |e| (float's 1/3: 2^-25 relative).
  EXPECT_NEAR(single.step_snr_db, -20 * std::log10(std::fabs(double(float(1.0 / 3.0)) * 3.0 - 1.0)), 0.1);
}

}  // namespace
}  // namespace rths::fixed_point_test
