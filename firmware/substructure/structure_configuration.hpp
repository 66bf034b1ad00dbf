#pragma once
#include <cstdint>
// The numerical substructure as the host configures it: matrices of the numerical part, how the
// ground motion loads it, which DOFs the actuators drive, the nonlinear elements and the
// integrator. Fixed storage, sized by compile-time maxima; the used sizes are `dofs`,
// `actuators` and `element_count`.
//
// Every field is zero in a value-initialised configuration (`StructureConfiguration c{};`), and
// zero always means "absent" (no Rayleigh damping, no elements, default iteration settings), so
// code written before a field existed keeps its meaning.
namespace rths {

inline constexpr int kMaxDofs = 10;
#ifndef RTHS_MAX_ACTUATORS
#define RTHS_MAX_ACTUATORS 1
#endif
inline constexpr int kMaxActuators = RTHS_MAX_ACTUATORS;
inline constexpr int kMaxElements = 2 * kMaxDofs;  // a spring and a P-Delta element per story

enum class Integrator : std::uint8_t {
  chen_ricles = 0,      // explicit, unconditionally stable for linear systems (Chen and Ricles 2008)
  newmark_average = 1,  // Newmark constant average acceleration (beta = 1/4, gamma = 1/2)
};

// The kinds of element the numerical part can hold. Each is a record in a fixed array and the
// substructure dispatches on the kind with a switch (no virtual calls in the tick). A new kind
// (e.g. a 2D frame element with six DOFs, a later issue) adds a tag here, its parameters to
// ElementConfiguration, its state to ElementState and one case to each switch in
// firmware/substructure/hysteretic_element.cpp.
enum class ElementKind : std::uint8_t {
  none = 0,
  // A one-dimensional hysteretic spring between dof_i and dof_j (or the ground): a story-shear
  // spring on translational DOFs, a rotational spring on rotational DOFs (same law, moment and
  // rotation in place of force and drift). Its deformation is x[dof_i] - x[dof_j].
  bilinear_spring,   // kinematic hardening: stiffness[0] elastic, stiffness[1] post-yield,
                     // break_deformation[0] yield deformation
  trilinear_spring,  // kinematic hardening (Masing): stiffness[0..2] for the three branches,
                     // break_deformation[0] < break_deformation[1] the two corners
  bouc_wen_spring,   // stiffness[0] elastic k, post_yield_ratio alpha, break_deformation[0] uy,
                     // bouc_wen_a, bouc_wen_beta, bouc_wen_gamma, bouc_wen_exponent (integer n)
  // Geometric (P-Delta) stiffness of a story: gravity_load P on a story of height `height`
  // between dof_i and dof_j adds the linear stiffness -P/h on the drift (assembled into the
  // linear stiffness at configuration; it costs nothing in the tick).
  p_delta,
};

inline constexpr int kGroundDof = -1;  // dof_j of an element attached to the ground

struct ElementConfiguration {
  ElementKind kind;
  int dof_i;
  int dof_j;  // kGroundDof for a spring to the ground (first story)
  double stiffness[3];
  double break_deformation[2];
  double post_yield_ratio;  // Bouc-Wen alpha
  double bouc_wen_a;
  double bouc_wen_beta;
  double bouc_wen_gamma;
  int bouc_wen_exponent;  // 1..4: an integer so |z|^n is a product, not pow()
  double gravity_load;    // P-Delta: axial load of the story (positive in compression)
  double height;          // P-Delta: story height
};

struct StructureConfiguration {
  int dofs;
  double time_step;  // s; equals the tick period
  Integrator integrator;

  // Numerical part only: the physical part's forces arrive through the measured force. The
  // stiffness holds the linear part; nonlinear elements add their forces on top of it.
  double mass[kMaxDofs][kMaxDofs];
  double damping[kMaxDofs][kMaxDofs];
  double stiffness[kMaxDofs][kMaxDofs];

  // Rayleigh damping added to `damping`: C = damping + a0 M + a1 K0, where K0 is the numerical
  // part's initial elastic stiffness (the stiffness matrix plus the elements' initial
  // stiffness, without P-Delta and without the physical part). a0 = 0 gives stiffness-
  // proportional, a1 = 0 mass-proportional damping; firmware/substructure/rayleigh_damping.hpp
  // computes them from modal damping ratios.
  double rayleigh_mass_coefficient;       // a0, 1/s
  double rayleigh_stiffness_coefficient;  // a1, s

  // Effective earthquake force p = -earthquake_mass * ground_acceleration on each DOF: the
  // influence vector times the mass. For a partitioned test this is the reference structure's
  // mass times the influence vector, which includes the physical specimen's mass (the specimen
  // on the rig is not shaken itself).
  double earthquake_mass[kMaxDofs];

  // Estimates of the physical part's damping and stiffness on the actuated DOFs. Chen-Ricles uses
  // them in its integration parameters (so that the partitioned system, not just the numerical
  // part, is integrated with the algorithm's unconditional stability); Newmark uses them to
  // predict the force the specimen will show at the next step (see numerical_substructure.hpp).
  double physical_damping_estimate[kMaxActuators];
  double physical_stiffness_estimate[kMaxActuators];

  int actuators;
  int actuator_dof[kMaxActuators];  // DOF index driven and measured by each actuator

  // Nonlinear (and geometric) elements of the numerical part.
  int element_count;
  ElementConfiguration elements[kMaxElements];

  // Newmark with nonlinear elements: at most this many modified-Newton iterations per tick
  // (0: the default, 4), converged when the largest displacement correction is at most
  // newton_tolerance (0: the default, 1e-10 in the model's length unit).
  int newton_max_iterations;
  double newton_tolerance;

  // The reference structure's first natural frequency (numerical part plus the physical part's
  // estimates), Hz; 0: not given. The adaptive tracking stage fits the actuator loop at this
  // frequency, where the RTHS loop is most sensitive to a tracking error
  // (firmware/signal/adaptive_tracking.hpp).
  double reference_mode_frequency_hz;
};

}  // namespace rths
