#include "bsp/host-emu/lockstep_emulation.hpp"

#include <memory>

#include "bsp/host-emu/realtime_pacer.hpp"

namespace rths {
namespace {

template <class Arithmetic>
EmulationResult run_with(const EmulationInputs& inputs) {
  EmulationResult result;
  EmulatedRig rig;
  result.status = rig.configure(inputs.emulated_rig);
  if (result.status != Status::ok) return result;
  HostBoard board(rig);
  // The tick holds its ground-motion buffer (fixed storage, 512 KiB): heap-allocated once here
  // on the host so that runs can be made side by side; on the target it is a static object.
  auto tick = std::make_unique<ControlTick<HostBoard, Arithmetic>>(board);
  result.status = tick->configure(inputs.rig, inputs.structure, inputs.coefficients);
  if (result.status != Status::ok) return result;
  result.status = tick->ground_motion().load(inputs.ground_acceleration, inputs.ground_samples);
  if (result.status != Status::ok) return result;
  if (inputs.keep_history) {
    board.history.reserve(inputs.ticks);
    board.true_displacement.reserve(inputs.ticks);
  }
  std::uint32_t trip_tick = 0;
  bool tripped = false;
  std::uint32_t k = 0;
  if (inputs.pacer != nullptr) inputs.pacer->begin_schedule();
  for (; k < inputs.ticks; ++k) {
    if (inputs.pacer != nullptr) inputs.pacer->wait_for_tick(k);
    tick->run_once();
    rig.advance();
    if (inputs.abort_displacement > 0 && board.summary.peak_desired_displacement > inputs.abort_displacement) {
      result.aborted = true;
      ++k;
      break;
    }
    if (result.plant_diverged_tick < 0 && !rig.state_finite()) result.plant_diverged_tick = k;
    if (result.plant_diverged_tick >= 0 && k - result.plant_diverged_tick >= inputs.stop_ticks_after_trip) {
      ++k;
      break;
    }
    if (!tripped && tick->safety().state() == SafetyState::tripped) {
      tripped = true;
      trip_tick = k;
    }
    if (tripped && inputs.stop_ticks_after_trip > 0 && k - trip_tick >= inputs.stop_ticks_after_trip) {
      ++k;
      break;
    }
    if (inputs.progress != nullptr && (k & 1023u) == 0) inputs.progress(k, inputs.ticks, inputs.progress_context);
  }
  result.ticks_run = k;
  result.summary = board.summary;
  result.history = std::move(board.history);
  result.true_displacement = std::move(board.true_displacement);
  return result;
}

}  // namespace

EmulationResult run_lockstep_emulation(const EmulationInputs& inputs) {
  if (inputs.controller_arithmetic == ControllerArithmetic::q31) return run_with<Q31Arithmetic>(inputs);
  return run_with<FloatingPointArithmetic>(inputs);
}

}  // namespace rths
