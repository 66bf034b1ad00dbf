// The host tool's whole upload (rths upload's upload_image) against the firmware's XCP slave
// over an in-memory bus with seeded faults: drops, duplicates, reordering and corruption in
// both directions, a node that dies, a wrong key, damaged images. Whatever happens, the node's
// active set changes only to the complete, valid image; and the tool says what failed.
#include <gtest/gtest.h>

#include <deque>
#include <functional>
#include <chrono>
#include <random>
#include <sstream>
#include <thread>

#include "firmware/core/crc32.hpp"
#include "firmware/xcp/xcp_slave.hpp"
#include "host-tools/upload/upload_command.hpp"
#include "tests/can/test_images.hpp"

namespace rths {
namespace {

struct Faults {
  double drop = 0, duplicate = 0, reorder = 0, corrupt = 0;
  long die_after_frames = -1;  // the node stops answering after this many command frames
  bool pad_responses = false;  // the node pads every response frame to 8 bytes (XCP on CAN allows it)
};

// The master's CAN port, wired straight to a slave. Receive never waits: an empty queue is a
// timeout at once, which keeps these tests fast without changing the master's logic.
class SimulatedBus final : public host::CanPort {
 public:
  SimulatedBus(xcp::XcpSlave& slave, CalibrationPages& pages, const Faults& faults, unsigned seed)
      : slave_(slave), pages_(pages), faults_(faults), random_(seed) {}

  bool send(const CanFrame& frame, int) override {
    ++frames_;
    if (faults_.die_after_frames >= 0 && frames_ > faults_.die_after_frames) return true;  // on the bus, nobody listens
    if (chance(faults_.drop)) return true;
    CanFrame delivered = frame;
    if (chance(faults_.corrupt)) corrupt(delivered);
    deliver(delivered);
    if (chance(faults_.duplicate)) deliver(delivered);
    return true;
  }

  // Called with every command frame before the node sees it (another master acting between two
  // frames of this one, for instance).
  std::function<void(SimulatedBus&, const CanFrame&)> before_delivery;
  // Called with every command frame once the node's answers to it are queued (a gateway that
  // reorders them, for instance).
  std::function<void(const CanFrame& command, std::deque<CanFrame>& answers)> after_answer;

  // A frame from another master on the same identifiers: the node answers it, and its answers
  // reach this master too (same response identifier).
  void from_other_master(const std::vector<std::uint8_t>& command) {
    CanFrame frame;
    frame.id = 0x7F0;
    frame.length = std::uint8_t(command.size());
    std::copy(command.begin(), command.end(), frame.data);
    deliver(frame);
  }
  long frames_sent() const { return frames_; }

  bool receive(CanFrame& frame, int) override {
    if (queue_.empty()) return false;
    frame = queue_.front();
    queue_.pop_front();
    return true;
  }

 private:
  bool chance(double p) { return std::uniform_real_distribution<double>(0, 1)(random_) < p; }
  void corrupt(CanFrame& frame) {
    if (frame.length == 0) return;
    const int byte = std::uniform_int_distribution<int>(0, frame.length - 1)(random_);
    frame.data[byte] ^= std::uint8_t(1u << std::uniform_int_distribution<int>(0, 7)(random_));
  }
  void deliver(const CanFrame& command) {
    if (before_delivery && !in_hook_) {
      in_hook_ = true;
      before_delivery(*this, command);
      in_hook_ = false;
    }
    const int n = slave_.handle(command.data, command.length);
    pages_.take_pending();  // the node's loop stands in for the tick, as `rths node` does
    for (int i = 0; i < n; ++i) {
      if (chance(faults_.drop)) continue;
      CanFrame response;
      response.id = 0x7F1;
      response.length = slave_.response(i).length;
      std::memcpy(response.data, slave_.response(i).data, response.length);
      if (faults_.pad_responses) {
        for (int b = response.length; b < 8; ++b) response.data[b] = 0xAA;
        response.length = 8;
      }
      if (chance(faults_.corrupt)) corrupt(response);
      queue_.push_back(response);
      if (chance(faults_.reorder) && queue_.size() >= 2) std::swap(queue_[queue_.size() - 1], queue_[queue_.size() - 2]);
      if (chance(faults_.duplicate)) queue_.push_back(response);
    }
    if (after_answer) after_answer(command, queue_);
  }

