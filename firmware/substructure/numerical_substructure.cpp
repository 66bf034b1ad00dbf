#include "firmware/substructure/numerical_substructure.hpp"

#include "firmware/core/value_checks.hpp"
#include "firmware/substructure/small_matrix.hpp"

namespace rths {
namespace {

inline constexpr int kDefaultNewtonIterations = 4;
inline constexpr double kDefaultNewtonTolerance = 1e-10;
inline constexpr int kMostNewtonIterations = 50;


Status fail(StructureProblem& problem, const char* field, int index, const char* text, Status status) {
  problem.field = field;
  problem.index = index;
  problem.problem = text;
  return status;
}

// Finite and symmetric (to round-off) in its leading n x n block.
Status check_matrix(int n, const SmallMatrix& a, const char* field, StructureProblem& problem) {
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      if (!is_finite(a[i][j])) return fail(problem, field, i, "entry is not finite", Status::not_finite);
      if (magnitude(a[i][j] - a[j][i]) > 1e-12 * (magnitude(a[i][j]) + magnitude(a[j][i])))
        return fail(problem, field, i, "matrix is not symmetric", Status::bad_structure);
    }
  }
  return Status::ok;
}

// Adds stiffness k between dof_i and dof_j (or the ground) to a matrix.
void add_spring(SmallMatrix& a, int dof_i, int dof_j, double k) {
  a[dof_i][dof_i] += k;
  if (dof_j == kGroundDof) return;
  a[dof_j][dof_j] += k;
  a[dof_i][dof_j] -= k;
  a[dof_j][dof_i] -= k;
}

void copy_to_real(int n, const SmallMatrix& from, real (&to)[kMaxDofs][kMaxDofs]) {
  for (int i = 0; i < kMaxDofs; ++i)
    for (int j = 0; j < kMaxDofs; ++j) to[i][j] = (i < n && j < n) ? real(from[i][j]) : real(0);
}

}  // namespace

Status NumericalSubstructure::configure(const StructureConfiguration& configuration) {
  StructureProblem ignored;
  return configure(configuration, ignored);
}

