// The physical actuator's small-signal frequency response: against its own analytic
// linearisation (checks the equations and the integrator) and against the thesis's identified
// G(s) (checks the calibration), and its change with the inner-loop P gain.
#include <gtest/gtest.h>

#include <cstdio>

#include "bsp/specimen/servo_hydraulic_actuator.hpp"
#include "linearised_servo_hydraulic.hpp"
#include "sine_response.hpp"
#include "tests/hydraulics/thesis_specimen.hpp"

namespace rths {
namespace {

using hydraulics_test::kPeriod;
using hydraulics_test::kSpecimen;
// The model's response departs from its linearisation in proportion to the amplitude (the
// orifice law's kink at spool = 0 makes the valve's pressure sensitivity grow with |spool|): at
// 0.005 in the gain is 0.65 % low at 20 Hz. The small-signal response is therefore taken as the
// limit a -> 0, extrapolated from a and a/2: H0 = 2 H(a/2) - H(a).
constexpr double kSmallAmplitude = 0.004;
const double kFrequencies[] = {0.5, 1, 2, 3, 5, 7, 10, 12, 15, 17, 20};

std::complex<double> simulated_response_at(const ServoHydraulicParameters& parameters, double frequency_hz,
                                           double amplitude) {
  ServoHydraulicActuator actuator;
  EXPECT_EQ(actuator.configure(parameters, kSpecimen, kPeriod), Status::ok);
  // 0.25 s settles the slowest closed-loop pole (~170 rad/s) to below 1e-18; the window holds
  // whole cycles of every frequency in the list (2 s: a multiple of 1/0.5 Hz).
  const test::SineResponseSettings settings{frequency_hz, amplitude, kPeriod, 256, 2048};
  return test::measure_sine_response(actuator, settings);
}

std::complex<double> simulated_response(const ServoHydraulicParameters& parameters, double frequency_hz) {
  return 2.0 * simulated_response_at(parameters, frequency_hz, 0.5 * kSmallAmplitude) -
         simulated_response_at(parameters, frequency_hz, kSmallAmplitude);
}

struct ResponseError {
  double magnitude;  // |H_sim| / |H_ref| - 1
  double phase;      // degrees, arg H_sim - arg H_ref
};

ResponseError compare(std::complex<double> simulated, std::complex<double> reference) {
  const std::complex<double> ratio = simulated / reference;
  return {std::abs(ratio) - 1.0, test::phase_degrees(ratio)};
}

TEST(ServoHydraulicResponse, SmallSignalMatchesItsAnalyticLinearisation) {
  const ServoHydraulicParameters parameters = thesis_servo_hydraulic_parameters();
  double worst_magnitude = 0, worst_phase = 0;
  for (double f : kFrequencies) {
    const auto reference =
        test::through_zero_order_hold(test::linearised_servo_hydraulic(parameters, kSpecimen, f), f, kPeriod);
    const ResponseError error = compare(simulated_response(parameters, f), reference);
    std::printf("  %5.1f Hz: simulated vs linearised: magnitude %+.2e, phase %+.4f deg\n", f, error.magnitude,
                error.phase);
    worst_magnitude = std::max(worst_magnitude, std::abs(error.magnitude));
    worst_phase = std::max(worst_phase, std::abs(error.phase));
  }
  std::printf("  worst: magnitude %.2e, phase %.4f deg\n", worst_magnitude, worst_phase);
  // What is left is the amplitude extrapolation's own error (second order in the amplitude) and
  // the hold's neglected aliases; the integrator contributes < 1e-8.
  EXPECT_LT(worst_magnitude, 2e-4);
  EXPECT_LT(worst_phase, 0.01);
}

TEST(ServoHydraulicResponse, NominalGainMatchesThesisIdentifiedPlantBelow20Hz) {
  const ServoHydraulicParameters parameters = thesis_servo_hydraulic_parameters();
  double worst_magnitude = 0, worst_phase = 0;
  for (double f : kFrequencies) {
    const auto reference = test::through_zero_order_hold(test::thesis_identified_plant(f), f, kPeriod);
    const ResponseError error = compare(simulated_response(parameters, f), reference);
    std::printf("  %5.1f Hz: simulated vs thesis G(s): magnitude %+.2e, phase %+.4f deg\n", f, error.magnitude,
                error.phase);
    worst_magnitude = std::max(worst_magnitude, std::abs(error.magnitude));
    worst_phase = std::max(worst_phase, std::abs(error.phase));
  }
  std::printf("  worst: magnitude %.2e, phase %.4f deg\n", worst_magnitude, worst_phase);
  // Stated tolerance (docs/hydraulics.md): 0.5 % in magnitude, 0.3 degree in phase, 0.5-20 Hz.
  EXPECT_LT(worst_magnitude, 0.005);
  EXPECT_LT(worst_phase, 0.3);
}

// Delay seen at a frequency: -phase / omega, in seconds.
double delay_at(std::complex<double> response, double frequency_hz) {
  return -std::arg(response) / (2.0 * M_PI * frequency_hz);
}

TEST(ServoHydraulicResponse, DepartureFromLinearityIsProportionalToAmplitude) {
  // Justifies the extrapolation above: halving the amplitude halves the departure.
  const ServoHydraulicParameters parameters = thesis_servo_hydraulic_parameters();
  const double f = 20.0;
  const auto linearised =
      test::through_zero_order_hold(test::linearised_servo_hydraulic(parameters, kSpecimen, f), f, kPeriod);
  const double departure = std::abs(simulated_response_at(parameters, f, kSmallAmplitude) / linearised) - 1.0;
  const double half_departure =
      std::abs(simulated_response_at(parameters, f, 0.5 * kSmallAmplitude) / linearised) - 1.0;
  std::printf("  20 Hz gain departure: %+.3e at %.4f in, %+.3e at %.4f in\n", departure, kSmallAmplitude,
              half_departure, 0.5 * kSmallAmplitude);
  EXPECT_LT(departure, -1e-3);
  EXPECT_NEAR(departure / half_departure, 2.0, 0.05);
}

TEST(ServoHydraulicResponse, HigherProportionalGainMeansLessLagAndDcGainNearerOne) {
  const double gains[] = {2.5, 3.0, 3.5};
  double previous_delay = 1.0, previous_magnitude = 0.0;
  for (double gain : gains) {
    ServoHydraulicParameters parameters = thesis_servo_hydraulic_parameters();
    parameters.proportional_gain = gain;
    const double f = 5.0;
    const auto simulated = simulated_response(parameters, f);
    const auto linearised =
        test::through_zero_order_hold(test::linearised_servo_hydraulic(parameters, kSpecimen, f), f, kPeriod);
    // The hold itself delays by half a tick; take it out to report the actuator's own lag.
    const double delay = delay_at(simulated, f) - 0.5 * kPeriod;
    const double low_frequency_magnitude = std::abs(simulated_response(parameters, 0.5));
    std::printf("  P = %.1f: lag at 5 Hz %.3f ms (linearised %.3f ms), |H(0.5 Hz)| = %.4f\n", gain, delay * 1e3,
                (delay_at(linearised, f) - 0.5 * kPeriod) * 1e3, low_frequency_magnitude);
    EXPECT_LT(delay, previous_delay) << "P = " << gain;
    EXPECT_GT(low_frequency_magnitude, previous_magnitude) << "P = " << gain;
    EXPECT_NEAR(delay, delay_at(linearised, f) - 0.5 * kPeriod, 2e-5) << "P = " << gain;
    previous_delay = delay;
    previous_magnitude = low_frequency_magnitude;
  }
}

}  // namespace
}  // namespace rths