  xcp::XcpSlave& slave_;
  CalibrationPages& pages_;
  Faults faults_;
  std::mt19937 random_;
  std::deque<CanFrame> queue_;
  long frames_ = 0;
  bool in_hook_ = false;
};

// What the tests below watch the master's commands for: SET_CAL_PAGE of the ECU page (the
// activation), and the address a SET_MTA points the next UPLOAD at.
bool asks_activation(const CanFrame& command) {
  return command.length >= 2 && command.data[0] == xcp::SET_CAL_PAGE && (command.data[1] & xcp::kPageModeEcu);
}
void note_mta(const CanFrame& command, std::uint32_t& mta) {
  if (command.length == 8 && command.data[0] == xcp::SET_MTA)
    mta = command.data[4] | (command.data[5] << 8) | (command.data[6] << 16) | (std::uint32_t(command.data[7]) << 24);
}

struct Outcome {
  int exit_status;
  std::string out, errors, progress;
};

class UploadFlow : public ::testing::Test {
 protected:
  void SetUp() override {
    pages.boot(&store, test::linear_inverse(8.0, 0x01D), kThesisTickRateHz);
    before = pages.active();
  }

  Outcome upload(const CoefficientImage& image, const Faults& faults = {}, unsigned seed = 1, bool running = false,
                 const std::uint8_t* secret = xcp::kDefaultSeedKeySecret,
                 const std::function<void(SimulatedBus&, const CanFrame&)>& before_delivery = {},
                 const std::function<void(const CanFrame&, std::deque<CanFrame>&)>& after_answer = {}) {
    xcp::XcpSlaveConfiguration configuration;
    configuration.tick_rate_hz = kThesisTickRateHz;
    configuration.store = &store;
    configuration.seed_entropy = seed;
    xcp::XcpSlave slave(pages, configuration);
    slave.set_test_running(running);
    SimulatedBus bus(slave, pages, faults, seed);
    bus.before_delivery = before_delivery;
    bus.after_answer = after_answer;
    host::XcpMasterOptions options;
    options.timeout_ms = 1;
    options.retries = 5;
    std::ostringstream out, errors, progress;
    const int status = host::upload_image(bus, options, image, secret, &progress, out, errors);
    return {status, out.str(), errors.str(), progress.str()};
  }

  bool active_is(const CoefficientImage& image) const { return test::same_bytes(pages.active(), image); }

