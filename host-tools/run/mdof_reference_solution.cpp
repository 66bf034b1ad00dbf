#include "host-tools/run/mdof_reference_solution.hpp"

#include <unsupported/Eigen/MatrixFunctions>

#include "firmware/substructure/hysteretic_element.hpp"

namespace rths::host {
namespace {

double ground_at(const std::vector<double>& ground, std::size_t i) { return i < ground.size() ? ground[i] : 0.0; }

// Linear: exact for the first-order-hold record, as the 1-DOF reference. State [x, v, g, g'].
std::vector<double> linear_reference(const MdofPartition& p, const std::vector<double>& ground, double period,
                                     std::size_t ticks, int dof) {
  const int n = p.dofs, size = 2 * n + 2;
  const Eigen::MatrixXd mass_inverse = p.mass.inverse();
  Eigen::MatrixXd generator = Eigen::MatrixXd::Zero(size, size);
  generator.block(0, n, n, n) = Eigen::MatrixXd::Identity(n, n);
  generator.block(n, 0, n, n) = -mass_inverse * p.stiffness;
  generator.block(n, n, n, n) = -mass_inverse * p.damping;
  generator.block(n, 2 * n, n, 1) = -p.influence;  // M^-1 (-M i g)
  generator(2 * n, 2 * n + 1) = 1.0;
  const Eigen::MatrixXd transition = (generator * period).exp();
  std::vector<double> displacement(ticks, 0.0);
  Eigen::VectorXd state = Eigen::VectorXd::Zero(size);
  for (std::size_t i = 0; i + 1 < ticks; ++i) {
    state(2 * n) = ground_at(ground, i);
    state(2 * n + 1) = (ground_at(ground, i + 1) - ground_at(ground, i)) / period;
    state = transition * state;
    displacement[i + 1] = state(dof);
  }
  return displacement;
}

// With hysteretic springs: classical Runge-Kutta, kSubsteps per tick, on
//   M a + C v + K_lin x + R(x) = -M i g(t),
// the springs' forces evaluated at each stage's deformation from their committed state and
// committed once per sub-step. The element laws are the library's; the integration is not the
// firmware's (no Chen-Ricles, no Newmark, no partitioning).
std::vector<double> nonlinear_reference(const MdofPartition& p, const std::vector<double>& ground, double period,
                                        std::size_t ticks, int dof) {
  constexpr int kSubsteps = 16;
  const int n = p.dofs;
  const Eigen::MatrixXd mass_inverse = p.mass.inverse();
  std::vector<ElementParameters> springs;
  for (int e = 0; e < p.structure.element_count; ++e) {
    if (p.structure.elements[e].kind == ElementKind::p_delta) continue;  // linear: in linear_stiffness
    ElementParameters parameters;
    const char* problem = "";
    make_element_parameters(p.structure.elements[e], n, parameters, problem);
    springs.push_back(parameters);
  }
  std::vector<ElementState> committed(springs.size()), trial(springs.size());
  const auto acceleration = [&](const Eigen::VectorXd& x, const Eigen::VectorXd& v, double g) {
    Eigen::VectorXd force = p.damping * v + p.linear_stiffness * x + p.mass * p.influence * g;
    real displacement[kMaxDofs] = {};
    for (int i = 0; i < n; ++i) displacement[i] = real(x(i));
    for (std::size_t e = 0; e < springs.size(); ++e) {
      const double f = double(element_trial(springs[e], committed[e], element_deformation(springs[e], displacement), trial[e]));
      force(springs[e].dof_i) += f;
      if (springs[e].dof_j != kGroundDof) force(springs[e].dof_j) -= f;
    }
    return Eigen::VectorXd(-mass_inverse * force);
  };
  std::vector<double> displacement(ticks, 0.0);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(n), v = Eigen::VectorXd::Zero(n);
  const double h = period / kSubsteps;
  for (std::size_t i = 0; i + 1 < ticks; ++i) {
    const double g0 = ground_at(ground, i), slope = (ground_at(ground, i + 1) - g0) / period;
    for (int s = 0; s < kSubsteps; ++s) {
      const double t = s * h;
      const Eigen::VectorXd a1 = acceleration(x, v, g0 + slope * t);
      const Eigen::VectorXd x2 = x + 0.5 * h * v, v2 = v + 0.5 * h * a1;
      const Eigen::VectorXd a2 = acceleration(x2, v2, g0 + slope * (t + 0.5 * h));
      const Eigen::VectorXd x3 = x + 0.5 * h * v2, v3 = v + 0.5 * h * a2;
      const Eigen::VectorXd a3 = acceleration(x3, v3, g0 + slope * (t + 0.5 * h));
      const Eigen::VectorXd x4 = x + h * v3, v4 = v + h * a3;
      const Eigen::VectorXd a4 = acceleration(x4, v4, g0 + slope * (t + h));
      x += h / 6 * (v + 2 * v2 + 2 * v3 + v4);
      v += h / 6 * (a1 + 2 * a2 + 2 * a3 + a4);
      real at[kMaxDofs] = {};
      for (int d = 0; d < n; ++d) at[d] = real(x(d));
      for (std::size_t e = 0; e < springs.size(); ++e) {
        element_trial(springs[e], committed[e], element_deformation(springs[e], at), trial[e]);
        committed[e] = trial[e];
      }
    }
    displacement[i + 1] = x(dof);
  }
  return displacement;
}

}  // namespace

std::vector<double> reference_displacement(const MdofPartition& partition, const std::vector<double>& ground_acceleration,
                                           double period, std::size_t ticks) {
  return reference_displacement(partition, ground_acceleration, period, ticks, partition.actuated_dof);
}

std::vector<double> reference_displacement(const MdofPartition& partition, const std::vector<double>& ground_acceleration,
                                           double period, std::size_t ticks, int dof) {
  return partition.nonlinear() ? nonlinear_reference(partition, ground_acceleration, period, ticks, dof)
                               : linear_reference(partition, ground_acceleration, period, ticks, dof);
}

}  // namespace rths::host
