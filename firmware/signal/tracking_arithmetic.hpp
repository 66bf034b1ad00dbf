#pragma once
#include "firmware/signal/biquad_cascade.hpp"
#include "firmware/signal/q31_biquad_cascade.hpp"
#include "firmware/signal/q31_state_space_controller.hpp"
#include "firmware/signal/state_space_controller.hpp"
// The arithmetic of the tick's feedback filter and tracking controller, chosen at build time:
//   default                 floating point in `rths::real` (double, or float with RTHS_REAL_IS_FLOAT);
//   RTHS_CONTROLLER_IS_Q31  Q31 with 64-bit accumulators, scaled by the host tool
//                           (docs/target.md, "Fixed-point build").
// Both have the same interface, so the tick, the anti-windup and the bumpless transfer are
// written once.
namespace rths {

#if defined(RTHS_CONTROLLER_IS_Q31)
using FeedbackFilter = Q31BiquadCascade;
using TrackingController = Q31StateSpaceController;
inline constexpr bool kControllerIsQ31 = true;
#else
using FeedbackFilter = BiquadCascade;
using TrackingController = StateSpaceController;
inline constexpr bool kControllerIsQ31 = false;
#endif

}  // namespace rths