Status NumericalSubstructure::configure(const StructureConfiguration& c, StructureProblem& problem) {
  const int n = c.dofs;
  if (n < 1 || n > kMaxDofs) return fail(problem, "dofs", -1, "must be 1..kMaxDofs (10)", Status::bad_dimension);
  if (!is_finite(c.time_step) || !(c.time_step > 0))
    return fail(problem, "time_step", -1, "must be positive and finite", Status::bad_structure);
  // 0: not given. Above half the tick rate a mode cannot be seen in the samples at all.
  if (!is_finite(c.reference_mode_frequency_hz) || !(c.reference_mode_frequency_hz >= 0) ||
      !(c.reference_mode_frequency_hz * c.time_step < 0.5))
    return fail(problem, "reference_mode_frequency_hz", -1, "must be 0 (not given) or positive and below half the tick rate",
                Status::bad_structure);
  if (c.integrator != Integrator::chen_ricles && c.integrator != Integrator::newmark_average)
    return fail(problem, "integrator", -1, "unknown integrator", Status::bad_structure);
  Status status = check_matrix(n, c.mass, "mass", problem);
  if (status == Status::ok) status = check_matrix(n, c.damping, "damping", problem);
  if (status == Status::ok) status = check_matrix(n, c.stiffness, "stiffness", problem);
  if (status != Status::ok) return status;
  for (int i = 0; i < n; ++i) {
    if (!(c.mass[i][i] > 0)) return fail(problem, "mass", i, "diagonal entry must be positive", Status::bad_structure);
    if (!is_finite(c.earthquake_mass[i])) return fail(problem, "earthquake_mass", i, "not finite", Status::not_finite);
  }
  if (!is_finite(c.rayleigh_mass_coefficient) || !(c.rayleigh_mass_coefficient >= 0))
    return fail(problem, "rayleigh_mass_coefficient", -1, "must be finite and >= 0", Status::bad_structure);
  if (!is_finite(c.rayleigh_stiffness_coefficient) || !(c.rayleigh_stiffness_coefficient >= 0))
    return fail(problem, "rayleigh_stiffness_coefficient", -1, "must be finite and >= 0", Status::bad_structure);
  if (c.actuators < 1 || c.actuators > kMaxActuators)
    return fail(problem, "actuators", -1, "must be 1..kMaxActuators", Status::bad_dimension);
  for (int a = 0; a < c.actuators; ++a) {
    if (c.actuator_dof[a] < 0 || c.actuator_dof[a] >= n)
      return fail(problem, "actuator_dof", a, "not a DOF of the model", Status::bad_structure);
    for (int b = 0; b < a; ++b)
      if (c.actuator_dof[b] == c.actuator_dof[a])
        return fail(problem, "actuator_dof", a, "two actuators on one DOF", Status::bad_structure);
    if (!is_finite(c.physical_damping_estimate[a]) || !is_finite(c.physical_stiffness_estimate[a]))
      return fail(problem, "physical_stiffness_estimate", a, "not finite", Status::not_finite);
  }
  if (c.element_count < 0 || c.element_count > kMaxElements)
    return fail(problem, "element_count", -1, "must be 0..kMaxElements", Status::bad_dimension);
  if (c.newton_max_iterations < 0 || c.newton_max_iterations > kMostNewtonIterations)
    return fail(problem, "newton_max_iterations", -1, "must be 0 (default) .. 50", Status::bad_structure);
  if (!is_finite(c.newton_tolerance) || !(c.newton_tolerance >= 0))
    return fail(problem, "newton_tolerance", -1, "must be finite and >= 0 (0: default)", Status::bad_structure);

  // Elements: parameters, their initial stiffness, the P-Delta (geometric) stiffness.
  ElementParameters elements[kMaxElements];
  SmallMatrix element_stiffness{};
  SmallMatrix geometric_stiffness{};
  for (int e = 0; e < c.element_count; ++e) {
    const char* text = "";
    status = make_element_parameters(c.elements[e], n, elements[e], text);
    if (status != Status::ok) return fail(problem, "elements", e, text, status);
    if (elements[e].kind == ElementKind::p_delta) {
      add_spring(geometric_stiffness, elements[e].dof_i, elements[e].dof_j, double(elements[e].geometric_stiffness));
    } else {
      add_spring(element_stiffness, elements[e].dof_i, elements[e].dof_j, double(elements[e].initial_stiffness));
    }
  }

  // The matrices of the equation of motion and of the integrators, in double.
  const double dt = c.time_step;
  SmallMatrix damping{}, stiffness{}, physical_damping{}, physical_stiffness{};
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      damping[i][j] = c.damping[i][j] + c.rayleigh_mass_coefficient * c.mass[i][j] +
                      c.rayleigh_stiffness_coefficient * (c.stiffness[i][j] + element_stiffness[i][j]);
      stiffness[i][j] = c.stiffness[i][j] + geometric_stiffness[i][j];
    }
  }
  for (int a = 0; a < c.actuators; ++a) {
    physical_damping[c.actuator_dof[a]][c.actuator_dof[a]] = c.physical_damping_estimate[a];
    physical_stiffness[c.actuator_dof[a]][c.actuator_dof[a]] = c.physical_stiffness_estimate[a];
  }
  SmallMatrix inverse_mass{};
  if (!invert_small_matrix(n, c.mass, inverse_mass))
    return fail(problem, "mass", -1, "matrix is singular", Status::bad_structure);

  SmallMatrix effective{}, effective_inverse{}, newmark_stiffness{};
  SmallMatrix velocity_gain{}, displacement_gain{};
  if (c.integrator == Integrator::chen_ricles) {
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j)
        effective[i][j] = 4.0 * c.mass[i][j] + 2.0 * dt * (damping[i][j] + physical_damping[i][j]) +
                          dt * dt * (stiffness[i][j] + physical_stiffness[i][j] + element_stiffness[i][j]);
    if (!invert_small_matrix(n, effective, effective_inverse))
      return fail(problem, "stiffness", -1, "4M + 2 dt C + dt^2 K is singular", Status::bad_structure);
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < n; ++j) {
        double alpha = 0;  // (4M + 2 dt C + dt^2 K)^-1 4M
        for (int m = 0; m < n; ++m) alpha += effective_inverse[i][m] * 4.0 * c.mass[m][j];
        velocity_gain[i][j] = dt * alpha;
        displacement_gain[i][j] = dt * dt * alpha;
      }
    }
  } else {
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < n; ++j) {
        newmark_stiffness[i][j] = 4.0 / (dt * dt) * c.mass[i][j] +
                                  2.0 / dt * (damping[i][j] + physical_damping[i][j]) + stiffness[i][j] +
                                  physical_stiffness[i][j];
        effective[i][j] = newmark_stiffness[i][j] + element_stiffness[i][j];
      }
    }
    if (!invert_small_matrix(n, effective, effective_inverse))
      return fail(problem, "stiffness", -1, "the Newmark effective stiffness is singular", Status::bad_structure);
  }

  // Everything checked: take it.
  configuration_ = c;
  dofs_ = n;
  time_step_ = real(dt);
  copy_to_real(n, c.mass, mass_);
  copy_to_real(n, inverse_mass, inverse_mass_);
  copy_to_real(n, damping, damping_);
  copy_to_real(n, stiffness, stiffness_);
  copy_to_real(n, velocity_gain, velocity_gain_);
  copy_to_real(n, displacement_gain, displacement_gain_);
  copy_to_real(n, newmark_stiffness, newmark_stiffness_);
  copy_to_real(n, effective_inverse, newmark_inverse_);
  for (int i = 0; i < kMaxDofs; ++i) {
    earthquake_mass_[i] = i < n ? real(c.earthquake_mass[i]) : real(0);
    physical_damping_[i] = i < n ? real(physical_damping[i][i]) : real(0);
  }
  newton_max_iterations_ = c.newton_max_iterations > 0 ? c.newton_max_iterations : kDefaultNewtonIterations;
  newton_tolerance_ = real(c.newton_tolerance > 0 ? c.newton_tolerance : kDefaultNewtonTolerance);
  nonlinear_count_ = 0;
  for (int e = 0; e < kMaxElements; ++e) {
    element_[e] = e < c.element_count ? elements[e] : ElementParameters{};
    if (e < c.element_count && element_[e].kind != ElementKind::p_delta) nonlinear_element_[nonlinear_count_++] = e;
  }
  reset();
  return Status::ok;
}

