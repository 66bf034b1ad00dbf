#pragma once
#include <atomic>
#include <cstdint>

#include "firmware/calibration/coefficient_store.hpp"
#include "firmware/coefficients/coefficient_image.hpp"
#include "firmware/core/status.hpp"
// The two calibration pages of the coefficient set (XCP segment 0):
//   page 0, active: what the tick runs with. Read-only for the calibration tool.
//   page 1, staged: where uploads land. Nothing reads it until an activation copies it.
//
// Activation (main loop / XCP context) validates the whole staged set, persists it, copies it
// into the spare one of two active buffers and publishes that buffer's index with one 32-bit
// atomic store. The tick, at its start, compares the published index with the one it uses and,
// when they differ, reconfigures from the new buffer and acknowledges with another single-word
// store. Each word has one writer, and the main loop never writes a buffer the tick may read:
// a second activation is refused (busy) until the tick has taken the first. So an interrupt
// preempting the main loop anywhere sees either the old set or the new one, whole.
//
// Statically allocated (three images, 8 KiB); no heap.
namespace rths {

struct ActivationRequest {
  bool test_running = false;   // the tick is running a test
  std::uint32_t tick_rate_hz = 0;
  CoefficientStore* store = nullptr;  // persisted before publishing; nullptr: not persisted
};

class CalibrationPages {
 public:
  CalibrationPages();

  // Start-up: the stored set if it passes the activation check, else `fallback` (normally the
  // inner-loop-only image). Returns Status::ok when the stored set was taken, or why not.
  Status boot(CoefficientStore* store, const CoefficientImage& fallback, std::uint32_t tick_rate_hz);

  CoefficientImage& staged() { return staged_; }
  const CoefficientImage& staged() const { return staged_; }

  // The active set as published: the tick runs it from its next start on.
  const CoefficientImage& active() const { return buffers_[published_.load(std::memory_order_acquire)]; }

  // Validates and publishes the staged set. Refused (nothing changes) when the set fails
  // check_activation, when a test runs and the set lacks kFlagBumpless, when the previous
  // activation has not yet been taken by the tick, or when persisting fails.
  Status activate_staged(const ActivationRequest& request);

  // True between a publish and the tick taking it.
  bool activation_pending() const {
    return published_.load(std::memory_order_acquire) != in_use_.load(std::memory_order_acquire);
  }

  // Tick side, at the tick's start: the set to switch to, or nullptr when none was published.
  // The pointer stays valid until the next activation (which waits for this acknowledgement).
  const CoefficientImage* take_pending() {
    const std::uint32_t published = published_.load(std::memory_order_acquire);
    if (published == in_use_.load(std::memory_order_relaxed)) return nullptr;
    in_use_.store(published, std::memory_order_release);
    return &buffers_[published];
  }

  std::uint32_t activations() const { return activations_; }
  Status last_activation_status() const { return last_activation_status_; }

 private:
  CoefficientImage buffers_[2];
  CoefficientImage staged_;
  ImageCheckScratch check_scratch_;  // the activation check's working storage (fixed, not stack)
  std::atomic<std::uint32_t> published_{0};  // written by the main loop only
  std::atomic<std::uint32_t> in_use_{0};     // written by the tick only (after boot)
  std::uint32_t activations_ = 0;
  Status last_activation_status_ = Status::ok;
};

static_assert(std::atomic<std::uint32_t>::is_always_lock_free, "the publish must be a single-word store");

}  // namespace rths
