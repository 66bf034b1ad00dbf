#pragma once
#include "host-tools/control_math/linear_system.hpp"
#include "host-tools/control_math/riccati.hpp"
// Glover-McFarlane normalised-coprime-factor robust stabilisation of a shaped plant
// Gs = (A, B, C, 0) (McFarlane and Glover 1990; the thesis's eqs. 7-10 with D = 0):
//   control Riccati  A'X + XA - X B B' X + C'C = 0
//   filter Riccati   A Z + Z A' - Z C'C Z + B B' = 0
//   gamma_min = sqrt(1 + lambda_max(X Z)),   epsilon_max = 1 / gamma_min.
// For gamma > gamma_min the central controller (positive-feedback convention u = K y) is
//   L = (1 - gamma^2) I + X Z,
//   K = [ A - B B' X + gamma^2 L'^-1 Z C' C  |  gamma^2 L'^-1 Z C' ]
//       [            B' X                    |         0          ]
// and ||[I; K](I - Gs K)^-1 [I Gs]||_inf <= gamma. This module returns it in the negative-
// feedback convention of the lab's loop (u = -K y, i.e. C(s) = W(s) K(s) acting on x_d - F x_m).
namespace rths::host {

struct NcfResult {
  RiccatiSolution control;   // X
  RiccatiSolution filter;    // Z
  double gamma_min = 0;
  double gamma = 0;
  StateSpace controller;     // negative-feedback convention, same order as Gs
};

// gamma = gamma_factor * gamma_min; gamma_factor must exceed 1. Throws if Gs has D != 0 or if
// a Riccati equation has no stabilising solution.
NcfResult ncf_synthesis(const StateSpace& shaped_plant, double gamma_factor);

// gamma_min from the same two Riccati equations solved by the matrix-sign route (for tests).
double ncf_gamma_min_sign_route(const StateSpace& shaped_plant);

}  // namespace rths::host