void NumericalSubstructure::reset() {
  for (int i = 0; i < kMaxDofs; ++i) displacement_[i] = velocity_[i] = acceleration_[i] = real(0);
  for (int e = 0; e < kMaxElements; ++e) element_state_[e] = element_trial_[e] = ElementState{};
  converged_ = true;
  last_iterations_ = 0;
  not_converged_steps_ = 0;
}

void NumericalSubstructure::set_state(const real displacement[kMaxDofs], const real velocity[kMaxDofs]) {
  reset();
  real increment[kMaxDofs]{};
  real unused[kMaxDofs]{};
  for (int i = 0; i < dofs_; ++i) {
    increment[i] = displacement[i];
    velocity_[i] = velocity[i];
  }
  trial_element_forces(increment, unused);  // from the virgin state at x = 0
  commit_elements();
  for (int i = 0; i < dofs_; ++i) displacement_[i] = displacement[i];
  if (configuration_.integrator != Integrator::chen_ricles) return;
  // Chen-Ricles' velocity variable stands for the velocity half a step earlier (see the header):
  // start it at v(0) - dt/2 a(0), a(0) from equilibrium with no ground or measured force.
  real unbalanced[kMaxDofs]{};
  for (int i = 0; i < dofs_; ++i) {
    real force = 0;
    for (int j = 0; j < dofs_; ++j) force += stiffness_[i][j] * displacement_[j] + damping_[i][j] * velocity_[j];
    unbalanced[i] = -force;
  }
  subtract_committed_element_forces(unbalanced);
  for (int i = 0; i < dofs_; ++i) {
    real a = 0;
    for (int j = 0; j < dofs_; ++j) a += inverse_mass_[i][j] * unbalanced[j];
    velocity_[i] -= real(0.5) * time_step_ * a;
  }
}

