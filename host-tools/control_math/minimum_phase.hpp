#pragma once
#include <vector>
// The phase of the minimum-phase response with a given magnitude on the unit circle (the
// discrete form of Bode's gain-phase relation), by the real cepstrum: the log-magnitude on N
// equally spaced points (N a power of two, point k at angle 2 pi k / N, symmetric: point N - k
// the same as point k) is transformed to its cepstrum c; folding c onto n >= 0 (c(0), 2 c(n) for
// 0 < n < N/2, c(N/2)) and transforming back gives log H of the causal, stable, minimum-phase H,
// whose imaginary part is the phase. Among all causal stable responses with that magnitude, the
// minimum-phase one lags least at every frequency. Accurate where the log-magnitude is smooth
// on the grid's spacing (a jump puts a logarithmic singularity into the phase at the jump).
namespace rths::host {

// Phase (rad) at each of the N points. Throws std::invalid_argument unless N is a power of two
// of at least 8.
std::vector<double> minimum_phase(const std::vector<double>& log_magnitude);

}  // namespace rths::host
