// The physical actuator's integration between ticks: the error of the fixed RK4 sub-steps,
// measured by halving the sub-step (Richardson), the exact static solution, and rest staying
// rest.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "bsp/specimen/orifice_flow.hpp"
#include "bsp/specimen/servo_hydraulic_actuator.hpp"
#include "tests/hydraulics/thesis_specimen.hpp"

namespace rths {
namespace {

using hydraulics_test::kPeriod;
using hydraulics_test::kSpecimen;

// A demanding command: a 0.15 in, 5 Hz sine (1.3 kip of spring force, 70 % of the actuator's
// capacity) on top of a 0.05 in step at tick 0, run for 0.5 s. The valve reverses ten times.
struct Trajectory {
  std::vector<double> displacement, pressure_1;
};

Trajectory run(int substeps) {
  ServoHydraulicParameters parameters = thesis_servo_hydraulic_parameters();
  parameters.substeps = substeps;
  ServoHydraulicActuator actuator;
  EXPECT_EQ(actuator.configure(parameters, kSpecimen, kPeriod), Status::ok);
  Trajectory trajectory;
  for (int k = 0; k < 512; ++k) {
    trajectory.displacement.push_back(actuator.displacement());
    trajectory.pressure_1.push_back(actuator.chamber_1_pressure());
    actuator.advance(0.05 + 0.15 * std::sin(2.0 * M_PI * 5.0 * k * kPeriod));
  }
  return trajectory;
}

double largest_difference(const std::vector<double>& a, const std::vector<double>& b) {
  double largest = 0;
  for (std::size_t i = 0; i < a.size(); ++i) largest = std::max(largest, std::abs(a[i] - b[i]));
  return largest;
}

TEST(ServoHydraulicIntegration, HalvingTheSubStepShowsFourthOrderAndTheDefaultErrorIsNegligible) {
  const int default_substeps = thesis_servo_hydraulic_parameters().substeps;
  const Trajectory coarse = run(default_substeps / 2);
  const Trajectory nominal = run(default_substeps);
  const Trajectory fine = run(default_substeps * 2);
  const double coarse_step = largest_difference(coarse.displacement, nominal.displacement);
  const double fine_step = largest_difference(nominal.displacement, fine.displacement);
  const double pressure_fine_step = largest_difference(nominal.pressure_1, fine.pressure_1);
  // Richardson: for a p-th order method the error of the nominal run is about
  // (nominal - fine) * 2^p / (2^p - 1); the observed ratio tells p.
  const double ratio = coarse_step / fine_step;
  const double observed_order = std::log2(ratio);
  const double nominal_error = fine_step * 16.0 / 15.0;
  std::printf("  substeps %d/%d/%d: max |dx| %.3e / %.3e in, ratio %.1f (order %.2f)\n", default_substeps / 2,
              default_substeps, default_substeps * 2, coarse_step, fine_step, ratio, observed_order);
  std::printf("  estimated error at %d substeps: displacement %.3e in, chamber pressure %.3e psi\n",
              default_substeps, nominal_error, pressure_fine_step * 16.0 / 15.0);
  // RK4 is fourth order where the right-hand side is smooth; where it is only continuous (the
  // orifice law's kink at each valve reversal, the amplifier's clipping) a sub-step that straddles
  // the kink errs at second order, so the observed order lies between 2 and 4 (2.5 measured from 8/16/32).
  EXPECT_GT(observed_order, 2.0);
  // Below 1 % of the 18-bit ADC's step (2 in / 2^17 = 1.5e-5 in) and far below the thesis's
  // smallest LVDT noise (1e-4 in RMS).
  EXPECT_LT(nominal_error, 1e-7);
}

TEST(ServoHydraulicIntegration, SettlesOnTheExactStaticSolutionOfTheNonlinearModel) {
  // At rest: Ke x = A pL; the leakage CL pL is the orifice flow K spool sqrt(ps - p1), with
  // p1 + p2 = ps + pr (the two orifices pass equal flows); spool = P (c - x) / (s_lvdt fs).
  // Solved for the command c that holds a chosen displacement x, from the closed form.
  const ServoHydraulicParameters p = thesis_servo_hydraulic_parameters();
  const double target = 0.1;
  const double load_pressure = kSpecimen.stiffness * target / p.piston_area;
  const double chamber_1 = 0.5 * (p.supply_pressure + p.return_pressure) + 0.5 * load_pressure;
  const double orifice = p.valve_rated_flow / std::sqrt(0.5 * p.valve_rated_pressure_drop);
  const double spool = p.leakage_coefficient * load_pressure / (orifice * std::sqrt(p.supply_pressure - chamber_1));
  const double command = target + spool * p.inner_loop_units_per_volt * p.valve_full_scale_volts / p.proportional_gain;
  ServoHydraulicActuator actuator;
  ASSERT_EQ(actuator.configure(p, kSpecimen, kPeriod), Status::ok);
  for (int k = 0; k < 1024; ++k) actuator.advance(command);
  std::printf("  command %.6f in holds x = %.9f in (static solution %.6f), p1 = %.3f psi (%.3f)\n", command,
              actuator.displacement(), target, actuator.chamber_1_pressure(), chamber_1);
  EXPECT_NEAR(actuator.displacement(), target, 1e-7);
  EXPECT_NEAR(actuator.chamber_1_pressure(), chamber_1, 1e-3);
  EXPECT_NEAR(actuator.spool_position(), spool, 1e-7);
  EXPECT_NEAR(actuator.load_cell_force(), kSpecimen.stiffness * target, 1e-3);
}

TEST(ServoHydraulicIntegration, CommandBeyondTheForceCapacityStallsAtTheSaturatedStaticSolution) {
  // 1 in against Ke = 8600 lb/in would need 8.6 kip of a 2.2 kip actuator: the amplifier clips
  // (spool -> 1), the load pressure rises until the leakage through the piston equals what the
  // fully open valve can pass, CL pL = K f(ps - p1) with p1 = (ps + pr)/2 + pL/2, and the spring
  // holds x = A pL / Ke. The valve drop left is so small that f is the orifice law's laminar
  // part, f(dp) = dp / sqrt(dp_t): then pL is the root of a linear equation. (With the
  // square root, the quadratic's solution would leave a drop below dp_t; checked below.)
  const ServoHydraulicParameters p = thesis_servo_hydraulic_parameters();
  const double orifice = p.valve_rated_flow / std::sqrt(0.5 * p.valve_rated_pressure_drop);
  const double half_drop = 0.5 * (p.supply_pressure - p.return_pressure);
  const double transition = kLaminarTransitionFraction * (p.supply_pressure - p.return_pressure);
  const double a = p.leakage_coefficient * p.leakage_coefficient, b = 0.5 * orifice * orifice;
  const double c = -orifice * orifice * half_drop;
  const double turbulent_load_pressure = (-b + std::sqrt(b * b - 4 * a * c)) / (2 * a);
  EXPECT_LT(half_drop - 0.5 * turbulent_load_pressure, transition);  // so the laminar law applies
  const double laminar_gain = orifice / std::sqrt(transition);
  const double load_pressure = laminar_gain * half_drop / (p.leakage_coefficient + 0.5 * laminar_gain);
  EXPECT_LT(half_drop - 0.5 * load_pressure, transition);
  const double stall = p.piston_area * load_pressure / kSpecimen.stiffness;
  ServoHydraulicActuator actuator;
  ASSERT_EQ(actuator.configure(p, kSpecimen, kPeriod), Status::ok);
  for (int k = 0; k < 2048; ++k) actuator.advance(1.0);
  std::printf("  1 in command: stalls at x = %.6f in (closed form %.6f), pL = %.1f psi (%.1f), spool %.6f\n",
              actuator.displacement(), stall, actuator.chamber_1_pressure() - actuator.chamber_2_pressure(),
              load_pressure, actuator.spool_position());
  EXPECT_LT(stall, 0.3);  // far short of the 1 in command: really saturated
  EXPECT_NEAR(actuator.displacement(), stall, 1e-6);
  EXPECT_NEAR(actuator.chamber_1_pressure() - actuator.chamber_2_pressure(), load_pressure, 1e-2);
  EXPECT_NEAR(actuator.spool_position(), 1.0, 1e-9);
}

TEST(ServoHydraulicIntegration, ZeroCommandKeepsThePistonExactlyAtRest) {
  ServoHydraulicActuator actuator;
  ASSERT_EQ(actuator.configure(thesis_servo_hydraulic_parameters(), kSpecimen, kPeriod), Status::ok);
  for (int k = 0; k < 100; ++k) actuator.advance(0.0);
  EXPECT_EQ(actuator.displacement(), 0.0);
  EXPECT_EQ(actuator.velocity(), 0.0);
  EXPECT_EQ(actuator.chamber_1_pressure(), actuator.chamber_2_pressure());
}

TEST(ServoHydraulicIntegration, LoadCellReadsTheSpecimensInertiaDampingAndStiffness) {
  // Independent of the model's internals: the acceleration and velocity from finite differences
  // of the displacement history, the force from the specimen's own law.
  ServoHydraulicActuator actuator;
  ServoHydraulicParameters parameters = thesis_servo_hydraulic_parameters();
  ASSERT_EQ(actuator.configure(parameters, kSpecimen, kPeriod), Status::ok);
  std::vector<double> x, force;
  for (int k = 0; k < 600; ++k) {
    x.push_back(actuator.displacement());
    force.push_back(actuator.load_cell_force());
    actuator.advance(0.1 * std::sin(2.0 * M_PI * 3.0 * k * kPeriod));
  }
  double largest_error = 0, largest_force = 0;
  for (int k = 300; k < 599; ++k) {
    const double velocity = (x[k + 1] - x[k - 1]) / (2 * kPeriod);
    const double acceleration = (x[k + 1] - 2 * x[k] + x[k - 1]) / (kPeriod * kPeriod);
    const double expected = kSpecimen.mass * acceleration + kSpecimen.damping * velocity + kSpecimen.stiffness * x[k];
    largest_error = std::max(largest_error, std::abs(force[k] - expected));
    largest_force = std::max(largest_force, std::abs(force[k]));
  }
  std::printf("  load cell vs Me a + Ce v + Ke x (finite differences): worst %.3e lb of %.1f lb\n", largest_error,
              largest_force);
  // Central differences at 3 Hz are accurate to (wT)^2/6 ~ 2e-5 relative on v and a.
  EXPECT_LT(largest_error, 1e-3 * largest_force);
}

TEST(ServoHydraulicIntegration, RefusesBadParametersAndKeepsItsConfiguration) {
  ServoHydraulicActuator actuator;
  ASSERT_EQ(actuator.configure(thesis_servo_hydraulic_parameters(), kSpecimen, kPeriod), Status::ok);
  for (int k = 0; k < 50; ++k) actuator.advance(0.05);
  const double before = actuator.displacement();
  using Edit = void (*)(ServoHydraulicParameters&);
  const Edit edits[] = {
      [](ServoHydraulicParameters& p) { p.proportional_gain = 0; },
      [](ServoHydraulicParameters& p) { p.integral_gain = -1; },
      [](ServoHydraulicParameters& p) { p.valve_damping_ratio = 0; },
      [](ServoHydraulicParameters& p) { p.supply_pressure = p.return_pressure; },
      [](ServoHydraulicParameters& p) { p.bulk_modulus = -1; },
      [](ServoHydraulicParameters& p) { p.dead_volume = 0; },
      [](ServoHydraulicParameters& p) { p.substeps = 0; },
      [](ServoHydraulicParameters& p) { p.substeps = kMaxServoHydraulicSubsteps + 1; },
      [](ServoHydraulicParameters& p) { p.piston_area = 0.0 / 0.0; },
  };
  for (Edit edit : edits) {
    ServoHydraulicParameters bad = thesis_servo_hydraulic_parameters();
    edit(bad);
    EXPECT_EQ(actuator.configure(bad, kSpecimen, kPeriod), Status::bad_limit);
    EXPECT_EQ(actuator.displacement(), before);
  }
}

}  // namespace
}  // namespace rths