real NumericalSubstructure::element_force(int element) const {
  if (element_[element].kind == ElementKind::p_delta)
    return element_[element].geometric_stiffness * element_deformation(element);
  return element_state_[element].force;
}

real NumericalSubstructure::element_deformation(int element) const {
  if (element_[element].kind == ElementKind::p_delta) return rths::element_deformation(element_[element], displacement_);
  return element_state_[element].deformation;
}

real NumericalSubstructure::element_stored_energy(int element) const {
  if (element_[element].kind == ElementKind::p_delta) {
    ElementState state;
    state.deformation = element_deformation(element);
    return rths::element_stored_energy(element_[element], state);
  }
  return rths::element_stored_energy(element_[element], element_state_[element]);
}

void NumericalSubstructure::trial_element_forces(const real increment[kMaxDofs], real force[kMaxDofs]) {
  real trial_displacement[kMaxDofs];
  for (int i = 0; i < dofs_; ++i) trial_displacement[i] = displacement_[i] + increment[i];
  for (int n = 0; n < nonlinear_count_; ++n) {
    const int e = nonlinear_element_[n];
    const ElementParameters& element = element_[e];
    const real f = element_trial(element, element_state_[e], rths::element_deformation(element, trial_displacement),
                                 element_trial_[e]);
    force[element.dof_i] += f;
    if (element.dof_j != kGroundDof) force[element.dof_j] -= f;
  }
}

void NumericalSubstructure::subtract_committed_element_forces(real force[kMaxDofs]) const {
  for (int n = 0; n < nonlinear_count_; ++n) {
    const ElementParameters& element = element_[nonlinear_element_[n]];
    const real f = element_state_[nonlinear_element_[n]].force;
    force[element.dof_i] -= f;
    if (element.dof_j != kGroundDof) force[element.dof_j] += f;
  }
}

void NumericalSubstructure::commit_elements() {
  for (int n = 0; n < nonlinear_count_; ++n) element_state_[nonlinear_element_[n]] = element_trial_[nonlinear_element_[n]];
}

void NumericalSubstructure::step(const real measured_force[kMaxActuators], real ground_acceleration,
                                 real next_displacement[kMaxActuators]) {
  step(measured_force, ground_acceleration, ground_acceleration, next_displacement);
}

void NumericalSubstructure::step(const real measured_force[kMaxActuators], real ground_acceleration,
                                 real next_ground_acceleration, real next_displacement[kMaxActuators]) {
  const int n = dofs_;
  // Equilibrium at step k with the force measured at x(k): the unbalanced force M a(k).
  real measured[kMaxDofs]{};
  for (int a = 0; a < configuration_.actuators; ++a) measured[configuration_.actuator_dof[a]] = measured_force[a];
  real stiffness_force[kMaxDofs], damping_force[kMaxDofs], unbalanced[kMaxDofs];
  for (int i = 0; i < n; ++i) {
    real k_x = 0, c_v = 0;
    for (int j = 0; j < n; ++j) {
      k_x += stiffness_[i][j] * displacement_[j];
      c_v += damping_[i][j] * velocity_[j];
    }
    stiffness_force[i] = k_x;
    damping_force[i] = c_v;
    unbalanced[i] = -earthquake_mass_[i] * ground_acceleration - k_x - c_v - measured[i];
  }
  subtract_committed_element_forces(unbalanced);  // R(x(k))
  for (int i = 0; i < n; ++i) {
    real a = 0;
    for (int j = 0; j < n; ++j) a += inverse_mass_[i][j] * unbalanced[j];
    acceleration_[i] = a;
  }

  if (configuration_.integrator == Integrator::chen_ricles) {
    step_chen_ricles();
  } else {
    step_newmark(unbalanced, stiffness_force, damping_force, measured, next_ground_acceleration);
  }
  for (int a = 0; a < configuration_.actuators; ++a) next_displacement[a] = displacement_[configuration_.actuator_dof[a]];
}

