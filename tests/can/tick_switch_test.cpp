// The tick takes an activated set at its start (ControlTick::apply_pending_coefficients), on the
// thesis's worst-case test on the host-emulation board: the switch happens at a tick boundary,
// a bumpless set continues the command, and afterwards the command is the new controller's
// (checked against the linear inverse compensation's formula, x_c(k) = a x_d(k) - (a-1) x_d(k-1)).
#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "bsp/host-emu/host_board.hpp"
#include "firmware/calibration/calibration_pages.hpp"
#include "firmware/tick/control_tick.hpp"
#include "host-tools/config/test_file.hpp"
#include "tests/can/test_images.hpp"

namespace rths {
namespace {

struct Bench {
  explicit Bench(const host::TestSetup& setup) : board(rig), tick(std::make_unique<ControlTick<HostBoard>>(board, *ground_motion)) {
    EXPECT_EQ(rig.configure(setup.rig.emulated), Status::ok);
    EXPECT_EQ(tick->configure(setup.rig.firmware, setup.structure, setup.coefficients), Status::ok);
    EXPECT_EQ(tick->ground_motion().load(setup.ground_acceleration.data(), std::uint32_t(setup.ground_acceleration.size())),
              Status::ok);
    board.history.reserve(4096);
    board.true_displacement.reserve(4096);
    pages.boot(nullptr, setup.coefficients, kThesisTickRateHz);
    tick->attach_calibration(&pages);
  }
  void run(int ticks) {
    for (int k = 0; k < ticks; ++k) {
      tick->run_once();
      rig.advance();
    }
  }
  EmulatedRig rig;
  HostBoard board;
  std::unique_ptr<GroundMotionBuffer> ground_motion = std::make_unique<GroundMotionBuffer>();
  std::unique_ptr<ControlTick<HostBoard>> tick;
  CalibrationPages pages;
};

// The thesis's worst case, with the controller fixed here (linear inverse, alpha = 15) whatever
// the example file selects, so that the formulas below hold.
const host::TestSetup& thesis() {
  static const host::TestSetup setup = [] {
    host::TestSetup s = host::read_test_file(RTHS_SOURCE_DIR "/examples/tests/thesis-worst-case-5hz.json");
    s.coefficients = test::linear_inverse(15.0, 0x15);
    return s;
  }();
  return setup;
}

ActivationRequest running() {
  ActivationRequest request;
  request.test_running = true;
  request.tick_rate_hz = kThesisTickRateHz;
  return request;
}

TEST(TickSwitch, BumplessSetIsTakenAtTheTickStartAndContinuesTheCommand) {
  const double alpha = 12.0;
  Bench bench(thesis());
  const int before = 1500;  // well into the record, the specimen is moving
  bench.run(before);
  bench.pages.staged() = test::linear_inverse(alpha, 0x12, kFlagBumpless);
  ASSERT_EQ(bench.pages.activate_staged(running()), Status::ok);
  EXPECT_TRUE(bench.pages.activation_pending()) << "published, not yet taken: the tick has not started";
  bench.run(1);
  EXPECT_FALSE(bench.pages.activation_pending()) << "taken at the start of the next tick";
  bench.run(200);

  const auto& h = bench.board.history;
  ASSERT_EQ(h.size(), std::size_t(before + 201));
  const int s = before;  // the first tick with the new set
  const double step_in_desired = h[s].desired_displacement - h[s - 1].desired_displacement;
  ASSERT_GT(std::fabs(h[s].desired_displacement), 1e-4) << "the test should be moving at the switch";
  // Bumpless: the new controller's state reproduces the last command, so the command moves by
  // the new controller's response to this tick's change of x_d only: alpha * (x_d(k) - x_d(k-1)).
  EXPECT_NEAR(h[s].command, h[s - 1].command + alpha * step_in_desired, 1e-9);
  // From the next tick on it is exactly the new compensator.
  for (int k = s + 1; k < int(h.size()); ++k)
    ASSERT_NEAR(h[k].command, alpha * h[k].desired_displacement - (alpha - 1) * h[k - 1].desired_displacement, 1e-9)
        << "tick " << k;
  // And before the switch it was the old one (the test file's alpha = 15).
  for (int k = 1; k < s; ++k)
    ASSERT_NEAR(h[k].command, 15.0 * h[k].desired_displacement - 14.0 * h[k - 1].desired_displacement, 1e-9)
        << "tick " << k;
}

TEST(TickSwitch, ASetWithoutBumplessStartsFromRestAndJumps) {
  const double alpha = 12.0;
  Bench bumpless(thesis()), plain(thesis());
  bumpless.run(1500);
  plain.run(1500);
  bumpless.pages.staged() = test::linear_inverse(alpha, 0x12, kFlagBumpless);
  plain.pages.staged() = test::linear_inverse(alpha, 0x12);
  ActivationRequest idle = running();
  idle.test_running = false;  // a plain set is only accepted between tests; here we force the switch to compare
  ASSERT_EQ(bumpless.pages.activate_staged(running()), Status::ok);
  ASSERT_EQ(plain.pages.activate_staged(idle), Status::ok);
  bumpless.run(1);
  plain.run(1);
  const auto jump = [](const Bench& b) {
    const auto& h = b.board.history;
    return std::fabs(h.back().command - h[h.size() - 2].command);
  };
  // From rest (state 0) the compensator outputs alpha x_d: a jump of about (alpha-1) x_d.
  EXPECT_GT(jump(plain), 5.0 * jump(bumpless));
}

}  // namespace
}  // namespace rths
