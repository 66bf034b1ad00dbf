// SDOF free and harmonically forced vibration against closed-form solutions, for both
// integrators; the observed order of accuracy; unconditional stability; period elongation.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>

#include "firmware/substructure/rayleigh_damping.hpp"
#include "tests/substructure/substructure_test_support.hpp"

namespace rths::test {
namespace {

struct Oscillator {
  double mass = 2.0;
  double frequency = 2 * kPi * 2.0;  // rad/s
  double damping_ratio = 0.05;
  double stiffness() const { return mass * frequency * frequency; }
  double damping() const { return 2 * damping_ratio * mass * frequency; }
};

// x(t) of m x'' + c x' + k x = 0 from x0, v0 (underdamped).
double free_response(const Oscillator& o, double x0, double v0, double t) {
  const double zw = o.damping_ratio * o.frequency;
  const double wd = o.frequency * std::sqrt(1 - o.damping_ratio * o.damping_ratio);
  return std::exp(-zw * t) * (x0 * std::cos(wd * t) + (v0 + zw * x0) / wd * std::sin(wd * t));
}

// x(t) of m x'' + c x' + k x = -m A sin(W t) from rest: steady state plus the free response that
// cancels its initial values.
double forced_response(const Oscillator& o, double amplitude, double forcing_frequency, double t) {
  const std::complex<double> receptance =
      1.0 / std::complex<double>(o.stiffness() - o.mass * forcing_frequency * forcing_frequency,
                                 o.damping() * forcing_frequency);
  const std::complex<double> response = -o.mass * amplitude * receptance;  // x_p = Im(response e^{iWt})
  const double steady = std::imag(response * std::exp(std::complex<double>(0, forcing_frequency * t)));
  const double steady_x0 = std::imag(response);
  const double steady_v0 = forcing_frequency * std::real(response);
  return steady + free_response(o, -steady_x0, -steady_v0, t);
}

StructureConfiguration oscillator_configuration(const Oscillator& o, double dt, Integrator integrator) {
  return sdof(o.mass, o.damping(), o.stiffness(), dt, integrator);
}

double free_vibration_error(Integrator integrator, double dt, double duration) {
  const Oscillator o;
  NumericalSubstructure model;
  EXPECT_EQ(model.configure(oscillator_configuration(o, dt, integrator)), Status::ok);
  const double x0 = 0.01, v0 = -0.05;
  const real initial_x[kMaxDofs] = {real(x0)}, initial_v[kMaxDofs] = {real(v0)};
  model.set_state(initial_x, initial_v);
  const int steps = static_cast<int>(std::lround(duration / dt));
  const std::vector<double> x = run(model, steps, [](int) { return 0.0; });
  double error = 0;
  for (int k = 0; k < steps; ++k) error = std::max(error, std::fabs(x[k] - free_response(o, x0, v0, (k + 1) * dt)));
  return error;
}

double forced_vibration_error(Integrator integrator, double dt, double duration) {
  const Oscillator o;
  const double amplitude = 50.0, forcing_frequency = 0.7 * o.frequency;
  NumericalSubstructure model;
  EXPECT_EQ(model.configure(oscillator_configuration(o, dt, integrator)), Status::ok);
  const int steps = static_cast<int>(std::lround(duration / dt));
  const std::vector<double> x =
      run(model, steps, [&](int k) { return amplitude * std::sin(forcing_frequency * k * dt); });
  double error = 0;
  for (int k = 0; k < steps; ++k)
    error = std::max(error, std::fabs(x[k] - forced_response(o, amplitude, forcing_frequency, (k + 1) * dt)));
  return error;
}

class SdofBothIntegrators : public ::testing::TestWithParam<Integrator> {};

TEST_P(SdofBothIntegrators, FreeVibrationMatchesClosedFormAtTheTickRate) {
  // 2 Hz, 5 % damping, 3 s at 1024 Hz: phase error ~ (w dt)^2 / 12 per radian, far below 1e-3.
  const double amplitude = 0.01;
  EXPECT_LT(free_vibration_error(GetParam(), 1.0 / 1024, 3.0), 1e-3 * amplitude);
}

TEST_P(SdofBothIntegrators, HarmonicForcedVibrationMatchesClosedFormAtTheTickRate) {
  const Oscillator o;
  const double static_response = 50.0 / (o.frequency * o.frequency);
  EXPECT_LT(forced_vibration_error(GetParam(), 1.0 / 1024, 3.0), 1e-3 * static_response);
}

TEST_P(SdofBothIntegrators, ErrorIsSecondOrderInTheTimeStep) {
  std::vector<double> steps, free_errors, forced_errors;
  for (double dt = 0.01; dt > 0.0011; dt /= 2) {
    steps.push_back(dt);
    free_errors.push_back(free_vibration_error(GetParam(), dt, 2.0));
    forced_errors.push_back(forced_vibration_error(GetParam(), dt, 2.0));
  }
  const double free_order = slope_of_log_log(steps, free_errors);
  const double forced_order = slope_of_log_log(steps, forced_errors);
  RecordProperty("free_order", std::to_string(free_order));
  RecordProperty("forced_order", std::to_string(forced_order));
  std::printf("observed order: free %.4f, forced %.4f\n", free_order, forced_order);
  EXPECT_NEAR(free_order, 2.0, 0.1);
  EXPECT_NEAR(forced_order, 2.0, 0.1);
}

TEST_P(SdofBothIntegrators, UnconditionallyStableFarAboveTheExplicitLimit) {
  // Central difference diverges for w dt > 2; these stay bounded at w dt up to 1000. A one-tick
  // ground-acceleration pulse sets the oscillator going from rest; an unstable scheme would grow
  // by orders of magnitude over 4000 steps, a stable undamped one keeps its amplitude.
  for (double omega_dt : {5.0, 50.0, 1000.0}) {
    const double dt = 1.0 / 1024, w = omega_dt / dt;
    NumericalSubstructure model;
    ASSERT_EQ(model.configure(sdof(1.0, 0.0, w * w, dt, GetParam())), Status::ok);
    const std::vector<double> x = run(model, 4000, [](int k) { return k == 1 ? 1.0 : 0.0; });
    double early = 0, late = 0;
    for (int k = 0; k < 1000; ++k) early = std::max(early, std::fabs(x[k]));
    for (int k = 3000; k < 4000; ++k) late = std::max(late, std::fabs(x[k]));
    EXPECT_GT(early, 0.0) << "w dt = " << omega_dt;
    EXPECT_TRUE(std::isfinite(late)) << "w dt = " << omega_dt;
    EXPECT_LE(late, early * 1.001) << "w dt = " << omega_dt;
  }
}

TEST_P(SdofBothIntegrators, PeriodElongationAndZeroAmplitudeDecayMatchTheAverageAccelerationFormula) {
  // Undamped free vibration. Any two-state linear recurrence gives x(k+1) = p x(k) - q x(k-1);
  // the least-squares fit of p, q over the run gives the discrete frequency (p = 2 cos(w' dt),
  // q = 1 when there is no numerical damping). Average acceleration, and Chen-Ricles whose
  // amplification matrix has the same trace (2 - alpha (w dt)^2) and determinant (1) for a
  // linear SDOF: tan(w' dt / 2) = w dt / 2, so T'/T = (w dt / 2) / atan(w dt / 2).
  for (double omega_dt : {0.05, 0.3, 1.0, 2.0, 4.0}) {
    const double dt = 1.0 / 1024, w = omega_dt / dt;
    NumericalSubstructure model;
    ASSERT_EQ(model.configure(sdof(1.0, 0.0, w * w, dt, GetParam())), Status::ok);
    const real x0[kMaxDofs] = {real(1)}, v0[kMaxDofs] = {real(0.3 * w)};
    model.set_state(x0, v0);
    std::vector<double> x = {1.0};
    const std::vector<double> steps = run(model, 3000, [](int) { return 0.0; });
    x.insert(x.end(), steps.begin(), steps.end());
    // Normal equations of [x_k, -x_{k-1}] [p; q] = x_{k+1}.
    double a11 = 0, a12 = 0, a22 = 0, b1 = 0, b2 = 0;
    for (std::size_t k = 1; k + 1 < x.size(); ++k) {
      a11 += x[k] * x[k];
      a12 -= x[k] * x[k - 1];
      a22 += x[k - 1] * x[k - 1];
      b1 += x[k] * x[k + 1];
      b2 -= x[k - 1] * x[k + 1];
    }
    const double det = a11 * a22 - a12 * a12;
    const double p = (b1 * a22 - a12 * b2) / det, q = (a11 * b2 - a12 * b1) / det;
    const double discrete_omega_dt = std::acos(p / 2);
    const double observed_ratio = omega_dt / discrete_omega_dt;
    const double formula_ratio = (omega_dt / 2) / std::atan(omega_dt / 2);
    EXPECT_NEAR(q, 1.0, 1e-9) << "w dt = " << omega_dt;
    EXPECT_NEAR(observed_ratio, formula_ratio, 1e-8 * formula_ratio) << "w dt = " << omega_dt;
  }
}

TEST_P(SdofBothIntegrators, MassAndStiffnessProportionalDampingGiveTheRequestedRatio) {
  // Damping only through the Rayleigh terms (C = a0 M or C = a1 K), from the helpers, against
  // the closed form with zeta = 5 %.
  const Oscillator o;
  for (const RayleighCoefficients& r : {mass_proportional_damping(o.frequency, o.damping_ratio),
                                        stiffness_proportional_damping(o.frequency, o.damping_ratio)}) {
    const double dt = 1.0 / 1024;
    StructureConfiguration c = sdof(o.mass, 0.0, o.stiffness(), dt, GetParam());
    c.rayleigh_mass_coefficient = r.mass_coefficient;
    c.rayleigh_stiffness_coefficient = r.stiffness_coefficient;
    NumericalSubstructure model;
    ASSERT_EQ(model.configure(c), Status::ok);
    const real x0[kMaxDofs] = {real(0.01)}, v0[kMaxDofs] = {};
    model.set_state(x0, v0);
    const std::vector<double> x = run(model, 3072, [](int) { return 0.0; });
    double error = 0;
    for (int k = 0; k < 3072; ++k) error = std::max(error, std::fabs(x[k] - free_response(o, 0.01, 0.0, (k + 1) * dt)));
    EXPECT_LT(error, 1e-3 * 0.01) << "a0 = " << r.mass_coefficient << ", a1 = " << r.stiffness_coefficient;
  }
}

INSTANTIATE_TEST_SUITE_P(Integrators, SdofBothIntegrators,
                         ::testing::Values(Integrator::chen_ricles, Integrator::newmark_average),
                         [](const ::testing::TestParamInfo<Integrator>& info) {
                           return info.param == Integrator::chen_ricles ? std::string("ChenRicles")
                                                                        : std::string("Newmark");
                         });

}  // namespace
}  // namespace rths::test