void NumericalSubstructure::step_chen_ricles() {
  // x(k+1) = x(k) + dt v(k) + dt^2 alpha a(k),  v(k+1) = v(k) + dt alpha a(k): explicit.
  const int n = dofs_;
  real increment[kMaxDofs]{};
  for (int i = 0; i < n; ++i) {
    real dx = time_step_ * velocity_[i], dv = 0;
    for (int j = 0; j < n; ++j) {
      dx += displacement_gain_[i][j] * acceleration_[j];
      dv += velocity_gain_[i][j] * acceleration_[j];
    }
    increment[i] = dx;
    velocity_[i] += dv;
  }
  if (nonlinear_count_ > 0) {  // element forces at x(k+1), for a(k+1) in the next tick
    real unused[kMaxDofs]{};
    trial_element_forces(increment, unused);
    commit_elements();
  }
  for (int i = 0; i < n; ++i) displacement_[i] += increment[i];
  converged_ = true;
  last_iterations_ = 1;
}

void NumericalSubstructure::step_newmark(const real unbalanced[kMaxDofs], const real stiffness_force[kMaxDofs],
                                         const real damping_force[kMaxDofs], const real measured[kMaxDofs],
                                         real next_ground_acceleration) {
  // Solve g(dx) = b - S dx - R(x(k) + dx) = 0 for dx = x(k+1) - x(k), with
  //   b = p(k+1) - f_m(k) + 2 Ce v(k) + 4/dt M v(k) + M a(k) + C v(k) - K x(k)
  // (equilibrium at k+1 with a(k+1) = 4/dt^2 dx - 4/dt v(k) - a(k), v(k+1) = 2/dt dx - v(k) and
  // the predicted force f_m(k) + Ke dx + Ce (v(k+1) - v(k)); M a(k) is the unbalanced force).
  const int n = dofs_;
  const real two_over_dt = real(2) / time_step_;
  const real four_over_dt = real(4) / time_step_;
  real b[kMaxDofs];
  for (int i = 0; i < n; ++i) {
    real m_v = 0;
    for (int j = 0; j < n; ++j) m_v += mass_[i][j] * velocity_[j];
    b[i] = -earthquake_mass_[i] * next_ground_acceleration - measured[i] +
           real(2) * physical_damping_[i] * velocity_[i] + four_over_dt * m_v + unbalanced[i] + damping_force[i] -
           stiffness_force[i];
  }
  real increment[kMaxDofs]{};
  if (nonlinear_count_ == 0) {  // linear: one solve with the factored effective matrix
    for (int i = 0; i < n; ++i) {
      real dx = 0;
      for (int j = 0; j < n; ++j) dx += newmark_inverse_[i][j] * b[j];
      increment[i] = dx;
    }
    converged_ = true;
    last_iterations_ = 1;
  } else {  // modified Newton with the initial effective stiffness, bounded
    converged_ = false;
    last_iterations_ = 0;
    for (int iteration = 0; iteration < newton_max_iterations_; ++iteration) {
      real residual[kMaxDofs];
      real element_force[kMaxDofs]{};
      trial_element_forces(increment, element_force);
      for (int i = 0; i < n; ++i) {
        real s_dx = 0;
        for (int j = 0; j < n; ++j) s_dx += newmark_stiffness_[i][j] * increment[j];
        residual[i] = b[i] - s_dx - element_force[i];
      }
      real largest = 0;
      real correction[kMaxDofs];
      for (int i = 0; i < n; ++i) {
        real d = 0;
        for (int j = 0; j < n; ++j) d += newmark_inverse_[i][j] * residual[j];
        correction[i] = d;
        const real size = d < real(0) ? -d : d;
        if (size > largest) largest = size;
      }
      for (int i = 0; i < n; ++i) increment[i] += correction[i];
      ++last_iterations_;
      if (largest <= newton_tolerance_) {
        converged_ = true;
        break;
      }
    }
    if (!converged_) ++not_converged_steps_;
    real unused[kMaxDofs]{};
    trial_element_forces(increment, unused);  // the state at the accepted x(k+1)
    commit_elements();
  }
  for (int i = 0; i < n; ++i) {
    velocity_[i] = two_over_dt * increment[i] - velocity_[i];
    displacement_[i] += increment[i];
  }
}

}  // namespace rths
