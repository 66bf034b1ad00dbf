// Calibration pages without CAN: boot from the store, the activation rules, and the publish
// protocol between the main loop and a preempting tick (run here as two threads).
#include <gtest/gtest.h>

#include <atomic>
#include <thread>

#include "firmware/calibration/activation_check.hpp"
#include "firmware/calibration/bumpless_transfer.hpp"
#include "firmware/calibration/calibration_pages.hpp"
#include "tests/can/test_images.hpp"

namespace rths {
namespace {

ActivationRequest idle_request(CoefficientStore* store = nullptr) {
  ActivationRequest request;
  request.tick_rate_hz = kThesisTickRateHz;
  request.store = store;
  return request;
}

TEST(CalibrationPages, BootTakesAValidStoredSetElseTheFallback) {
  test::MemoryStore store;
  const CoefficientImage fallback = make_inner_loop_only_image(kThesisTickRateHz);
  static CalibrationPages pages;
  EXPECT_EQ(pages.boot(&store, fallback, kThesisTickRateHz), Status::bad_magic) << "empty store";
  EXPECT_TRUE(test::same_bytes(pages.active(), fallback));

  store.save(test::linear_inverse(15.0, 42));
  EXPECT_EQ(pages.boot(&store, fallback, kThesisTickRateHz), Status::ok);
  EXPECT_EQ(pages.active().design_id, 42u);

  store.stored.d[0] = 99.0;  // damaged on disk: the CRC no longer matches
  EXPECT_EQ(pages.boot(&store, fallback, kThesisTickRateHz), Status::bad_crc);
  EXPECT_TRUE(test::same_bytes(pages.active(), fallback));
}

TEST(CalibrationPages, ActivationPublishesOnceAndTheTickTakesIt) {
  static CalibrationPages pages;
  test::MemoryStore store;
  pages.boot(nullptr, make_inner_loop_only_image(kThesisTickRateHz), kThesisTickRateHz);
  EXPECT_EQ(pages.take_pending(), nullptr);
  pages.staged() = test::linear_inverse(15.0, 1);
  ASSERT_EQ(pages.activate_staged(idle_request(&store)), Status::ok);
  EXPECT_TRUE(pages.activation_pending());
  EXPECT_EQ(store.saves, 1);
  const CoefficientImage* taken = pages.take_pending();
  ASSERT_NE(taken, nullptr);
  EXPECT_EQ(taken->design_id, 1u);
  EXPECT_EQ(pages.take_pending(), nullptr) << "taken once";
  EXPECT_FALSE(pages.activation_pending());
  EXPECT_EQ(pages.activations(), 1u);
}

TEST(CalibrationPages, ChecksBeyondTheImageItself) {
  CoefficientImage image = test::linear_inverse(15.0, 1);
  EXPECT_EQ(check_activation(image, kThesisTickRateHz), Status::ok);
  image.a[3][3] = 0.5;  // outside the declared order 1
  seal_coefficient_image(image);
  EXPECT_EQ(check_activation(image, kThesisTickRateHz), Status::bad_dimension);
  EXPECT_EQ(check_activation(test::linear_inverse(15.0, 1, 1u << 5), kThesisTickRateHz), Status::bad_dimension);
  EXPECT_EQ(check_activation(test::linear_inverse(15.0, 1, kFlagBumpless), kThesisTickRateHz), Status::ok);
  EXPECT_EQ(check_activation(test::linear_inverse(15.0, 1), 2048), Status::bad_sample_rate);
}

TEST(CalibrationPages, RunningTestAcceptsOnlyBumpless) {
  static CalibrationPages pages;
  pages.boot(nullptr, make_inner_loop_only_image(kThesisTickRateHz), kThesisTickRateHz);
  ActivationRequest running = idle_request();
  running.test_running = true;
  pages.staged() = test::linear_inverse(15.0, 1);
  EXPECT_EQ(pages.activate_staged(running), Status::refused_while_running);
  EXPECT_EQ(pages.last_activation_status(), Status::refused_while_running);
  EXPECT_EQ(pages.active().strategy, std::uint16_t(TrackingStrategy::inner_loop_only));
  pages.staged() = test::linear_inverse(15.0, 1, kFlagBumpless);
  EXPECT_EQ(pages.activate_staged(running), Status::ok);
}

// An adaptive set (issue 14) activates like any other; one whose adaptation bytes are out of
// range, or set without their flag, is refused by name and the running set stays; the same for
// the split stage's flag.
TEST(CalibrationPages, AnAdaptiveSetActivatesAndABadOneNeverReachesTheTick) {
  static CalibrationPages pages;
  test::MemoryStore store;
  pages.boot(nullptr, make_inner_loop_only_image(kThesisTickRateHz), kThesisTickRateHz);
  // A good set activates and reaches the tick byte for byte.
  const auto activates = [&](const CoefficientImage& image) {
    pages.staged() = image;
    ASSERT_EQ(pages.activate_staged(idle_request(&store)), Status::ok);
    const CoefficientImage* taken = pages.take_pending();
    ASSERT_NE(taken, nullptr);
    EXPECT_TRUE(test::same_bytes(*taken, image));
  };
  // A bad one is refused by name, nothing is published, and the running set stays.
  const auto refused = [&](const CoefficientImage& image, std::uint32_t running_design) {
    pages.staged() = image;
    EXPECT_EQ(pages.activate_staged(idle_request(&store)), Status::bad_adaptation) << image.design_id;
    EXPECT_EQ(pages.last_activation_status(), Status::bad_adaptation) << image.design_id;
    EXPECT_EQ(pages.take_pending(), nullptr) << "nothing published: " << image.design_id;
    EXPECT_EQ(pages.active().design_id, running_design) << "the running set stays: " << image.design_id;
  };

  CoefficientImage adaptive = test::linear_inverse(15.0, 7, kFlagAdaptiveTracking);
  adaptive.adaptation = {8, 8, 20, 32};
  seal_coefficient_image(adaptive);
  activates(adaptive);

  CoefficientImage too_fast = adaptive;
  too_fast.design_id = 8;
  too_fast.adaptation.gain_exponent = 3;  // a step of 2^-3 per tick: refused
  seal_coefficient_image(too_fast);
  refused(too_fast, 7);

  CoefficientImage without_flag = test::linear_inverse(15.0, 9);
  without_flag.adaptation = {8, 8, 20, 32};  // bytes that a linear set must leave zero
  seal_coefficient_image(without_flag);
  refused(without_flag, 7);
  EXPECT_EQ(store.saves, 1) << "only the good set was stored";

  // The split stage (kFlagAdaptiveModeBand) travels the same way; the flag without the stage it
  // is a part of is refused by name and the running set stays.
  CoefficientImage split = test::linear_inverse(15.0, 10, kFlagAdaptiveTracking | kFlagAdaptiveModeBand);
  split.adaptation = {8, 8, 20, 32};
  seal_coefficient_image(split);
  activates(split);
  CoefficientImage orphan_band = test::linear_inverse(15.0, 11, kFlagAdaptiveModeBand);
  seal_coefficient_image(orphan_band);
  refused(orphan_band, 10);
}

// The tick (a second thread standing in for the timer interrupt) takes sets while the main loop
// publishes new ones as fast as it is allowed to; whatever the interleaving, every set the tick
// gets is whole (its CRC matches) and one of those that were published, in order.
TEST(CalibrationPages, PublishedSetsAreNeverTornUnderPreemption) {
  static CalibrationPages pages;
  pages.boot(nullptr, make_inner_loop_only_image(kThesisTickRateHz), kThesisTickRateHz);
  static CoefficientImage candidates[2] = {test::linear_inverse(3.0, 0), test::linear_inverse(20.0, 0)};
  std::atomic<bool> done{false};
  std::atomic<int> torn{0}, taken{0}, out_of_order{0};
  std::thread tick([&] {
    std::uint32_t last_id = 0;
    while (!done.load()) {
      if (const CoefficientImage* image = pages.take_pending()) {
        if (image->crc32 != coefficient_image_crc(*image)) ++torn;
        if (image->design_id <= last_id) ++out_of_order;
        last_id = image->design_id;
        ++taken;
      }
    }
  });
  int published = 0;
  for (std::uint32_t id = 1; published < 2000; ++id) {
    CoefficientImage& staged = pages.staged();
    staged = candidates[id % 2];
    staged.design_id = id;
    seal_coefficient_image(staged);
    Status status;
    while ((status = pages.activate_staged(idle_request())) == Status::activation_pending) std::this_thread::yield();
    ASSERT_EQ(status, Status::ok);
    ++published;
  }
  while (pages.activation_pending()) std::this_thread::yield();
  done = true;
  tick.join();
  EXPECT_EQ(torn.load(), 0);
  EXPECT_EQ(out_of_order.load(), 0);
  EXPECT_EQ(taken.load(), published) << "every publish is taken exactly once";
}

TEST(BumplessTransfer, NewControllerReproducesTheLastCommand) {
  const CoefficientImage image = test::linear_inverse(12.0, 1, kFlagBumpless);
  const real previous_command = 0.37, desired = 0.30, filtered = 0.29;
  real state[kMaxControllerOrder];
  bumpless_controller_state(image, previous_command, desired, filtered, state);
  real output = image.d[0] * desired + image.d[1] * filtered;
  for (int i = 0; i < image.controller_order; ++i) output += image.c[i] * state[i];
  EXPECT_NEAR(output, previous_command, 1e-12);
}

}  // namespace
}  // namespace rths
