#pragma once
#include <cstdint>

#include "firmware/coefficients/coefficient_image.hpp"
#include "host-tools/control_math/polynomial.hpp"
// Model-based feed-forward compensation in the manner of Carrion and Spencer (2007): the
// actuator (inner loop included) is modelled by an all-pole transfer function
//     G_m(s) = b0 / (a_n s^n + ... + a_1 s + a_0),
// and the command is the model's inverse applied to the desired displacement,
//     x_c = (a_n x_d^(n) + ... + a_1 x_d' + a_0 x_d) / b0,
// with the derivatives of x_d formed by backward differences at the tick, D = (1 - z^-1)/T,
// of x_d(k+1) (which the integrator has already computed at tick k). The pure inverse has the
// gain (2/T)^n / b0 at Nyquist, so the result is made proper and quiet by an optional unity-gain
// Butterworth low-pass of order `low_pass_order` at `low_pass_hz` on the command.
//
// Only the feed-forward portion is implemented (the thesis, ch. 6, does the same); there is no
// feedback (second input column zero). As a coefficient image: n delay states holding
// x_d(k), ..., x_d(k+1-n) (FIR), followed by the low-pass biquads' states.
namespace rths::host {

struct FeedforwardParameters {
  Polynomial model_numerator;    // must be a constant b0 (all-pole model)
  Polynomial model_denominator;  // a_n ... a_0
  int low_pass_order = 0;        // 0: none
  double low_pass_hz = 0;
};

// Throws std::invalid_argument naming the parameter for bad input (zeros in the model, order
// too high for the image, cut-off at or above Nyquist).
CoefficientImage make_model_based_feedforward_image(const FeedforwardParameters& parameters, std::uint32_t sample_rate_hz);

}  // namespace rths::host
