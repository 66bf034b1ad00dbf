// The servo-hydraulic actuator with control-structure interaction (bsp/specimen/csi_actuator):
// its simulated frequency response against its own closed-form transfer function
//   G(s) = Kp kq A Hv(s) / (D(s) + Kp kq A Hv(s)),
//   D(s) = ((m + mp) s^2 + c s + k)(V/(4 beta) s + kc) + A^2 s,
// evaluated as complex arithmetic (no state space), and the CSI effect: the specimen's stiffness
// moves the actuator's resonance and its static gain as the formulas say.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>

#include "bsp/specimen/csi_actuator.hpp"
#include "tests/hydraulics/sine_response.hpp"

namespace rths {
namespace {

constexpr double kRate = 4096.0;

// The SI set of docs/hydraulics.md and of the example rig (examples/rigs/csi-frame-4096.json).
CsiActuatorParameters si_actuator(int valve_order) {
  CsiActuatorParameters p{};
  p.proportional_gain = 250.0;      // V/m
  p.valve_flow_gain = 2.0e-4;       // m^3/s per V
  p.valve_order = valve_order;
  p.valve_time_constant = 1.0 / (2 * M_PI * 150.0);
  p.valve_frequency_hz = 150.0;
  p.valve_damping_ratio = 0.7;
  p.piston_area = 1.0e-3;           // m^2
  p.oil_bulk_modulus = 1.0e9;       // Pa (effective)
  p.chamber_volume = 5.0e-4;        // m^3
  p.leakage_coefficient = 5.0e-12;  // m^3/(s Pa)
  p.piston_mass = 10.0;             // kg
  return p;
}

SpecimenProperties first_storey(double stiffness = 1.5e6) { return {50.0, 3000.0, stiffness}; }

std::complex<double> closed_form(const CsiActuatorParameters& p, const SpecimenProperties& s, double hz) {
  const std::complex<double> j(0, 1), sv = j * (2 * M_PI * hz);
  const double wv = 2 * M_PI * p.valve_frequency_hz;
  const std::complex<double> valve =
      p.valve_order == 1 ? 1.0 / (p.valve_time_constant * sv + 1.0) : wv * wv / (sv * sv + 2 * p.valve_damping_ratio * wv * sv + wv * wv);
  const std::complex<double> d = ((s.mass + p.piston_mass) * sv * sv + s.damping * sv + s.stiffness) *
                                     (p.chamber_volume / (4 * p.oil_bulk_modulus) * sv + p.leakage_coefficient) +
                                 p.piston_area * p.piston_area * sv;
  const std::complex<double> loop = p.proportional_gain * p.valve_flow_gain * p.piston_area * valve;
  return loop / (d + loop);
}

class CsiFrequencyResponse : public ::testing::TestWithParam<int> {};

// The sampled model's response over whole cycles, less the zero-order hold's own sinc and half
// a period of delay, is the continuous G(j w) (images at 4096 Hz - f are below 1e-7 of it).
TEST_P(CsiFrequencyResponse, MatchesTheClosedFormTo100Hz) {
  const CsiActuatorParameters p = si_actuator(GetParam());
  CsiActuator actuator;
  ASSERT_EQ(actuator.configure(p, first_storey(), 1.0 / kRate), Status::ok);
  double worst = 0;
  for (const double hz : {1.0, 2.0, 5.0, 10.0, 20.0, 30.0, 40.0, 50.0, 60.0, 63.0, 70.0, 80.0, 90.0, 100.0}) {
    actuator.reset();
    const std::complex<double> measured =
        test::measure_sine_response(actuator, {hz, 1e-3, 1.0 / kRate, std::uint32_t(2 * kRate), std::uint32_t(kRate)});
    const double half = M_PI * hz / kRate;
    const std::complex<double> hold = std::sin(half) / half * std::exp(std::complex<double>(0, -half));
    const std::complex<double> expected = closed_form(p, first_storey(), hz);
    const double error = std::abs(measured / hold - expected) / std::abs(expected);
    worst = std::max(worst, error);
    EXPECT_LT(error, 5e-3) << hz << " Hz: |G| " << std::abs(measured / hold) << " against " << std::abs(expected);
  }
  std::printf("CSI actuator (valve order %d): worst relative error against the closed form, 1-100 Hz: %.2e\n", GetParam(), worst);
}

INSTANTIATE_TEST_SUITE_P(ValveOrders, CsiFrequencyResponse, ::testing::Values(1, 2));

// The resonance of the oil column with the specimen: the peak of |G| sits near
// sqrt((k + kh)/(m + mp)), kh = 4 beta A^2 / V, and moves with the specimen's k as that
// formula does.
double resonance_hz(const CsiActuatorParameters& p, const SpecimenProperties& s) {
  CsiActuator actuator;
  EXPECT_EQ(actuator.configure(p, s, 1.0 / kRate), Status::ok);
  double peak_hz = 0, peak = 0;
  for (double hz = 5; hz < 400; hz *= 1.001) {
    const double magnitude = std::abs(closed_form(p, s, hz));
    if (magnitude > peak) {
      peak = magnitude;
      peak_hz = hz;
    }
  }
  // The same peak in the simulated model (two points beside it are lower).
  const auto simulated = [&](double hz) {
    actuator.reset();
    return std::abs(test::measure_sine_response(actuator, {hz, 1e-3, 1.0 / kRate, std::uint32_t(2 * kRate), std::uint32_t(kRate)}));
  };
  const double at = simulated(std::round(peak_hz));
  EXPECT_GT(at, simulated(std::round(peak_hz) - 8));
  EXPECT_GT(at, simulated(std::round(peak_hz) + 8));
  return peak_hz;
}

TEST(CsiEffect, StifferSpecimenRaisesTheResonanceAsTheFormulaSays) {
  const CsiActuatorParameters p = si_actuator(2);
  const double kh = 4 * p.oil_bulk_modulus * p.piston_area * p.piston_area / p.chamber_volume;
  const double mass = first_storey().mass + p.piston_mass;
  const auto formula = [&](double k) { return std::sqrt((k + kh) / mass) / (2 * M_PI); };
  const double soft = resonance_hz(p, first_storey(1.5e6)), stiff = resonance_hz(p, first_storey(6.0e6));
  std::printf("CSI resonance: k = 1.5e6 N/m: %.2f Hz (formula %.2f); k = 6e6 N/m: %.2f Hz (formula %.2f)\n", soft,
              formula(1.5e6), stiff, formula(6.0e6));
  EXPECT_GT(stiff, soft * 1.1);
  // The peak sits below the undamped oil-column frequency: the inner loop and the damping pull
  // it down (measured 5.4 % and 3.6 % with this rig); the shift between the two specimens is
  // the formula's.
  EXPECT_LT(soft, formula(1.5e6));
  EXPECT_NEAR(soft, formula(1.5e6), 0.08 * formula(1.5e6));
  EXPECT_NEAR(stiff, formula(6.0e6), 0.08 * formula(6.0e6));
  EXPECT_NEAR(stiff / soft, formula(6.0e6) / formula(1.5e6), 0.02 * formula(6.0e6) / formula(1.5e6));
}

// Leakage lets the specimen's force push oil past the piston: the static gain falls with the
// specimen's stiffness, G(0) = Kp kq A / (k kc + Kp kq A), and a rigid-free specimen tracks.
TEST(CsiEffect, StaticGainFallsWithSpecimenStiffness) {
  CsiActuatorParameters p = si_actuator(1);
  p.leakage_coefficient = 2.0e-11;  // a worn actuator (four times the example's)
  for (const double k : {0.0, 1.5e6, 6.0e6}) {
    CsiActuator actuator;
    ASSERT_EQ(actuator.configure(p, first_storey(k), 1.0 / kRate), Status::ok);
    for (int i = 0; i < int(4 * kRate); ++i) actuator.advance(1e-3);
    const double loop = p.proportional_gain * p.valve_flow_gain * p.piston_area;
    EXPECT_NEAR(actuator.displacement() / 1e-3, loop / (k * p.leakage_coefficient + loop), 1e-6) << k;
  }
}

TEST(CsiActuator, RefusesNonPhysicalParameters) {
  CsiActuator actuator;
  CsiActuatorParameters p = si_actuator(1);
  p.piston_area = 0;
  EXPECT_EQ(actuator.configure(p, first_storey(), 1.0 / kRate), Status::bad_structure);
  p = si_actuator(3);
  EXPECT_EQ(actuator.configure(p, first_storey(), 1.0 / kRate), Status::bad_structure);
  p = si_actuator(1);
  p.leakage_coefficient = -1;
  EXPECT_EQ(actuator.configure(p, first_storey(), 1.0 / kRate), Status::bad_structure);
}

}  // namespace
}  // namespace rths
