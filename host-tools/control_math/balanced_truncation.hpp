#pragma once
#include <vector>

#include "host-tools/control_math/linear_system.hpp"
// Balanced truncation of a stable continuous system (square-root method): the Gramians
// A P + P A' + B B' = 0 and A'Q + Q A + C'C = 0 are solved by a Kronecker-product linear
// system (fine for the few dozen states here), their Hankel singular values sigma_i ordered,
// and the states beyond `order` dropped. The H-infinity error of the reduced model is at most
// 2 * (sum of the discarded sigma_i) (Enns 1984, Glover 1984).
namespace rths::host {

struct ReducedModel {
  StateSpace system;
  std::vector<double> hankel_singular_values;
  double error_bound = 0;
};

// Throws std::invalid_argument if the system is unstable or order is out of range.
ReducedModel balanced_truncation(const StateSpace& system, int order);

Eigen::MatrixXd solve_lyapunov(const Eigen::MatrixXd& a, const Eigen::MatrixXd& q);  // A X + X A' + Q = 0

}  // namespace rths::host
