#pragma once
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
