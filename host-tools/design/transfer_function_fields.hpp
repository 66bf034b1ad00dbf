#pragma once
#include "host-tools/config/json_fields.hpp"
#include "host-tools/control_math/polynomial.hpp"
// {"numerator": [...], "denominator": [...]}, highest power first: a proper transfer function,
// or an error naming the field.
namespace rths::host {

void parse_transfer_function(const JsonFields& fields, Polynomial& numerator, Polynomial& denominator);

}  // namespace rths::host
