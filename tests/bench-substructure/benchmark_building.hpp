#pragma once
// The shear buildings whose step cost issue 3 asks for, one definition for both benchmarks: the
// host's (substructure_benchmark.cpp, Google Benchmark) and the target's
// (tests/target-step-benchmark/image, instructions under QEMU):
// N stories of 1000 kg and 2e6 N/m, linear, or with 80 % of every story in a bilinear
// (kinematic hardening) spring that yields at 2 mm, so the nonlinear cases take the plastic
// branches and Newmark iterates.
#include "firmware/substructure/numerical_substructure.hpp"

namespace rths::bench {

inline void configure_benchmark_building(StructureConfiguration& c, int stories, bool nonlinear,
                                         Integrator integrator) {
  c = StructureConfiguration{};
  c.dofs = stories;
  c.time_step = real(1.0 / 1024);
  c.integrator = integrator;
  const real mass = 1000.0, story_stiffness = 2.0e6;
  const real linear_share = nonlinear ? real(0.2) : real(1.0);  // nonlinear: 80 % in a spring
  for (int i = 0; i < stories; ++i) {
    c.mass[i][i] = mass;
    c.earthquake_mass[i] = mass;
    const real k = linear_share * story_stiffness;
    c.stiffness[i][i] += k;
    if (i > 0) {
      c.stiffness[i - 1][i - 1] += k;
      c.stiffness[i][i - 1] -= k;
      c.stiffness[i - 1][i] -= k;
    }
    if (nonlinear) {
      ElementConfiguration& e = c.elements[c.element_count++];
      e.kind = ElementKind::bilinear_spring;
      e.dof_i = i;
      e.dof_j = i == 0 ? kGroundDof : i - 1;
      e.stiffness[0] = real(0.8) * story_stiffness;
      e.stiffness[1] = real(0.04) * story_stiffness;
      e.break_deformation[0] = real(0.002);
    }
  }
  c.rayleigh_mass_coefficient = real(0.2);
  c.rayleigh_stiffness_coefficient = real(0.001);
  c.actuators = 1;
  c.actuator_dof[0] = 0;
  c.newton_max_iterations = 4;
}

}  // namespace rths::bench
