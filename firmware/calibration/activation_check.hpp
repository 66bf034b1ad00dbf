#pragma once
#include <cstdint>

#include "firmware/coefficients/coefficient_image.hpp"
#include "firmware/core/status.hpp"
// Everything a coefficient set must pass before it may become active (uploaded or loaded from
// the store): the image's own check (magic, layout version, CRC, dimensions, finite values,
// sample rate, stability) and the checks that only make sense for a set that is about to drive
// the rig, among them that the set asks for no flag this firmware does not know
// (kKnownCoefficientFlags, coefficient_image.hpp).
namespace rths {

Status check_activation(const CoefficientImage& image, std::uint32_t tick_rate_hz);
// With the caller's scratch for the image check (check_coefficient_image): the pages' own.
Status check_activation(const CoefficientImage& image, std::uint32_t tick_rate_hz, ImageCheckScratch& scratch);

}  // namespace rths
