// configure() refuses bad input with the field and the problem, and takes nothing when it does.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "tests/substructure/substructure_test_support.hpp"

namespace rths::test {
namespace {

StructureConfiguration good() {
  StructureConfiguration c = shear_building({2.0, 1.0}, {300.0, 200.0}, 1.0 / 1024, Integrator::newmark_average);
  c.element_count = 1;
  c.elements[0].kind = ElementKind::bilinear_spring;
  c.elements[0].dof_i = 1;
  c.elements[0].dof_j = 0;
  c.elements[0].stiffness[0] = 100;
  c.elements[0].stiffness[1] = 10;
  c.elements[0].break_deformation[0] = 0.01;
  return c;
}

struct BadCase {
  const char* name;
  void (*spoil)(StructureConfiguration&);
  const char* field;
  Status status;
};

const BadCase kBadCases[] = {
    {"no DOFs", [](StructureConfiguration& c) { c.dofs = 0; }, "dofs", Status::bad_dimension},
    {"too many DOFs", [](StructureConfiguration& c) { c.dofs = kMaxDofs + 1; }, "dofs", Status::bad_dimension},
    {"zero time step", [](StructureConfiguration& c) { c.time_step = 0; }, "time_step", Status::bad_structure},
    {"NaN time step", [](StructureConfiguration& c) { c.time_step = std::nan(""); }, "time_step", Status::bad_structure},
    {"unknown integrator", [](StructureConfiguration& c) { c.integrator = static_cast<Integrator>(7); }, "integrator",
     Status::bad_structure},
    {"massless DOF", [](StructureConfiguration& c) { c.mass[1][1] = 0; }, "mass", Status::bad_structure},
    {"singular mass", [](StructureConfiguration& c) { c.mass[0][0] = c.mass[1][1] = c.mass[0][1] = c.mass[1][0] = 1; },
     "mass", Status::bad_structure},
    {"asymmetric stiffness", [](StructureConfiguration& c) { c.stiffness[0][1] += 1; }, "stiffness",
     Status::bad_structure},
    {"infinite damping", [](StructureConfiguration& c) { c.damping[0][0] = INFINITY; }, "damping", Status::not_finite},
    {"NaN earthquake mass", [](StructureConfiguration& c) { c.earthquake_mass[1] = std::nan(""); }, "earthquake_mass",
     Status::not_finite},
    {"negative Rayleigh", [](StructureConfiguration& c) { c.rayleigh_mass_coefficient = -1; },
     "rayleigh_mass_coefficient", Status::bad_structure},
    {"actuator off the model", [](StructureConfiguration& c) { c.actuator_dof[0] = 2; }, "actuator_dof",
     Status::bad_structure},
    {"no actuator", [](StructureConfiguration& c) { c.actuators = 0; }, "actuators", Status::bad_dimension},
    {"post-yield stiffer than elastic", [](StructureConfiguration& c) { c.elements[0].stiffness[1] = 1000; },
     "elements", Status::bad_structure},
    {"element to itself", [](StructureConfiguration& c) { c.elements[0].dof_j = 1; }, "elements",
     Status::bad_structure},
    {"too many elements", [](StructureConfiguration& c) { c.element_count = kMaxElements + 1; }, "element_count",
     Status::bad_dimension},
    {"negative iterations", [](StructureConfiguration& c) { c.newton_max_iterations = -1; }, "newton_max_iterations",
     Status::bad_structure},
    {"negative mode frequency", [](StructureConfiguration& c) { c.reference_mode_frequency_hz = -1; },
     "reference_mode_frequency_hz", Status::bad_structure},
    {"NaN mode frequency", [](StructureConfiguration& c) { c.reference_mode_frequency_hz = std::nan(""); },
     "reference_mode_frequency_hz", Status::bad_structure},
    {"mode at half the tick rate", [](StructureConfiguration& c) { c.reference_mode_frequency_hz = 512; },
     "reference_mode_frequency_hz", Status::bad_structure},
};

TEST(Configuration, RefusesBadInputNamingTheFieldAndKeepsTheOldModel) {
  NumericalSubstructure model;
  ASSERT_EQ(model.configure(good()), Status::ok);
  const real x0[kMaxDofs] = {real(0.01), real(0.02)}, v0[kMaxDofs] = {};
  model.set_state(x0, v0);
  for (const BadCase& bad : kBadCases) {
    StructureConfiguration c = good();
    bad.spoil(c);
    StructureProblem problem;
    EXPECT_EQ(model.configure(c, problem), bad.status) << bad.name;
    EXPECT_EQ(std::string(problem.field), bad.field) << bad.name << ": " << problem.problem;
    EXPECT_GT(std::string(problem.problem).size(), 3u) << bad.name;
    // Nothing taken: the old model and its state are intact.
    EXPECT_EQ(model.dofs(), 2) << bad.name;
    EXPECT_EQ(model.configuration().time_step, 1.0 / 1024) << bad.name;
    EXPECT_EQ(model.displacement(1), real(0.02)) << bad.name;
  }
}

TEST(Configuration, ElementProblemsCarryTheElementIndex) {
  StructureConfiguration c = good();
  c.element_count = 2;
  c.elements[1] = c.elements[0];
  c.elements[1].break_deformation[0] = -1;
  NumericalSubstructure model;
  StructureProblem problem;
  EXPECT_EQ(model.configure(c, problem), Status::bad_structure);
  EXPECT_EQ(std::string(problem.field), "elements");
  EXPECT_EQ(problem.index, 1);
  EXPECT_NE(std::string(problem.problem).find("yield"), std::string::npos) << problem.problem;
}

TEST(Configuration, ZeroInitialisedNewFieldsKeepTheOneDofMeaning) {
  // A configuration filled as before this issue (no Rayleigh, no elements, default iterations)
  // is accepted and behaves as the plain linear model: one Newmark step of an undamped SDOF
  // from x0 equals the hand-computed average-acceleration step.
  StructureConfiguration c = sdof(2.0, 0.0, 50.0, 0.01, Integrator::newmark_average);
  NumericalSubstructure model;
  ASSERT_EQ(model.configure(c), Status::ok);
  const real x0[kMaxDofs] = {real(0.1)}, v0[kMaxDofs] = {};
  model.set_state(x0, v0);
  const real none[kMaxActuators] = {};
  real next[kMaxActuators];
  model.step(none, 0, 0, next);
  // (4m/dt^2 + k) dx = 4m/dt v0 + 2 m a0, a0 = -k x0 / m.
  const double dx = (2 * 2.0 * (-50.0 * 0.1 / 2.0)) / (4 * 2.0 / 1e-4 + 50.0);
  EXPECT_NEAR(next[0], 0.1 + dx, 1e-15);
}

}  // namespace
}  // namespace rths::test
