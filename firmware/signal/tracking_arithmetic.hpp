#pragma once
#include <cstdint>

#include "firmware/signal/biquad_cascade.hpp"
#include "firmware/signal/q31_biquad_cascade.hpp"
#include "firmware/signal/q31_state_space_controller.hpp"
#include "firmware/signal/state_space_controller.hpp"
// The arithmetic of the tick's feedback filter and tracking controller:
//   FloatingPointArithmetic  `rths::real` (double, or float with RTHS_REAL_IS_FLOAT);
//   Q31Arithmetic            Q31 with 64-bit accumulators, scaled by the host tool
//                            (docs/target.md, "Fixed-point build").
// Both have the same interface, so the tick, the anti-windup and the bumpless transfer are
// written once. A target image has one, chosen at build time (RTHS_CONTROLLER_IS_Q31 selects
// Q31); the host emulation can instantiate either, so that it runs what the image runs.
namespace rths {

enum class ControllerArithmetic : std::uint8_t { floating_point = 0, q31 = 1 };

struct FloatingPointArithmetic {
  using FeedbackFilter = BiquadCascade;
  using TrackingController = StateSpaceController;
  static constexpr ControllerArithmetic kind = ControllerArithmetic::floating_point;
};

struct Q31Arithmetic {
  using FeedbackFilter = Q31BiquadCascade;
  using TrackingController = Q31StateSpaceController;
  static constexpr ControllerArithmetic kind = ControllerArithmetic::q31;
};

#if defined(RTHS_CONTROLLER_IS_Q31)
using BuildArithmetic = Q31Arithmetic;
#else
using BuildArithmetic = FloatingPointArithmetic;
#endif
inline constexpr bool kControllerIsQ31 = BuildArithmetic::kind == ControllerArithmetic::q31;

inline const char* arithmetic_name(ControllerArithmetic arithmetic) {
  return arithmetic == ControllerArithmetic::q31 ? "q31" : "floating point";
}

}  // namespace rths
