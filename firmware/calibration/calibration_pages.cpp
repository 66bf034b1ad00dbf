#include "firmware/calibration/calibration_pages.hpp"

#include "firmware/calibration/activation_check.hpp"

namespace rths {

CalibrationPages::CalibrationPages() : buffers_{}, staged_{} {}

Status CalibrationPages::boot(CoefficientStore* store, const CoefficientImage& fallback, std::uint32_t tick_rate_hz) {
  Status outcome = Status::bad_magic;  // "nothing stored" unless a store answers
  CoefficientImage& candidate = staged_;  // the staged page is free at boot: use it as scratch
  if (store != nullptr && store->load(candidate)) outcome = check_activation(candidate, tick_rate_hz, check_scratch_);
  buffers_[0] = outcome == Status::ok ? candidate : fallback;
  buffers_[1] = buffers_[0];
  staged_ = buffers_[0];  // reading the staged page back before any upload shows the active set
  published_.store(0, std::memory_order_release);
  in_use_.store(0, std::memory_order_release);
  return outcome;
}

Status CalibrationPages::activate_staged(const ActivationRequest& request) {
  Status status = check_activation(staged_, request.tick_rate_hz, check_scratch_);
  if (status == Status::ok && request.test_running && (staged_.flags & kFlagBumpless) == 0)
    status = Status::refused_while_running;
  if (status == Status::ok && activation_pending()) status = Status::activation_pending;
  if (status == Status::ok && request.store != nullptr) status = request.store->save(staged_);
  last_activation_status_ = status;
  if (status != Status::ok) return status;

  const std::uint32_t spare = 1u - in_use_.load(std::memory_order_acquire);
  buffers_[spare] = staged_;
  published_.store(spare, std::memory_order_release);
  ++activations_;
  return Status::ok;
}

}  // namespace rths
