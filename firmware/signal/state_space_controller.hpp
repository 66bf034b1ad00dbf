#pragma once
#include "firmware/coefficients/coefficient_image.hpp"
#include "firmware/core/real.hpp"
// The tracking controller of the tick, a discrete state-space system with two inputs
// (desired displacement, filtered measured displacement) and one output (the actuator
// command sent to the SC6000). Every compared strategy is such a system (coefficient_image.hpp),
// so the tick has one code path, whatever the lab selects. `Scalar` is the arithmetic (tests
// compare float against double on the host); the Q31 build's version is q31_state_space_controller.hpp.
namespace rths {

template <class Scalar>
class FloatingPointStateSpaceController {
 public:
  void configure(const CoefficientImage& image) {
    order_ = image.controller_order;
    for (int i = 0; i < order_; ++i) {
      for (int j = 0; j < order_; ++j) a_[i][j] = Scalar(image.a[i][j]);
      for (int j = 0; j < kControllerInputs; ++j) b_[i][j] = Scalar(image.b[i][j]);
      c_[i] = Scalar(image.c[i]);
      state_[i] = Scalar(0);
    }
    for (int j = 0; j < kControllerInputs; ++j) d_[j] = Scalar(image.d[j]);
  }

  void reset() {
    for (int i = 0; i < order_; ++i) state_[i] = Scalar(0);
  }

  // Sets the state (bumpless transfer to a new coefficient set, firmware/calibration/).
  void preset_state(const Scalar* state) {
    for (int i = 0; i < order_; ++i) state_[i] = state[i];
  }

  // Output for the inputs of this tick; the state is not advanced (see commit()).
  Scalar output(Scalar desired_displacement, Scalar filtered_measured_displacement) const {
    Scalar command = d_[0] * desired_displacement + d_[1] * filtered_measured_displacement;
    for (int i = 0; i < order_; ++i) command += c_[i] * state_[i];
    return command;
  }

  // Advances the state with this tick's inputs. Split from output() so that the tick can
  // check the command against its limits first and, when the command saturates, keep the
  // state from winding up (the state is then advanced with the inputs that the saturated
  // output corresponds to; see firmware/tick/control_tick.hpp).
  void commit(Scalar desired_displacement, Scalar filtered_measured_displacement) {
    Scalar next[kMaxControllerOrder];
    for (int i = 0; i < order_; ++i) {
      Scalar sum = b_[i][0] * desired_displacement + b_[i][1] * filtered_measured_displacement;
      for (int j = 0; j < order_; ++j) sum += a_[i][j] * state_[j];
      next[i] = sum;
    }
    for (int i = 0; i < order_; ++i) state_[i] = next[i];
  }

  int order() const { return order_; }
  Scalar state(int i) const { return state_[i]; }

 private:
  Scalar a_[kMaxControllerOrder][kMaxControllerOrder]{};
  Scalar b_[kMaxControllerOrder][kControllerInputs]{};
  Scalar c_[kMaxControllerOrder]{};
  Scalar d_[kControllerInputs]{};
  Scalar state_[kMaxControllerOrder]{};
  int order_ = 0;
};

// The controller in the tick's arithmetic type (double, or float in the single-precision build).
using StateSpaceController = FloatingPointStateSpaceController<real>;

}  // namespace rths
