// The RTOS images' scripted calibration master (bsp/rtos/scripted_xcp_master.hpp) against the
// real XCP slave and calibration pages on the host, with a stand-in for the tick that takes a
// published set every few frames: the stress script's activations alternate the two sets, the
// corrupted copy is refused and never published, every malformed frame gets its own error,
// the oversized ones are the transport's to drop, and no response is unexpected.
#include "bsp/rtos/scripted_xcp_master.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <memory>

#include "firmware/calibration/calibration_pages.hpp"
#include "firmware/tick/rig_configuration.hpp"
#include "firmware/xcp/xcp_slave.hpp"
#include "tests/safety/thesis_setup.hpp"

namespace rths::rtos {
namespace {

struct Bench {
  Bench() : slave(pages, configuration()) {
    const auto setup = safety_test::thesis_setup();
    make_alternating_sets(setup->test.coefficients, set_a, set_b);
    pages.boot(nullptr, setup->test.coefficients, kThesisTickRateHz);
    slave.set_test_running(true);
  }
  static xcp::XcpSlaveConfiguration configuration() {
    xcp::XcpSlaveConfiguration c;
    c.tick_rate_hz = kThesisTickRateHz;
    c.calibration_protected = false;
    return c;
  }
  // Runs the master for `frames` frames; the "tick" takes a pending set every `tick_every`.
  void run(ScriptedXcpMaster& master, int frames, int tick_every) {
    CanFrame frame;
    for (int i = 0; i < frames; ++i) {
      if (i % tick_every == 0 && pages.take_pending() != nullptr) {
        taken_design_ids[taken++ % 64] = pages.active().design_id;
      }
      ASSERT_TRUE(master.next_frame(frame));
      if (frame.length > kCanMaxDataLength) {  // what QueueCanTransport does
        ++dropped_oversized;
        continue;
      }
      const int responses = slave.handle(frame.data, frame.length);
      ASSERT_LE(responses, 1);
      if (!master.expects_response()) {
        EXPECT_EQ(responses, 0) << "frame " << i;
        continue;
      }
      ASSERT_EQ(responses, 1) << "frame " << i << " command 0x" << std::hex << int(frame.data[0]);
      CanFrame response;
      response.length = slave.response(0).length;
      for (int b = 0; b < response.length; ++b) response.data[b] = slave.response(0).data[b];
      master.on_response(response);
    }
  }
  CalibrationPages pages;
  CoefficientImage set_a{}, set_b{};
  xcp::XcpSlave slave;
  std::uint32_t taken_design_ids[64] = {};
  int taken = 0;
  int dropped_oversized = 0;
};

TEST(ScriptedXcpMaster, StressActivatesBothSetsInTurnAndEveryBadFrameIsRefused) {
  auto bench = std::make_unique<Bench>();
  ScriptedXcpMaster master(bench->set_a, bench->set_b);
  master.start(MasterScript::stress);
  // The tick stand-in takes a set every 600 frames, more than one cycle's 460 or so (444
  // downloads, the rest): activations then find the previous set not yet taken (busy) and are
  // asked again.
  bench->run(master, 20000, 600);
  const MasterCounters& c = master.counters();
  EXPECT_EQ(c.unexpected_responses, 0u);
  EXPECT_GE(c.activations_accepted, 20u);
  EXPECT_GE(c.corrupted_sets_refused, 5u);
  EXPECT_EQ(bench->pages.activations(), c.activations_accepted);  // a refused set is never published
  EXPECT_GT(c.activations_busy, 0u);  // the tick stand-in is slower than the master: busy answers happen
  // Per batch: 8 malformed frames answered with their errors, 3 oversized, 1 empty. The run stops
  // after a fixed number of frames, which may fall inside a batch: that one counts in part.
  EXPECT_GE(c.malformed_refused, 8u * 20);
  EXPECT_EQ(c.oversized_sent, std::uint32_t(bench->dropped_oversized));
  const std::uint32_t batches = c.malformed_refused / 8;  // the last of them possibly not finished
  EXPECT_GE(c.oversized_sent, (batches - 1) * 3);
  EXPECT_LE(c.oversized_sent, (batches + 1) * 3);
  // The sets the tick took alternate A, B, A, ... (the corrupted ones never arrive).
  ASSERT_GE(bench->taken, 15);
  for (int i = 0; i < 15; ++i)
    EXPECT_EQ(bench->taken_design_ids[i], i % 2 == 0 ? 0xA5E7000Au : 0xA5E7000Bu) << i;
}

TEST(ScriptedXcpMaster, PollNeverChangesTheCoefficients) {
  auto bench = std::make_unique<Bench>();
  ScriptedXcpMaster master(bench->set_a, bench->set_b);
  master.start(MasterScript::poll);
  const std::uint32_t crc = bench->pages.active().crc32;
  bench->run(master, 5000, 7);
  EXPECT_EQ(master.counters().unexpected_responses, 0u);
  EXPECT_EQ(master.counters().responses, 5000u);
  EXPECT_EQ(bench->pages.activations(), 0u);
  EXPECT_EQ(bench->pages.active().crc32, crc);
}

TEST(ScriptedXcpMaster, AlternatingSetsAreSealedBumplessAndDiffer) {
  const auto setup = safety_test::thesis_setup();
  CoefficientImage a{}, b{};
  make_alternating_sets(setup->test.coefficients, a, b);
  EXPECT_EQ(check_coefficient_image(a, kThesisTickRateHz), Status::ok);
  EXPECT_EQ(check_coefficient_image(b, kThesisTickRateHz), Status::ok);
  EXPECT_NE(a.flags & kFlagBumpless, 0u);
  EXPECT_NE(a.crc32, b.crc32);
  EXPECT_EQ(0, std::memcmp(a.a, b.a, sizeof a.a));  // the same controller
}

}  // namespace
}  // namespace rths::rtos
