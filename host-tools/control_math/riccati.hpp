#pragma once
#include <Eigen/Dense>
// The continuous algebraic Riccati equation  A' X + X A - X G X + Q = 0  (G = G' >= 0,
// Q = Q' >= 0), its stabilising solution (A - G X stable), by two independent routes:
//  - the eigenvector route: the n stable eigenvectors [U1; U2] of the Hamiltonian
//    H = [A  -G; -Q  -A'] span the graph of X, so X = U2 U1^-1;
//  - the matrix-sign route: Newton's iteration Z <- (c Z + (c Z)^-1)/2 with determinant
//    scaling c = |det Z|^(-1/2n) converges to sign(H); (sign(H) + I) annihilates [I; X], which
//    gives X by least squares (Roberts 1971, Byers 1987).
// The eigenvector route is followed by Newton (Kleinman) refinement steps. The design uses it
// and reports the residuals; the tests compare the two routes.
namespace rths::host {

struct RiccatiSolution {
  Eigen::MatrixXd x;
  double residual = 0;           // || A'X + XA - XGX + Q ||_F
  double relative_residual = 0;  // divided by ||A'X|| + ||XA|| + ||XGX|| + ||Q||
  double closed_loop_max_real = 0;  // max Re eig(A - G X): negative for the stabilising one
  int iterations = 0;              // sign: Newton iterations; eigenvectors: refinement steps kept
};

// Both throw std::runtime_error when no stabilising solution exists (eigenvalues of H on or
// near the imaginary axis: the system is not stabilisable/detectable).
RiccatiSolution solve_riccati_eigenvectors(const Eigen::MatrixXd& a, const Eigen::MatrixXd& g, const Eigen::MatrixXd& q);
RiccatiSolution solve_riccati_sign(const Eigen::MatrixXd& a, const Eigen::MatrixXd& g, const Eigen::MatrixXd& q);

// Residual and closed-loop check of any candidate X.
void evaluate_riccati(const Eigen::MatrixXd& a, const Eigen::MatrixXd& g, const Eigen::MatrixXd& q, RiccatiSolution& s);

}  // namespace rths::host
