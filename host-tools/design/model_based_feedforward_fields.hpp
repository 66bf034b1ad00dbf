#pragma once
#include <cstdint>

#include "firmware/coefficients/coefficient_image.hpp"
#include "host-tools/config/json_fields.hpp"
#include "host-tools/control_math/polynomial.hpp"
// The JSON form of model-based feed-forward, shared by test files and analysis files:
//   {"strategy": "model_based_feedforward", "model": {"numerator": [...], "denominator": [...]},
//    "low_pass_order": 2, "low_pass_hz": 200}
// "model" may be left out where the caller has a plant to invert (analysis files); every bad
// field is reported by name.
namespace rths::host {

// `extra_fields` are the other keys the caller's object may hold (e.g. "name").
CoefficientImage model_based_feedforward_from_json(const JsonFields& fields, const Polynomial* default_numerator,
                                                  const Polynomial* default_denominator, std::uint32_t sample_rate_hz,
                                                  const std::vector<std::string>& extra_fields, std::string& description);

}  // namespace rths::host
