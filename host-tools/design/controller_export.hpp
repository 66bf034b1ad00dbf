#pragma once
#include <nlohmann/json.hpp>
#include <string>

#include "firmware/coefficients/coefficient_image.hpp"
// Text exports of a coefficient image's controller and feedback filter (issue 13), for a lab's
// own tools: exactly what the image holds (the numbers the tick runs), not the design's
// continuous controller.
//   x_c(k) = C s(k) + D [x_d(k+1); y_f(k)],  s(k+1) = A s(k) + B [x_d(k+1); y_f(k)]
//   y_f = F(z) x_m, F a cascade of biquads y = b0 x + b1 x1 + b2 x2 - a1 y1 - a2 y2
// at the image's sample rate, displacements in the plant's unit.
// JSON: {"sample_rate_hz", "period_s", "units", "inputs", "output", "a", "b", "c", "d",
//        "filter_sections": [{"b0","b1","b2","a1","a2"}...], "strategy", "controller_order"}.
// Octave/MATLAB: the same as variables (A, B, C, D, Ts, filter_sos in the sos row form
// [b0 b1 b2 1 a1 a2]), loadable with `run` or `source`; every number printed with 17
// significant digits, so the file reads back to the same doubles.
namespace rths::host {

nlohmann::json controller_export_json(const CoefficientImage& image, const std::string& displacement_unit,
                                      const std::string& source);
std::string controller_export_octave(const CoefficientImage& image, const std::string& displacement_unit,
                                     const std::string& source);

}  // namespace rths::host
