#include "firmware/substructure/hysteretic_element.hpp"

#include "firmware/core/value_checks.hpp"

namespace rths {
namespace {

// An elastic-perfectly-plastic component: elastic trial from the committed force, then the
// yield surface |f| <= capacity. Exact for any increment.
real plastic_component(real committed_force, real stiffness, real capacity, real increment) {
  const real force = committed_force + stiffness * increment;
  if (force > capacity) return capacity;
  if (force < -capacity) return -capacity;
  return force;
}

// |z|^n for a small integer n, by multiplication.
real integer_power(real magnitude, int exponent) {
  real result = magnitude;
  for (int i = 1; i < exponent; ++i) result = result * magnitude;
  return result;
}

// dz/du of Bouc-Wen for an increment of sign `direction` (+1 or -1).
real bouc_wen_slope(const ElementParameters& element, real z, real direction) {
  const real magnitude = z < real(0) ? -z : z;
  const real sign_z = z < real(0) ? real(-1) : real(1);
  const real power = integer_power(magnitude, element.bouc_wen_exponent);
  return (element.bouc_wen_a - power * (element.bouc_wen_beta * direction * sign_z + element.bouc_wen_gamma)) *
         element.inverse_yield_deformation;
}

// z after the deformation changes by `increment` from `z`: fixed-count classical Runge-Kutta.
real bouc_wen_advance(const ElementParameters& element, real z, real increment) {
  if (increment == real(0)) return z;
  const real direction = increment < real(0) ? real(-1) : real(1);
  const real h = increment / real(kBoucWenSubsteps);
  for (int s = 0; s < kBoucWenSubsteps; ++s) {
    const real k1 = bouc_wen_slope(element, z, direction);
    const real k2 = bouc_wen_slope(element, z + real(0.5) * h * k1, direction);
    const real k3 = bouc_wen_slope(element, z + real(0.5) * h * k2, direction);
    const real k4 = bouc_wen_slope(element, z + h * k3, direction);
    z = z + h * (k1 + real(2) * k2 + real(2) * k3 + k4) / real(6);
  }
  return z;
}

}  // namespace

Status make_element_parameters(const ElementConfiguration& c, int dofs, ElementParameters& parameters,
                               const char*& problem) {
  if (c.dof_i < 0 || c.dof_i >= dofs) {
    problem = "dof_i is not a DOF of the model";
    return Status::bad_structure;
  }
  if (c.dof_j != kGroundDof && (c.dof_j < 0 || c.dof_j >= dofs || c.dof_j == c.dof_i)) {
    problem = "dof_j must be another DOF of the model or kGroundDof (-1)";
    return Status::bad_structure;
  }
  const double numbers[] = {c.stiffness[0], c.stiffness[1], c.stiffness[2], c.break_deformation[0],
                            c.break_deformation[1], c.post_yield_ratio, c.bouc_wen_a, c.bouc_wen_beta,
                            c.bouc_wen_gamma, c.gravity_load, c.height};
  for (double value : numbers) {
    if (!is_finite(value)) {
      problem = "a parameter is not finite";
      return Status::not_finite;
    }
  }
  ElementParameters p;
  p.kind = c.kind;
  p.dof_i = c.dof_i;
  p.dof_j = c.dof_j;
  switch (c.kind) {
    case ElementKind::bilinear_spring: {
      const double elastic = c.stiffness[0], post_yield = c.stiffness[1], yield = c.break_deformation[0];
      if (!(elastic > 0) || !(post_yield >= 0) || !(post_yield < elastic)) {
        problem = "bilinear spring needs stiffness[0] > stiffness[1] >= 0";
        return Status::bad_structure;
      }
      if (!(yield > 0)) {
        problem = "bilinear spring needs a positive yield deformation (break_deformation[0])";
        return Status::bad_structure;
      }
      p.linear_stiffness = real(post_yield);
      p.plastic_components = 1;
      p.plastic_stiffness[0] = real(elastic - post_yield);
      p.plastic_capacity[0] = real((elastic - post_yield) * yield);
      p.initial_stiffness = real(elastic);
      break;
    }
    case ElementKind::trilinear_spring: {
      const double k0 = c.stiffness[0], k1 = c.stiffness[1], k2 = c.stiffness[2];
      const double d1 = c.break_deformation[0], d2 = c.break_deformation[1];
      if (!(k0 > k1) || !(k1 > k2) || !(k2 >= 0)) {
        problem = "trilinear spring needs stiffness[0] > stiffness[1] > stiffness[2] >= 0";
        return Status::bad_structure;
      }
      if (!(d1 > 0) || !(d2 > d1)) {
        problem = "trilinear spring needs 0 < break_deformation[0] < break_deformation[1]";
        return Status::bad_structure;
      }
      p.linear_stiffness = real(k2);
      p.plastic_components = 2;
      p.plastic_stiffness[0] = real(k0 - k1);
      p.plastic_capacity[0] = real((k0 - k1) * d1);
      p.plastic_stiffness[1] = real(k1 - k2);
      p.plastic_capacity[1] = real((k1 - k2) * d2);
      p.initial_stiffness = real(k0);
      break;
    }
    case ElementKind::bouc_wen_spring: {
      const double k = c.stiffness[0], alpha = c.post_yield_ratio, uy = c.break_deformation[0];
      if (!(k > 0) || !(alpha >= 0) || !(alpha < 1) || !(uy > 0)) {
        problem = "Bouc-Wen spring needs stiffness[0] > 0, 0 <= post_yield_ratio < 1, break_deformation[0] > 0";
        return Status::bad_structure;
      }
      if (!(c.bouc_wen_a > 0) || !(c.bouc_wen_beta + c.bouc_wen_gamma > 0) ||
          !(c.bouc_wen_beta >= 0) ||
          c.bouc_wen_exponent < 1 || c.bouc_wen_exponent > 4) {
        problem = "Bouc-Wen spring needs bouc_wen_a > 0, beta + gamma > 0, beta >= 0 and an exponent 1..4";
        return Status::bad_structure;
      }
      p.elastic_stiffness = real(alpha * k);
      p.hysteretic_scale = real((1 - alpha) * k * uy);
      p.inverse_yield_deformation = real(1.0 / uy);
      p.bouc_wen_a = real(c.bouc_wen_a);
      p.bouc_wen_beta = real(c.bouc_wen_beta);
      p.bouc_wen_gamma = real(c.bouc_wen_gamma);
      p.bouc_wen_exponent = c.bouc_wen_exponent;
      p.initial_stiffness = real(alpha * k + (1 - alpha) * k * c.bouc_wen_a);
      break;
    }
    case ElementKind::p_delta: {
      if (!(c.height > 0)) {
        problem = "P-Delta element needs a positive story height";
        return Status::bad_structure;
      }
      p.geometric_stiffness = real(-c.gravity_load / c.height);
      p.initial_stiffness = p.geometric_stiffness;
      break;
    }
    default:
      problem = "unknown element kind";
      return Status::bad_structure;
  }
  parameters = p;
  return Status::ok;
}

real element_trial(const ElementParameters& element, const ElementState& committed, real deformation,
                   ElementState& trial) {
  const real increment = deformation - committed.deformation;
  trial.deformation = deformation;
  switch (element.kind) {
    case ElementKind::bilinear_spring:
    case ElementKind::trilinear_spring: {
      real force = element.linear_stiffness * deformation;
      for (int c = 0; c < element.plastic_components; ++c) {
        trial.internal[c] = plastic_component(committed.internal[c], element.plastic_stiffness[c],
                                              element.plastic_capacity[c], increment);
        force = force + trial.internal[c];
      }
      trial.force = force;
      break;
    }
    case ElementKind::bouc_wen_spring: {
      trial.internal[0] = bouc_wen_advance(element, committed.internal[0], increment);
      trial.force = element.elastic_stiffness * deformation + element.hysteretic_scale * trial.internal[0];
      break;
    }
    case ElementKind::p_delta:
      trial.force = element.geometric_stiffness * deformation;
      break;
    default:
      trial.force = 0;
      break;
  }
  return trial.force;
}

real element_stored_energy(const ElementParameters& element, const ElementState& state) {
  const real u = state.deformation;
  switch (element.kind) {
    case ElementKind::bilinear_spring:
    case ElementKind::trilinear_spring: {
      real energy = real(0.5) * element.linear_stiffness * u * u;
      for (int c = 0; c < element.plastic_components; ++c)
        energy = energy + real(0.5) * state.internal[c] * state.internal[c] / element.plastic_stiffness[c];
      return energy;
    }
    case ElementKind::bouc_wen_spring: {
      const real z = state.internal[0];
      // (1 - alpha) k uy^2 z^2 / (2 A) = hysteretic_scale * uy * z^2 / (2 A)
      return real(0.5) * element.elastic_stiffness * u * u +
             real(0.5) * element.hysteretic_scale * z * z / (element.inverse_yield_deformation * element.bouc_wen_a);
    }
    case ElementKind::p_delta:
      return real(0.5) * element.geometric_stiffness * u * u;
    default:
      return 0;
  }
}

}  // namespace rths
