#pragma once
#include <complex>
#include <vector>
// Real polynomials, coefficients highest power first (as in the lab's JSON files and MATLAB):
// {1, 577, 2.68e5} is s^2 + 577 s + 2.68e5.
namespace rths::host {

using Polynomial = std::vector<double>;

int degree(const Polynomial& p);  // leading zeros are ignored; the zero polynomial has degree 0
Polynomial trim_leading_zeros(const Polynomial& p);
Polynomial multiply(const Polynomial& a, const Polynomial& b);
Polynomial add(const Polynomial& a, const Polynomial& b);
Polynomial scale(const Polynomial& p, double factor);
std::complex<double> evaluate(const Polynomial& p, std::complex<double> x);
// Roots from the eigenvalues of the companion matrix (balanced by Eigen's solver).
std::vector<std::complex<double>> roots(const Polynomial& p);
// The monic polynomial with the given roots (complex roots must come in conjugate pairs).
Polynomial from_roots(const std::vector<std::complex<double>>& roots);
// (s/w + 1)^n: n first-order roll-off factors at w rad/s, unity DC gain.
Polynomial roll_off(double corner_rad_per_s, int count);

}  // namespace rths::host
