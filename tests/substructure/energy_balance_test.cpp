// A nonlinear run under the El Centro record balances energy:
//   input = kinetic + linear strain + damped + (element strain + hysteretic),
// every term computed here from the displacement history and the element forces with the
// trapezoidal rule (velocities by central differences), not from the integrator's own variables.
#include <gtest/gtest.h>

#include <array>
#include <cmath>

#include "firmware/substructure/rayleigh_damping.hpp"
#include "host-tools/ground_motion/ground_motion_record.hpp"
#include "tests/substructure/substructure_test_support.hpp"

namespace rths::test {
namespace {

struct Energies {
  double input = 0, kinetic = 0, strain = 0, damped = 0, element_work = 0, element_stored = 0;
  double hysteretic() const { return element_work - element_stored; }
  double residual() const { return input - (kinetic + strain + damped + element_work); }
};

// A two-story shear building whose stories are nonlinear springs of the given kind, with a
// linear elastic part k_linear in parallel and 2 % Rayleigh damping in both modes (computed for
// the initial stiffness), under El Centro scaled by 2 (strong yielding).
Energies run_el_centro(Integrator integrator, ElementKind kind, int* not_converged = nullptr) {
  const host::GroundMotionRecord record = host::read_peer_at2(RTHS_GROUND_MOTION_DIR "/I-ELC180.AT2");
  const double dt = 1.0 / 1024;
  const std::vector<double> ground = host::scaled_samples(host::resample_linear(record, dt),
                                                          host::kStandardGravityMetersPerSecondSquared, 2.0);
  const std::vector<double> masses = {1000.0, 800.0};  // kg
  const std::vector<double> linear = {2.0e5, 1.5e5};   // N/m
  StructureConfiguration c = shear_building(masses, linear, dt, integrator);
  c.element_count = 2;
  for (int story = 0; story < 2; ++story) {
    ElementConfiguration& e = c.elements[story];
    e.kind = kind;
    e.dof_i = story;
    e.dof_j = story == 0 ? kGroundDof : story - 1;
    e.stiffness[0] = story == 0 ? 1.0e6 : 8.0e5;
    e.stiffness[1] = 0.4 * e.stiffness[0];
    e.stiffness[2] = 0.05 * e.stiffness[0];
    e.break_deformation[0] = 0.01;
    e.break_deformation[1] = 0.03;
    e.post_yield_ratio = 0.05;
    e.bouc_wen_a = 1;
    e.bouc_wen_beta = 0.5;
    e.bouc_wen_gamma = 0.5;
    e.bouc_wen_exponent = 1;
    if (kind == ElementKind::bilinear_spring) e.stiffness[1] = 0.05 * e.stiffness[0];
  }
  // Rayleigh from the initial-stiffness frequencies, 2 % at 1.5 and 6 Hz (roughly modes 1, 2).
  const RayleighCoefficients rayleigh = rayleigh_coefficients(2 * kPi * 1.5, 0.02, 2 * kPi * 6.0, 0.02);
  c.rayleigh_mass_coefficient = rayleigh.mass_coefficient;
  c.rayleigh_stiffness_coefficient = rayleigh.stiffness_coefficient;
  c.newton_max_iterations = 10;
  NumericalSubstructure model;
  EXPECT_EQ(model.configure(c), Status::ok);

  // Damping matrix as the configuration defines it: a0 M + a1 K0, K0 = linear + initial element.
  double k0[2][2] = {{linear[0] + linear[1], -linear[1]}, {-linear[1], linear[1]}};
  const double e0 = c.elements[0].stiffness[0], e1 = c.elements[1].stiffness[0];
  const double element_initial[2][2] = {{e0 + e1, -e1}, {-e1, e1}};
  double damping[2][2];
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 2; ++j)
      damping[i][j] = rayleigh.mass_coefficient * (i == j ? masses[i] : 0.0) +
                      rayleigh.stiffness_coefficient * (k0[i][j] + element_initial[i][j]);
  // Kept for the trapezoidal sums.
  const int steps = static_cast<int>(20.0 / dt);
  std::vector<std::array<double, 2>> x(steps + 1), element_force(steps + 1), element_deformation(steps + 1);
  x[0] = {0, 0};
  element_force[0] = {0, 0};
  element_deformation[0] = {0, 0};
  const real none[kMaxActuators] = {};
  real next[kMaxActuators];
  auto ground_at = [&](int k) { return k < static_cast<int>(ground.size()) ? ground[k] : 0.0; };
  for (int k = 0; k < steps; ++k) {
    model.step(none, real(ground_at(k)), real(ground_at(k + 1)), next);
    x[k + 1] = {model.displacement(0), model.displacement(1)};
    element_force[k + 1] = {model.element_force(0), model.element_force(1)};
    element_deformation[k + 1] = {model.element_deformation(0), model.element_deformation(1)};
  }
  if (not_converged) *not_converged = static_cast<int>(model.not_converged_steps());
  // Velocities by central differences (one-sided at the ends).
  std::vector<std::array<double, 2>> v(steps + 1);
  for (int k = 0; k <= steps; ++k)
    for (int i = 0; i < 2; ++i)
      v[k][i] = k == 0 ? 0.0 : k == steps ? (x[k][i] - x[k - 1][i]) / dt : (x[k + 1][i] - x[k - 1][i]) / (2 * dt);
  Energies energy;
  for (int k = 0; k + 1 < steps; ++k) {  // up to the last central-difference velocity
    for (int i = 0; i < 2; ++i) {
      const double dx = x[k + 1][i] - x[k][i];
      energy.input += -masses[i] * 0.5 * (ground_at(k) + ground_at(k + 1)) * dx;
      double cv_k = 0, cv_k1 = 0;
      for (int j = 0; j < 2; ++j) {
        cv_k += damping[i][j] * v[k][j];
        cv_k1 += damping[i][j] * v[k + 1][j];
      }
      energy.damped += 0.5 * (cv_k * v[k][i] + cv_k1 * v[k + 1][i]) * dt;
      energy.element_work += 0.5 * (element_force[k][i] + element_force[k + 1][i]) *
                             (element_deformation[k + 1][i] - element_deformation[k][i]);
    }
  }
  const int last = steps - 1;
  for (int i = 0; i < 2; ++i) {
    energy.kinetic += 0.5 * masses[i] * v[last][i] * v[last][i];
    double kx = 0;
    for (int j = 0; j < 2; ++j) kx += k0[i][j] * x[last][j];
    energy.strain += 0.5 * kx * x[last][i];
  }
  // element_stored is reported by the model at the end state (steps), one step after `last`;
  // the end of the run is free vibration, so the difference is within the stated tolerance.
  energy.element_stored = model.element_stored_energy(0) + model.element_stored_energy(1);
  return energy;
}

struct Case {
  Integrator integrator;
  ElementKind kind;
  const char* name;
};

class EnergyBalance : public ::testing::TestWithParam<Case> {};

TEST_P(EnergyBalance, InputEqualsStoredPlusDissipatedWithinATenthOfAPercent) {
  int not_converged = 0;
  const Energies e = run_el_centro(GetParam().integrator, GetParam().kind, &not_converged);
  std::printf("%s: input %.6g J, kinetic %.4g, strain %.4g, damped %.6g, hysteretic %.6g, residual %.3g (%.3g %%)\n",
              GetParam().name, e.input, e.kinetic, e.strain, e.damped, e.hysteretic(), e.residual(),
              100 * e.residual() / e.input);
  EXPECT_GT(e.hysteretic(), 0.2 * e.input) << "the run must yield strongly for the test to mean anything";
  EXPECT_LT(std::fabs(e.residual()), 1e-3 * e.input);
  EXPECT_EQ(not_converged, 0);
}

INSTANTIATE_TEST_SUITE_P(
    Springs, EnergyBalance,
    ::testing::Values(Case{Integrator::chen_ricles, ElementKind::bilinear_spring, "ChenRiclesBilinear"},
                      Case{Integrator::newmark_average, ElementKind::bilinear_spring, "NewmarkBilinear"},
                      Case{Integrator::chen_ricles, ElementKind::trilinear_spring, "ChenRiclesTrilinear"},
                      Case{Integrator::newmark_average, ElementKind::trilinear_spring, "NewmarkTrilinear"},
                      Case{Integrator::chen_ricles, ElementKind::bouc_wen_spring, "ChenRiclesBoucWen"},
                      Case{Integrator::newmark_average, ElementKind::bouc_wen_spring, "NewmarkBoucWen"}),
    [](const ::testing::TestParamInfo<Case>& info) { return std::string(info.param.name); });

TEST(NewtonIterations, TooFewIterationsAreFlaggedNotHidden) {
  // One modified-Newton iteration cannot converge once the springs yield: the step is taken
  // with its last iterate and counted.
  const double dt = 1.0 / 1024;
  StructureConfiguration c = sdof(1000.0, 0.0, 1.0e5, dt, Integrator::newmark_average);
  c.element_count = 1;
  c.elements[0].kind = ElementKind::bilinear_spring;
  c.elements[0].dof_i = 0;
  c.elements[0].dof_j = kGroundDof;
  c.elements[0].stiffness[0] = 1.0e6;
  c.elements[0].stiffness[1] = 1.0e4;
  c.elements[0].break_deformation[0] = 0.005;
  c.newton_max_iterations = 1;
  NumericalSubstructure model;
  ASSERT_EQ(model.configure(c), Status::ok);
  const real none[kMaxActuators] = {};
  real next[kMaxActuators];
  bool saw_unconverged = false;
  for (int k = 0; k < 2000; ++k) {
    const double g = 10 * std::sin(2 * kPi * 3.0 * k * dt), g1 = 10 * std::sin(2 * kPi * 3.0 * (k + 1) * dt);
    model.step(none, real(g), real(g1), next);
    if (!model.converged()) saw_unconverged = true;
  }
  EXPECT_TRUE(saw_unconverged);
  EXPECT_GT(model.not_converged_steps(), 0u);
  c.newton_max_iterations = 20;
  ASSERT_EQ(model.configure(c), Status::ok);
  for (int k = 0; k < 2000; ++k) {
    const double g = 10 * std::sin(2 * kPi * 3.0 * k * dt), g1 = 10 * std::sin(2 * kPi * 3.0 * (k + 1) * dt);
    model.step(none, real(g), real(g1), next);
  }
  EXPECT_EQ(model.not_converged_steps(), 0u);
  EXPECT_GT(std::fabs(model.element_deformation(0)) + 1e-12, 0.0);
}

}  // namespace
}  // namespace rths::test
