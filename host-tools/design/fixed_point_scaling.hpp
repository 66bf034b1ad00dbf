#pragma once
#include <vector>

#include "firmware/coefficients/coefficient_image.hpp"
// The Q31 scaling of a coefficient set (the fixed-point build, firmware/signal/q31_format.hpp),
// computed here on the host and carried in the image, so that the firmware only shifts.
//
// Worst-case (l1) scaling: for inputs bounded by |u_j| <= U_j, a signal s of a stable linear
// system is bounded by sum_j ||h_sj||_1 U_j, where h_sj is the impulse response from input j
// to s, and no input sequence inside the bounds gets closer than that. Each signal's exponent
// is the smallest e with bound <= 2^e, so nothing can overflow and no bit is wasted beyond
// the rounding up to a power of two. The inputs are displacements, bounded by the rig's
// range: both the desired and the measured displacement get the displacement range; the
// filtered displacement gets the filter's l1 gain times that. The range is the rig's
// ("sensors.fixed_point_displacement_range" in a rig file, in its length unit; a test run
// scales its set for its rig), or the design file's for `rths design` alone.
namespace rths::host {

// Where neither file gives one: +-4 in, twice the +-2 in of the thesis actuator's 4 in stroke,
// so a command or measurement beyond the stroke (which the supervisor trips on) is still
// represented, not clipped.
inline constexpr double kDefaultFixedPointDisplacementRange = 4.0;

struct FixedPointBounds {
  double filter_l1_gain = 1.0;     // ||F||_1: the filtered displacement's gain
  double filter_signal_bound = 0;  // largest state or output of any section
  std::vector<double> state_bounds;
  double output_bound = 0;
};

// The bounds for inputs of exactly 2^(input exponent) (what the Q31 inputs saturate at).
FixedPointBounds fixed_point_bounds(const CoefficientImage& image, double displacement_range = kDefaultFixedPointDisplacementRange);

// Sets the exponents and kFlagFixedPointScaled; throws std::invalid_argument naming the signal
// whose range cannot be represented. The caller seals the image afterwards.
void scale_for_fixed_point(CoefficientImage& image, double displacement_range = kDefaultFixedPointDisplacementRange);

}  // namespace rths::host
