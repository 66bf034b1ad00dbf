#pragma once
#include "firmware/coefficients/coefficient_image.hpp"
#include "firmware/core/real.hpp"
#include "firmware/signal/tracking_arithmetic.hpp"
// Anti-windup and bumpless transfer of the tracking controller (docs/safety-concept.md,
// "Saturation, anti-windup and bumpless transfer"), called by the tick after the supervisor.
//
// Back-calculation: when the supervisor wrote a command other than the controller's request,
// the state advances with the desired displacement that the output would have needed to equal
// the written command, x_d' = x_d + (x_c,written - x_c,requested) / d0 (d0: the controller's
// direct feedthrough from x_d). The state then always describes the command the actuator
// really got, so it neither winds up while saturated nor jumps when the supervisor hands
// control back. A controller without feedthrough from x_d (d0 = 0) cannot be corrected that
// way: it holds its state while the command is altered (conditional integration). A
// non-finite request means the state is already lost: it is cleared, so that a restart after
// the supervisor's trip begins from rest.
namespace rths {

// Whether the controller's command depends on the measured displacement. For such a controller
// the tick does not back-calculate a tick that only the rate limiter clipped: back-calculated,
// the feedback ran with its zeros as poles and sensor noise's sporadic clips fed a limit cycle
// (SafetySupervisor::anti_windup_command(), docs/safety-concept.md). A feed-forward controller
// (linear inverse, model-based) has no loop of its own there and keeps following every
// command written.
inline bool feeds_back_displacement(const CoefficientImage& image) {
  if (image.d[1] != 0.0) return true;
  for (int i = 0; i < image.controller_order && i < kMaxControllerOrder; ++i)
    if (image.b[i][1] != 0.0) return true;
  return false;
}

template <class Controller>
inline void commit_with_anti_windup(Controller& controller, real desired_feedthrough, real desired,
                                    real filtered, real requested, real written, bool altered) {
  if (!(requested - requested == real(0))) {
    controller.reset();
  } else if (!altered) {
    controller.commit(desired, filtered);
  } else if (desired_feedthrough != real(0)) {
    controller.commit(desired + (written - requested) / desired_feedthrough, filtered);
  }
}

}  // namespace rths