  test::MemoryStore store;
  CalibrationPages pages;
  CoefficientImage before{};
};

TEST_F(UploadFlow, CleanBusUploadsVerifiesActivatesAndPersists) {
  const CoefficientImage image = test::linear_inverse(15.0, 0xBEEF);
  const Outcome outcome = upload(image);
  EXPECT_EQ(outcome.exit_status, 0) << outcome.errors;
  EXPECT_NE(outcome.out.find("activated: crc"), std::string::npos);
  EXPECT_NE(outcome.out.find("design_id 0x0000BEEF"), std::string::npos);
  EXPECT_TRUE(active_is(image));
  EXPECT_TRUE(test::same_bytes(store.stored, image));
}

TEST_F(UploadFlow, FaultyBusNeverActivatesAnythingButTheWholeImage) {
  const CoefficientImage image = test::linear_inverse(15.0, 0xFA17);
  const Faults faults{0.02, 0.02, 0.02, 0.01};
  int succeeded = 0;
  std::string last_failure;
  for (unsigned seed = 1; seed <= 40; ++seed) {
    pages.boot(nullptr, before, kThesisTickRateHz);
    store = test::MemoryStore();
    const Outcome outcome = upload(image, faults, seed);
    if (outcome.exit_status == 0) {
      ++succeeded;
      EXPECT_TRUE(active_is(image)) << "seed " << seed;
      EXPECT_TRUE(test::same_bytes(store.stored, image)) << "seed " << seed;
    } else {
      // Whatever went wrong, the active set is either untouched or exactly the image (the
      // activation got through but a later step - the read-back - gave up).
      EXPECT_TRUE(active_is(before) || active_is(image)) << "seed " << seed << ": " << outcome.errors;
      EXPECT_FALSE(outcome.errors.empty()) << "a failure must say what failed";
      last_failure = outcome.errors;
    }
  }
  EXPECT_GE(succeeded, 30) << "retries should carry most uploads through a few percent of faults; last failure: "
                           << last_failure;
}

// Issue 17, defect 1: CRC-32 over a sealed image's data, its CRC field and the zero tail is the
// same constant for every sealed image, so a whole-page checksum cannot tell the image that was
// sent from another valid one. Here another master's valid set lands in the staged page just
// before the checksum; the checksum step must see it, and that set must never become active.
TEST_F(UploadFlow, ChecksumStepTellsAnotherValidSetFromTheImage) {
  const CoefficientImage image = test::linear_inverse(15.0, 0xA11CE);
  const CoefficientImage other = test::linear_inverse(11.0, 0x0B0B);
  ASSERT_EQ(crc32(&image, sizeof(image)), crc32(&other, sizeof(other))) << "the CRC residue this defect is about";
  bool swapped = false;
  const Outcome outcome = upload(image, {}, 1, false, xcp::kDefaultSeedKeySecret, [&](SimulatedBus&, const CanFrame& command) {
    if (!swapped && command.length > 0 && command.data[0] == xcp::BUILD_CHECKSUM) {
      pages.staged() = other;  // another master's download, between this one's and its checksum
      swapped = true;
    }
  });
  ASSERT_TRUE(swapped);
  EXPECT_FALSE(active_is(other)) << "a set this upload did not send became active: " << outcome.errors;
  EXPECT_NE(outcome.progress.find("checksum: staged page differs"), std::string::npos) << outcome.progress;
  EXPECT_EQ(outcome.exit_status, 0) << outcome.errors;
  EXPECT_TRUE(active_is(image));
}

// Issue 17, defect 2: a node that pads every response to 8 bytes (XCP on CAN allows it): the
// tool takes an UPLOAD's length from its own request, not from the frames' DLC.
TEST_F(UploadFlow, ResponsesPaddedToEightBytesAreRead) {
  Faults padded;
  padded.pad_responses = true;
  const CoefficientImage image = test::linear_inverse(15.0, 0x9AD);
  const Outcome outcome = upload(image, padded);
  EXPECT_EQ(outcome.exit_status, 0) << outcome.errors;
  EXPECT_TRUE(active_is(image));
  EXPECT_NE(outcome.progress.find("read back: ok"), std::string::npos) << outcome.progress;
}

// A second master connects in the middle of the download: the node ends the first session with
// EV_SESSION_TERMINATED, and the first master's next command fails, saying so; it sends
// nothing more (no reconnect that would take the node back) and nothing of it is activated.
TEST_F(UploadFlow, AnotherMasterConnectingMidDownloadStopsThisOneClearly) {
  long frames_when_connected = -1;
  long frames_at_end = 0;
  const Outcome outcome = upload(test::linear_inverse(15.0, 0x51), {}, 1, false, xcp::kDefaultSeedKeySecret,
                                 [&](SimulatedBus& bus, const CanFrame&) {
                                   frames_at_end = bus.frames_sent();
                                   if (frames_when_connected < 0 && bus.frames_sent() == 150) {
                                     // Later than a command timeout after this master's CONNECT.
                                     std::this_thread::sleep_for(std::chrono::milliseconds(5));
                                     frames_when_connected = bus.frames_sent();
                                     bus.from_other_master({xcp::CONNECT, 0});
                                   }
                                 });
  ASSERT_EQ(frames_when_connected, 150);
  EXPECT_EQ(outcome.exit_status, host::kExitAnotherMaster) << outcome.errors;
  EXPECT_NE(outcome.errors.find("EV_SESSION_TERMINATED"), std::string::npos) << outcome.errors;
  EXPECT_NE(outcome.errors.find("another master connected"), std::string::npos) << outcome.errors;
  EXPECT_NE(outcome.errors.find("download"), std::string::npos) << "names the step: " << outcome.errors;
  EXPECT_LE(frames_at_end - frames_when_connected, 1) << "at most the block frame already on its way";
  EXPECT_TRUE(active_is(before));
  EXPECT_EQ(store.saves, 0);
}

// Another set activated between this upload's activation and its end (here without the node's
// event reaching this master): the final check sees it and says so.
TEST_F(UploadFlow, AnotherActivationBeforeTheEndIsReported) {
  const CoefficientImage image = test::linear_inverse(15.0, 0x61);
  const CoefficientImage other = test::linear_inverse(12.0, 0x62);
  bool activated = false, intervened = false;
  std::uint32_t mta = 0;
  const Outcome outcome = upload(image, {}, 1, false, xcp::kDefaultSeedKeySecret, [&](SimulatedBus&, const CanFrame& command) {
    if (asks_activation(command)) activated = true;
    note_mta(command, mta);
    // The read-back's first UPLOAD of the active page.
    if (activated && !intervened && command.length >= 1 && command.data[0] == xcp::UPLOAD &&
        mta == xcp::kCalibrationSegmentAddress && active_is(image)) {
      pages.staged() = other;  // another master's whole session, as far as the pages are concerned
      ActivationRequest request;
      request.tick_rate_hz = kThesisTickRateHz;
      request.store = &store;
      ASSERT_EQ(pages.activate_staged(request), Status::ok);
      pages.take_pending();
      intervened = true;
    }
  });
  ASSERT_TRUE(intervened);
  EXPECT_EQ(outcome.exit_status, host::kExitAnotherMaster) << outcome.errors;
  EXPECT_NE(outcome.errors.find("another master activated a set after this one"), std::string::npos) << outcome.errors;
  EXPECT_TRUE(active_is(other));
}

// The same, after the read-back has matched: only the final check (the node's active CRC and
// activation count, read last) can see it. Without that check this upload would exit 0.
TEST_F(UploadFlow, AnotherActivationAfterTheReadBackIsReported) {
  const CoefficientImage image = test::linear_inverse(15.0, 0x63);
  const CoefficientImage other = test::linear_inverse(12.0, 0x64);
  bool activated = false, read_back = false, intervened = false;
  std::uint32_t mta = 0;
  const Outcome outcome = upload(image, {}, 1, false, xcp::kDefaultSeedKeySecret, [&](SimulatedBus&, const CanFrame& command) {
    if (asks_activation(command)) activated = true;
    note_mta(command, mta);
    if (activated && command.length >= 1 && command.data[0] == xcp::UPLOAD && mta == xcp::kCalibrationSegmentAddress)
      read_back = true;
    // The final status read: its SET_MTA to the status block, once the read-back is under way.
    if (read_back && !intervened && command.length == 8 && command.data[0] == xcp::SET_MTA &&
        mta == xcp::kNodeStatusAddress) {
      pages.staged() = other;
      ActivationRequest request;
      request.tick_rate_hz = kThesisTickRateHz;
      request.store = &store;
      ASSERT_EQ(pages.activate_staged(request), Status::ok);
      pages.take_pending();
      intervened = true;
    }
  });
  ASSERT_TRUE(intervened);
  EXPECT_EQ(outcome.exit_status, host::kExitAnotherMaster) << outcome.errors;
  EXPECT_NE(outcome.errors.find("another master activated a set after this one"), std::string::npos) << outcome.errors;
  EXPECT_TRUE(active_is(other));
}

// XCP on CAN has no sequence numbers: a gateway that swaps two of the five frames answering one
// status-block UPLOAD hands the tool a block whose magic (first frame) is right and whose
// activation count is not (seen in the UML relay scenario: "activation 0x02000100"). The count
// read right after activating is what the final check compares against, so a shuffled read
// there made a clean upload report another master. A block is taken only when two reads agree.
TEST_F(UploadFlow, AStatusBlockShuffledOnTheWayIsReadAgain) {
  const CoefficientImage image = test::linear_inverse(15.0, 0x5A);
  bool activated = false, shuffled = false;
  std::uint32_t mta = 0;
  const auto watch = [&](SimulatedBus&, const CanFrame& command) {
    if (asks_activation(command)) activated = true;
    note_mta(command, mta);
  };
  const auto swap_two_frames = [&](const CanFrame& command, std::deque<CanFrame>& answers) {
    const std::size_t frames = (sizeof(xcp::NodeStatusBlock) + 6) / 7;  // 7 data bytes a classic frame
    if (activated && !shuffled && command.data[0] == xcp::UPLOAD && mta == xcp::kNodeStatusAddress &&
        answers.size() >= frames) {
      // Frames 3 and 4 carry bytes 14..27; the activation count is bytes 20..23.
      std::swap(answers[answers.size() - 3], answers[answers.size() - 2]);
      shuffled = true;
    }
  };
  const Outcome outcome = upload(image, {}, 1, false, xcp::kDefaultSeedKeySecret, watch, swap_two_frames);
  ASSERT_TRUE(shuffled);
  EXPECT_EQ(outcome.exit_status, 0) << outcome.errors;
  EXPECT_NE(outcome.progress.find("verify: the active set is the one sent (crc"), std::string::npos) << outcome.progress;
  EXPECT_NE(outcome.progress.find("activation 1 since the node started"), std::string::npos) << outcome.progress;
  EXPECT_TRUE(active_is(image));
}

// A stale answer taken for GET_SEED's: "positive, seed length 0" says calibration is not
// protected, so this session sends no UNLOCK, and the node stays locked. The first protected
// command is then refused as locked, and the retry reconnects (which locks again). The restore
// must unlock with the caller's key. It had no key to unlock with, because the master kept the
// key only after an UNLOCK it had sent: every retry was refused as locked (can_uml_two_masters,
// once: master A's late frames answered master B's GET_SEED as "not protected").
TEST_F(UploadFlow, AStaleNotProtectedAnswerToGetSeedIsUnlockedOnTheRetry) {
  const CoefficientImage image = test::linear_inverse(15.0, 0x5EED);
  bool replaced = false;
  const auto stale_seed_answer = [&](const CanFrame& command, std::deque<CanFrame>& answers) {
    if (!replaced && command.data[0] == xcp::GET_SEED && !answers.empty()) {
      CanFrame& answer = answers.back();
      answer.length = 2;
      answer.data[0] = 0xFF;  // positive response
      answer.data[1] = 0;     // seed length 0: "not protected"
      replaced = true;
    }
  };
  const Outcome outcome = upload(image, {}, 1, false, xcp::kDefaultSeedKeySecret, {}, stale_seed_answer);
  ASSERT_TRUE(replaced);
  EXPECT_EQ(outcome.exit_status, 0) << outcome.errors;
  EXPECT_TRUE(active_is(image));
}

TEST_F(UploadFlow, CleanUploadEndsByCheckingTheActiveSetIsItsOwn) {
  const Outcome outcome = upload(test::linear_inverse(15.0, 0x71));
  EXPECT_EQ(outcome.exit_status, 0) << outcome.errors;
  EXPECT_NE(outcome.progress.find("verify: the active set is the one sent"), std::string::npos) << outcome.progress;
}

TEST_F(UploadFlow, NodeDyingMidDownloadLeavesThePreviousSet) {
  const Outcome outcome = upload(test::linear_inverse(15.0, 2), Faults{0, 0, 0, 0, 200});
  EXPECT_EQ(outcome.exit_status, host::kExitNoResponse);
  EXPECT_NE(outcome.errors.find("download"), std::string::npos) << outcome.errors;
  EXPECT_NE(outcome.errors.find("no response"), std::string::npos) << outcome.errors;
  EXPECT_TRUE(active_is(before));
  EXPECT_EQ(store.saves, 0);
}

TEST_F(UploadFlow, WrongSecretIsReportedAsARefusedKey) {
  const std::uint8_t wrong[16] = {'n', 'o', 't', '-', 't', 'h', 'e', '-', 'l', 'a', 'b', 's', 'k', 'e', 'y', '!'};
  const Outcome outcome = upload(test::linear_inverse(15.0, 3), {}, 1, false, wrong);
  EXPECT_EQ(outcome.exit_status, host::kExitRefused);
  EXPECT_NE(outcome.errors.find("key was refused"), std::string::npos) << outcome.errors;
  EXPECT_TRUE(active_is(before));
}

TEST_F(UploadFlow, NodeRefusesDamagedImagesAndSaysWhy) {
  CoefficientImage wrong_crc = test::linear_inverse(15.0, 4);
  wrong_crc.crc32 ^= 0x80;
  Outcome outcome = upload(wrong_crc);
  EXPECT_EQ(outcome.exit_status, host::kExitRefused);
  EXPECT_NE(outcome.errors.find("CRC mismatch"), std::string::npos) << outcome.errors;
  EXPECT_TRUE(active_is(before));

  CoefficientImage wrong_layout = test::linear_inverse(15.0, 5);
  wrong_layout.layout_version = 9;
  seal_coefficient_image(wrong_layout);
  outcome = upload(wrong_layout);
  EXPECT_EQ(outcome.exit_status, host::kExitRefused);
  EXPECT_NE(outcome.errors.find("unsupported layout version"), std::string::npos) << outcome.errors;
  EXPECT_TRUE(active_is(before));
  EXPECT_EQ(store.saves, 0);
}

TEST_F(UploadFlow, RunningTestRefusesAPlainSetAndTakesABumplessOne) {
  Outcome outcome = upload(test::linear_inverse(15.0, 6), {}, 1, true);
  EXPECT_EQ(outcome.exit_status, host::kExitRefused);
  EXPECT_NE(outcome.errors.find("refused while a test is running"), std::string::npos) << outcome.errors;
  EXPECT_TRUE(active_is(before));
  const CoefficientImage bumpless = test::linear_inverse(15.0, 7, kFlagBumpless);
  outcome = upload(bumpless, {}, 1, true);
  EXPECT_EQ(outcome.exit_status, 0) << outcome.errors;
  EXPECT_TRUE(active_is(bumpless));
}

}  // namespace
}  // namespace rths
