#pragma once
#include <cmath>
#include <vector>

#include "firmware/substructure/numerical_substructure.hpp"
// Small helpers shared by the substructure tests: build an SDOF or a configuration by hand and
// run the integrator without a physical part (measured force zero).
namespace rths::test {

inline constexpr double kPi = 3.14159265358979323846;

inline StructureConfiguration sdof(double mass, double damping, double stiffness, double time_step,
                                   Integrator integrator) {
  StructureConfiguration c{};
  c.dofs = 1;
  c.time_step = time_step;
  c.integrator = integrator;
  c.mass[0][0] = mass;
  c.damping[0][0] = damping;
  c.stiffness[0][0] = stiffness;
  c.earthquake_mass[0] = mass;
  c.actuators = 1;
  c.actuator_dof[0] = 0;
  return c;
}

// Shear building: story i joins DOF i to DOF i-1 (story 0 to the ground), unit influence vector.
inline StructureConfiguration shear_building(const std::vector<double>& masses, const std::vector<double>& story_stiffness,
                                             double time_step, Integrator integrator) {
  StructureConfiguration c{};
  const int n = static_cast<int>(masses.size());
  c.dofs = n;
  c.time_step = time_step;
  c.integrator = integrator;
  for (int i = 0; i < n; ++i) {
    c.mass[i][i] = masses[i];
    c.earthquake_mass[i] = masses[i];
    c.stiffness[i][i] += story_stiffness[i];
    if (i > 0) {
      c.stiffness[i - 1][i - 1] += story_stiffness[i];
      c.stiffness[i][i - 1] -= story_stiffness[i];
      c.stiffness[i - 1][i] -= story_stiffness[i];
    }
  }
  c.actuators = 1;
  c.actuator_dof[0] = 0;
  return c;
}

// Steps with no physical force; ground(k) is the ground acceleration at t = k dt. Returns the
// displacement of `dof` at t = (k+1) dt after each step (index k).
template <class Ground>
std::vector<double> run(NumericalSubstructure& model, int steps, Ground ground, int dof = 0) {
  std::vector<double> history;
  history.reserve(steps);
  const real no_force[kMaxActuators] = {};
  real next[kMaxActuators];
  for (int k = 0; k < steps; ++k) {
    model.step(no_force, real(ground(k)), real(ground(k + 1)), next);
    history.push_back(model.displacement(dof));
  }
  return history;
}

inline double slope_of_log_log(const std::vector<double>& x, const std::vector<double>& y) {
  // least-squares slope of log y on log x
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  const double n = static_cast<double>(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double lx = std::log(x[i]), ly = std::log(y[i]);
    sx += lx;
    sy += ly;
    sxx += lx * lx;
    sxy += lx * ly;
  }
  return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

}  // namespace rths::test
