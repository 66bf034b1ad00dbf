// The XCP slave's command handler, driven packet by packet (no CAN): the specification's
// responses and error codes, the lock, block downloads, the activation rules.
#include <gtest/gtest.h>

#include <vector>

#include "firmware/core/crc32.hpp"
#include "firmware/xcp/xcp_slave.hpp"
#include "tests/can/test_images.hpp"

namespace rths {
namespace {

using namespace rths::xcp;
using Bytes = std::vector<std::uint8_t>;

void put_le32(Bytes& bytes, std::uint32_t value) {
  for (int i = 0; i < 4; ++i) bytes.push_back(std::uint8_t(value >> (8 * i)));
}
std::uint32_t le32(const std::uint8_t* b) { return b[0] | (b[1] << 8) | (b[2] << 16) | (std::uint32_t(b[3]) << 24); }

class XcpSlaveTest : public ::testing::Test {
 protected:
  XcpSlaveTest() {
    pages.boot(&store, make_inner_loop_only_image(kThesisTickRateHz), kThesisTickRateHz);
    configuration.tick_rate_hz = kThesisTickRateHz;
    configuration.store = &store;
    configuration.seed_entropy = 1234;
    slave = std::make_unique<XcpSlave>(pages, configuration);
  }

  // Sends one packet; returns every response packet's bytes.
  std::vector<Bytes> all(const Bytes& packet) {
    const int n = slave->handle(packet.data(), packet.size());
    std::vector<Bytes> responses;
    for (int i = 0; i < n; ++i) {
      const XcpPacket& r = slave->response(i);
      EXPECT_LE(r.length, 8);
      responses.emplace_back(r.data, r.data + r.length);
    }
    return responses;
  }
  Bytes one(const Bytes& packet) {
    const std::vector<Bytes> responses = all(packet);
    EXPECT_EQ(responses.size(), 1u) << "command 0x" << std::hex << int(packet[0]);
    return responses.empty() ? Bytes{} : responses[0];
  }
  void connect_and_unlock() {
    ASSERT_EQ(one({CONNECT, 0})[0], kPidResponse);
    const Bytes seed = one({GET_SEED, 0, kResourceCalibrationPaging});
    ASSERT_EQ(seed.size(), 6u);
    Bytes unlock{UNLOCK, 4};
    put_le32(unlock, key_from_seed(le32(&seed[2]), kDefaultSeedKeySecret));
    ASSERT_EQ(one(unlock), (Bytes{kPidResponse, 0}));
  }
  void set_mta(std::uint32_t address) {
    Bytes command{SET_MTA, 0, 0, 0};
    put_le32(command, address);
    ASSERT_EQ(one(command), Bytes{kPidResponse});
  }
  // Writes an image to the staged page in 252-byte blocks as the host tool does.
  void download_image(const CoefficientImage& image) {
    ASSERT_EQ(one({SET_CAL_PAGE, kPageModeXcp, 0, kStagedPage}), Bytes{kPidResponse});
    const auto* bytes = reinterpret_cast<const std::uint8_t*>(&image);
    for (std::size_t offset = 0; offset < sizeof(image); offset += 252) {
      const std::size_t block = std::min<std::size_t>(252, sizeof(image) - offset);
      set_mta(kCalibrationSegmentAddress + std::uint32_t(offset));
      for (std::size_t sent = 0; sent < block; sent += 6) {
        Bytes command{std::uint8_t(sent == 0 ? DOWNLOAD : DOWNLOAD_NEXT), std::uint8_t(block - sent)};
        command.insert(command.end(), bytes + offset + sent, bytes + offset + std::min(block, sent + 6));
        const std::vector<Bytes> responses = all(command);
        if (sent + 6 < block) {
          ASSERT_TRUE(responses.empty()) << "a block's inner frames are not answered";
        } else {
          ASSERT_EQ(responses, std::vector<Bytes>{Bytes{kPidResponse}});
        }
      }
    }
  }

  test::MemoryStore store;
  CalibrationPages pages;
  XcpSlaveConfiguration configuration;
  std::unique_ptr<XcpSlave> slave;
};

TEST_F(XcpSlaveTest, AnswersOnlyConnectUntilConnected) {
  EXPECT_TRUE(all({GET_STATUS}).empty());
  EXPECT_TRUE(all({SYNCH}).empty());
  // RES, CAL/PAG, slave block mode + optional info, MAX_CTO 8, MAX_DTO 8 (LE), versions 1 and 1.
  EXPECT_EQ(one({CONNECT, 0}), (Bytes{0xFF, 0x01, 0xC0, 0x08, 0x08, 0x00, 0x01, 0x01}));
  EXPECT_EQ(one({GET_STATUS}), (Bytes{0xFF, 0x00, kResourceCalibrationPaging, 0, 0, 0}));
  EXPECT_EQ(one({DISCONNECT}), Bytes{0xFF});
  EXPECT_TRUE(all({GET_STATUS}).empty());
}

TEST_F(XcpSlaveTest, StandardErrorsForUnknownMalformedAndSynch) {
  one({CONNECT, 0});
  EXPECT_EQ(one({SYNCH}), (Bytes{kPidError, ERR_CMD_SYNCH}));
  EXPECT_EQ(one({MODIFY_BITS, 0, 0, 0}), (Bytes{kPidError, ERR_CMD_UNKNOWN}));
  EXPECT_EQ(one({0x10}), (Bytes{kPidError, ERR_CMD_UNKNOWN}));
  EXPECT_EQ(one({SET_MTA, 0, 0}), (Bytes{kPidError, ERR_CMD_SYNTAX}));
  EXPECT_EQ(one({SET_MTA, 0, 0, 1, 0, 0, 1, 0}), (Bytes{kPidError, ERR_OUT_OF_RANGE})) << "address extension 1";
  EXPECT_EQ(one({CONNECT, 7}), (Bytes{kPidError, ERR_CMD_SYNTAX}));
}

TEST_F(XcpSlaveTest, CommModeInfoOffersMasterBlockMode) {
  one({CONNECT, 0});
  const Bytes info = one({GET_COMM_MODE_INFO});
  ASSERT_EQ(info.size(), 8u);
  EXPECT_EQ(info[2] & kCommModeMasterBlockMode, kCommModeMasterBlockMode);
  EXPECT_EQ(info[4], 42);  // MAX_BS
}

TEST_F(XcpSlaveTest, CalibrationIsLockedUntilTheRightKey) {
  one({CONNECT, 0});
  one({SET_CAL_PAGE, kPageModeXcp, 0, kStagedPage});
  set_mta(kCalibrationSegmentAddress);
  EXPECT_EQ(one({DOWNLOAD, 2, 1, 2}), (Bytes{kPidError, ERR_ACCESS_LOCKED}));
  EXPECT_EQ(one({SET_CAL_PAGE, kPageModeEcu, 0, kStagedPage}), (Bytes{kPidError, ERR_ACCESS_LOCKED}));
  EXPECT_EQ(one({UNLOCK, 4, 1, 2, 3, 4}), (Bytes{kPidError, ERR_SEQUENCE})) << "UNLOCK before GET_SEED";

  // The key is CRC-32 over the secret followed by the seed (computed here over one buffer).
  const Bytes seed = one({GET_SEED, 0, kResourceCalibrationPaging});
  ASSERT_EQ(seed.size(), 6u);
  ASSERT_EQ(seed[1], 4);
  std::uint8_t message[20];
  std::memcpy(message, kDefaultSeedKeySecret, 16);
  std::memcpy(message + 16, &seed[2], 4);
  Bytes unlock{UNLOCK, 4};
  put_le32(unlock, crc32(message, sizeof(message)));
  EXPECT_EQ(one(unlock), (Bytes{kPidResponse, 0}));
  EXPECT_FALSE(slave->calibration_locked());
  EXPECT_EQ(one({GET_SEED, 0, kResourceCalibrationPaging}), (Bytes{kPidResponse, 0})) << "unprotected: seed length 0";
}

TEST_F(XcpSlaveTest, WrongKeyLocksAndDisconnects) {
  one({CONNECT, 0});
  const Bytes seed = one({GET_SEED, 0, kResourceCalibrationPaging});
  Bytes unlock{UNLOCK, 4};
  put_le32(unlock, key_from_seed(le32(&seed[2]), kDefaultSeedKeySecret) ^ 1u);
  EXPECT_EQ(one(unlock), (Bytes{kPidError, ERR_ACCESS_LOCKED}));
  EXPECT_FALSE(slave->connected());
  EXPECT_TRUE(all({GET_STATUS}).empty());
  one({CONNECT, 0});
  EXPECT_TRUE(slave->calibration_locked());
  EXPECT_EQ(one({GET_SEED, 0, kResourceDaq}), (Bytes{kPidError, ERR_OUT_OF_RANGE})) << "only CAL/PAG is a resource here";
}

// Issue 17, defect 3: the page commands belong to the CAL/PAG resource, so they are refused
// while it is locked (the XCP page stays where it was), not only the writes.
TEST_F(XcpSlaveTest, PageCommandsAreRefusedWhileCalibrationIsLocked) {
  one({CONNECT, 0});
  ASSERT_TRUE(slave->calibration_locked());
  EXPECT_EQ(one({GET_CAL_PAGE, kPageModeXcp, 0}), (Bytes{kPidError, ERR_ACCESS_LOCKED}));
  EXPECT_EQ(one({GET_CAL_PAGE, kPageModeEcu, 0}), (Bytes{kPidError, ERR_ACCESS_LOCKED}));
  EXPECT_EQ(one({SET_CAL_PAGE, kPageModeXcp, 0, kStagedPage}), (Bytes{kPidError, ERR_ACCESS_LOCKED}));
  EXPECT_EQ(slave->xcp_page(), kActivePage) << "a refused SET_CAL_PAGE changes nothing";
  EXPECT_EQ(one({SET_CAL_PAGE, kPageModeEcu | kPageModeXcp, 0, kActivePage}), (Bytes{kPidError, ERR_ACCESS_LOCKED}));
  // After UNLOCK the same commands are answered.
  const Bytes seed = one({GET_SEED, 0, kResourceCalibrationPaging});
  Bytes unlock{UNLOCK, 4};
  put_le32(unlock, key_from_seed(le32(&seed[2]), kDefaultSeedKeySecret));
  ASSERT_EQ(one(unlock), (Bytes{kPidResponse, 0}));
  EXPECT_EQ(one({SET_CAL_PAGE, kPageModeXcp, 0, kStagedPage}), Bytes{kPidResponse});
  EXPECT_EQ(one({GET_CAL_PAGE, kPageModeXcp, 0}), (Bytes{kPidResponse, 0, 0, kStagedPage}));
}

// Issue 17, defect 4: MAX_BS 42 frames of 6 data bytes cap a block at 252 bytes; a DOWNLOAD
// announcing more is out of range (before, 253..255 were taken).
TEST_F(XcpSlaveTest, DownloadAnnouncingMoreThanOneBlockIsRefused) {
  connect_and_unlock();
  one({SET_CAL_PAGE, kPageModeXcp, 0, kStagedPage});
  const std::uint32_t largest = 6u * configuration.max_block_size;
  ASSERT_EQ(largest, 252u);
  for (const std::uint32_t n : {253u, 254u, 255u}) {
    set_mta(kCalibrationSegmentAddress);
    EXPECT_EQ(one({DOWNLOAD, std::uint8_t(n), 1, 2, 3, 4, 5, 6}), (Bytes{kPidError, ERR_OUT_OF_RANGE})) << "n = " << n;
  }
  set_mta(kCalibrationSegmentAddress);
  EXPECT_TRUE(all({DOWNLOAD, std::uint8_t(largest), 1, 2, 3, 4, 5, 6}).empty()) << "a full block is taken";
}

// A master that vanishes does not leave the node connected and unlocked: after the inactivity
// timeout the slave locks, disconnects and says so with EV_SESSION_TERMINATED.
TEST_F(XcpSlaveTest, IdleSessionEndsLockedAfterTheTimeout) {
  configuration.session_timeout_ms = 1000;
  slave = std::make_unique<XcpSlave>(pages, configuration);
  const std::uint32_t start = 0xFFFFFE00u;  // the millisecond count wraps during this test
  EXPECT_EQ(slave->clock(start), 0);
  connect_and_unlock();
  EXPECT_EQ(slave->clock(start + 999), 0) << "not yet idle for 1000 ms";
  one({GET_STATUS});  // activity at start + 999
  EXPECT_EQ(slave->clock(start + 1998), 0);
  EXPECT_TRUE(slave->connected());
  EXPECT_FALSE(slave->calibration_locked());
  ASSERT_EQ(slave->clock(start + 1999), 1) << "1000 ms after the last command";
  EXPECT_EQ(Bytes(slave->response(0).data, slave->response(0).data + slave->response(0).length),
            (Bytes{kPidEvent, kEventSessionTerminated}));
  EXPECT_FALSE(slave->connected());
  EXPECT_TRUE(slave->calibration_locked());
  EXPECT_EQ(slave->clock(start + 5000), 0) << "one event, not one a poll";
  EXPECT_TRUE(all({GET_STATUS}).empty()) << "disconnected: only CONNECT is answered";
  one({CONNECT, 0});
  EXPECT_TRUE(slave->calibration_locked());
  EXPECT_EQ(slave->sessions_timed_out(), 1u);
}

TEST_F(XcpSlaveTest, WithoutATimeoutSessionsLast) {
  connect_and_unlock();
  EXPECT_EQ(slave->clock(0x7FFFFFFFu), 0);
  EXPECT_TRUE(slave->connected());
}

// A CONNECT during a session: answered positively (the protocol's state machine), after the
// event that tells the old session's master it has ended; the new session starts locked, on
// page 0, so the old master's next calibration command fails with ERR_ACCESS_LOCKED.
TEST_F(XcpSlaveTest, ConnectDuringASessionEndsItAndSaysSo) {
  connect_and_unlock();
  one({SET_CAL_PAGE, kPageModeXcp, 0, kStagedPage});
  set_mta(kCalibrationSegmentAddress);
  EXPECT_TRUE(all({DOWNLOAD, 12, 1, 2, 3, 4, 5, 6}).empty()) << "a block under way";
  const std::vector<Bytes> answer = all({CONNECT, 0});
  ASSERT_EQ(answer.size(), 2u);
  EXPECT_EQ(answer[0], (Bytes{kPidEvent, kEventSessionTerminated}));
  EXPECT_EQ(answer[1], (Bytes{0xFF, 0x01, 0xC0, 0x08, 0x08, 0x00, 0x01, 0x01}));
  EXPECT_TRUE(slave->connected());
  EXPECT_TRUE(slave->calibration_locked());
  EXPECT_EQ(slave->xcp_page(), kActivePage);
  EXPECT_EQ(one({DOWNLOAD_NEXT, 6, 1, 2, 3, 4, 5, 6}), (Bytes{kPidError, ERR_SEQUENCE})) << "the old block is gone";
  EXPECT_EQ(one({DOWNLOAD, 2, 1, 2}), (Bytes{kPidError, ERR_ACCESS_LOCKED}));
  EXPECT_EQ(one({CONNECT, 5}), (Bytes{kPidError, ERR_CMD_SYNTAX})) << "a malformed CONNECT ends nothing";
  EXPECT_TRUE(slave->connected());
  EXPECT_EQ(slave->sessions_taken_over(), 1u);
  EXPECT_EQ(slave->sessions_timed_out(), 0u);
}

TEST_F(XcpSlaveTest, SeedsDifferBetweenRequests) {
  one({CONNECT, 0});
  const Bytes first = one({GET_SEED, 0, kResourceCalibrationPaging});
  const Bytes second = one({GET_SEED, 0, kResourceCalibrationPaging});
  EXPECT_NE(first, second);
}

TEST_F(XcpSlaveTest, BlockDownloadFillsTheStagedPageAndChecksumMatches) {
  connect_and_unlock();
  const CoefficientImage image = test::linear_inverse(15.0, 0xD00D);
  download_image(image);
  EXPECT_TRUE(test::same_bytes(pages.staged(), image));
  set_mta(kCalibrationSegmentAddress);
  Bytes checksum{BUILD_CHECKSUM, 0, 0, 0};
  put_le32(checksum, sizeof(image));
  const Bytes r = one(checksum);
  ASSERT_EQ(r.size(), 8u);
  EXPECT_EQ(r[1], kChecksumCrc32);
  EXPECT_EQ(le32(&r[4]), crc32(&image, sizeof(image)));
  EXPECT_FALSE(test::same_bytes(pages.active(), image)) << "a download alone activates nothing";
}

TEST_F(XcpSlaveTest, BlockSequenceErrorsVoidTheBlock) {
  connect_and_unlock();
  one({SET_CAL_PAGE, kPageModeXcp, 0, kStagedPage});
  EXPECT_EQ(one({DOWNLOAD_NEXT, 6, 1, 2, 3, 4, 5, 6}), (Bytes{kPidError, ERR_SEQUENCE})) << "no block under way";
  // The rest of a block whose DOWNLOAD was lost: one error for the run, not one a frame (a
  // flood of late errors would answer the master's next commands for it).
  EXPECT_TRUE(all({DOWNLOAD_NEXT, 6, 1, 2, 3, 4, 5, 6}).empty()) << "one error a run of orphan frames";
  set_mta(kCalibrationSegmentAddress);
  EXPECT_TRUE(all({DOWNLOAD, 18, 1, 2, 3, 4, 5, 6}).empty());
  // A lost frame: the master says 6 remain, the slave expects 12; byte 2 is the expected count.
  EXPECT_EQ(one({DOWNLOAD_NEXT, 6, 1, 2, 3, 4, 5, 6}), (Bytes{kPidError, ERR_SEQUENCE, 12}));
  EXPECT_TRUE(all({DOWNLOAD_NEXT, 6, 1, 2, 3, 4, 5, 6}).empty()) << "one error a broken block, the rest is ignored";
  // Any other command abandons a block.
  set_mta(kCalibrationSegmentAddress);
  EXPECT_TRUE(all({DOWNLOAD, 12, 1, 2, 3, 4, 5, 6}).empty());
  one({GET_STATUS});
  EXPECT_EQ(one({DOWNLOAD_NEXT, 6, 1, 2, 3, 4, 5, 6}), (Bytes{kPidError, ERR_SEQUENCE}));
  EXPECT_EQ(one({DOWNLOAD, 3, 1, 2}), (Bytes{kPidError, ERR_CMD_SYNTAX})) << "fewer data bytes than announced";
}

TEST_F(XcpSlaveTest, MemoryMapRangesAndProtection) {
  connect_and_unlock();
  set_mta(kCalibrationSegmentAddress);
  EXPECT_EQ(one({DOWNLOAD, 2, 1, 2}), (Bytes{kPidError, ERR_WRITE_PROTECTED})) << "XCP page 0 (active) after CONNECT";
  one({SET_CAL_PAGE, kPageModeXcp, 0, kStagedPage});
  set_mta(kCalibrationSegmentAddress + kCalibrationSegmentSize - 2);
  EXPECT_EQ(one({DOWNLOAD, 3, 1, 2, 3}), (Bytes{kPidError, ERR_OUT_OF_RANGE})) << "past the segment's end";
  EXPECT_EQ(one({DOWNLOAD, 2, 7, 9}), Bytes{kPidResponse});
  EXPECT_EQ(reinterpret_cast<const std::uint8_t*>(&pages.staged())[kCalibrationSegmentSize - 1], 9);
  set_mta(0x12345678);
  EXPECT_EQ(one({UPLOAD, 1}), (Bytes{kPidError, ERR_OUT_OF_RANGE}));
  set_mta(kNodeStatusAddress);
  EXPECT_EQ(one({DOWNLOAD, 1, 0}), (Bytes{kPidError, ERR_WRITE_PROTECTED}));
  set_mta(kCalibrationSegmentAddress);
  Bytes checksum{BUILD_CHECKSUM, 0, 0, 0};
  put_le32(checksum, kCalibrationSegmentSize + 1);
  const Bytes r = one(checksum);
  ASSERT_EQ(r.size(), 8u);
  EXPECT_EQ(r[1], ERR_OUT_OF_RANGE);
  EXPECT_EQ(le32(&r[4]), kCalibrationSegmentSize) << "the largest block allowed at the MTA";
}

TEST_F(XcpSlaveTest, UploadInSlaveBlockModeAndShortUpload) {
  one({CONNECT, 0});
  set_mta(kCalibrationSegmentAddress);
  const std::vector<Bytes> packets = all({UPLOAD, 20});
  ASSERT_EQ(packets.size(), 3u);
  EXPECT_EQ(packets[0].size(), 8u);
  EXPECT_EQ(packets[2].size(), 7u);
  const auto* active = reinterpret_cast<const std::uint8_t*>(&pages.active());
  Bytes data;
  for (const Bytes& p : packets) {
    EXPECT_EQ(p[0], kPidResponse);
    data.insert(data.end(), p.begin() + 1, p.end());
  }
  EXPECT_EQ(data, Bytes(active, active + 20));
  const Bytes magic = one({SHORT_UPLOAD, 4, 0, 0, 0x00, 0x00, 0x02, 0x00});  // 0x00020000
  EXPECT_EQ(le32(&magic[1]), kNodeStatusMagic);
  EXPECT_EQ(one({SHORT_UPLOAD, 8, 0, 0, 0, 0, 2, 0}), (Bytes{kPidError, ERR_OUT_OF_RANGE})) << "at most 7 bytes";
}

TEST_F(XcpSlaveTest, GetIdGivesTextThroughTheMta) {
  one({CONNECT, 0});
  const Bytes r = one({GET_ID, kIdAsamMc2FileName});
  ASSERT_EQ(r.size(), 8u);
  const std::uint32_t length = le32(&r[4]);
  ASSERT_EQ(length, 17u);
  std::string text;
  for (const Bytes& p : all({UPLOAD, std::uint8_t(length)})) text.append(p.begin() + 1, p.end());
  EXPECT_EQ(text, "rths_coefficients");
  EXPECT_EQ(le32(&one({GET_ID, 0x55})[4]), 0u) << "unknown type: length 0";
}

TEST_F(XcpSlaveTest, CalPageModesSegmentsAndPages) {
  connect_and_unlock();
  EXPECT_EQ(one({GET_CAL_PAGE, kPageModeXcp, 0}), (Bytes{0xFF, 0, 0, kActivePage}));
  EXPECT_EQ(one({SET_CAL_PAGE, kPageModeXcp, 0, kStagedPage}), Bytes{0xFF});
  EXPECT_EQ(one({GET_CAL_PAGE, kPageModeXcp, 0}), (Bytes{0xFF, 0, 0, kStagedPage}));
  EXPECT_EQ(one({GET_CAL_PAGE, kPageModeEcu, 0}), (Bytes{0xFF, 0, 0, kActivePage}));
  EXPECT_EQ(one({GET_CAL_PAGE, 0x03, 0}), (Bytes{kPidError, ERR_MODE_NOT_VALID}));
  EXPECT_EQ(one({GET_CAL_PAGE, kPageModeXcp, 1}), (Bytes{kPidError, ERR_SEGMENT_NOT_VALID}));
  EXPECT_EQ(one({SET_CAL_PAGE, kPageModeXcp, 0, 2}), (Bytes{kPidError, ERR_PAGE_NOT_VALID}));
  EXPECT_EQ(one({SET_CAL_PAGE, 0x40, 0, 0}), (Bytes{kPidError, ERR_MODE_NOT_VALID}));
  EXPECT_EQ(one({SET_CAL_PAGE, kPageModeXcp, 3, 0}), (Bytes{kPidError, ERR_SEGMENT_NOT_VALID}));
}

TEST_F(XcpSlaveTest, ActivationOfAValidSetPublishesAndPersists) {
  connect_and_unlock();
  const CoefficientImage image = test::linear_inverse(15.0, 0xABCD);
  download_image(image);
  EXPECT_EQ(one({SET_CAL_PAGE, kPageModeEcu, 0, kStagedPage}), Bytes{kPidResponse});
  EXPECT_TRUE(test::same_bytes(pages.active(), image));
  EXPECT_EQ(store.saves, 1);
  EXPECT_TRUE(test::same_bytes(store.stored, image));
  ASSERT_NE(pages.take_pending(), nullptr);
  // The status block reports it.
  const Bytes crc = one({SHORT_UPLOAD, 4, 0, 0, 0x04, 0x00, 0x02, 0x00});
  EXPECT_EQ(le32(&crc[1]), image.crc32);
}

// Every refusal leaves the active set and the store as they were and says why in byte 2.
TEST_F(XcpSlaveTest, RefusedActivationsChangeNothing) {
  connect_and_unlock();
  const CoefficientImage before = pages.active();
  auto expect_refused = [&](const CoefficientImage& staged, std::uint8_t error, Status why) {
    download_image(staged);
    EXPECT_EQ(one({SET_CAL_PAGE, kPageModeEcu, 0, kStagedPage}), (Bytes{kPidError, error, std::uint8_t(why)}))
        << describe(why);
    EXPECT_TRUE(test::same_bytes(pages.active(), before));
    EXPECT_EQ(store.saves, 0);
    EXPECT_EQ(pages.take_pending(), nullptr);
  };
  CoefficientImage wrong_crc = test::linear_inverse(15.0, 1);
  wrong_crc.crc32 ^= 0x1;
  expect_refused(wrong_crc, ERR_PAGE_NOT_VALID, Status::bad_crc);
  CoefficientImage wrong_layout = test::linear_inverse(15.0, 2);
  wrong_layout.layout_version = kCoefficientLayoutVersion + 1;  // made for a newer firmware
  seal_coefficient_image(wrong_layout);
  expect_refused(wrong_layout, ERR_PAGE_NOT_VALID, Status::bad_layout_version);
  CoefficientImage unstable = test::linear_inverse(15.0, 3);
  unstable.controller_order = 1;
  unstable.a[0][0] = 1.5;
  seal_coefficient_image(unstable);
  expect_refused(unstable, ERR_PAGE_NOT_VALID, Status::unstable_controller);
  CoefficientImage unknown_flag = test::linear_inverse(15.0, 4, 0x80);
  expect_refused(unknown_flag, ERR_PAGE_NOT_VALID, Status::bad_dimension);

  slave->set_test_running(true);
  expect_refused(test::linear_inverse(15.0, 5), ERR_ACCESS_DENIED, Status::refused_while_running);
  slave->set_test_running(false);
  store.fail = true;
  expect_refused(test::linear_inverse(15.0, 6), ERR_GENERIC, Status::store_failed);
}

TEST_F(XcpSlaveTest, WhileRunningOnlyBumplessSetsAndOneAtATime) {
  connect_and_unlock();
  slave->set_test_running(true);
  const CoefficientImage first = test::linear_inverse(12.0, 7, kFlagBumpless);
  download_image(first);
  EXPECT_EQ(one({SET_CAL_PAGE, kPageModeEcu, 0, kStagedPage}), Bytes{kPidResponse});
  const CoefficientImage second = test::linear_inverse(13.0, 8, kFlagBumpless);
  download_image(second);
  EXPECT_EQ(one({SET_CAL_PAGE, kPageModeEcu, 0, kStagedPage}),
            (Bytes{kPidError, ERR_CMD_BUSY, std::uint8_t(Status::activation_pending)}))
      << "the tick has not taken the first yet";
  const CoefficientImage* taken = pages.take_pending();
  ASSERT_NE(taken, nullptr);
  EXPECT_TRUE(test::same_bytes(*taken, first));
  EXPECT_EQ(one({SET_CAL_PAGE, kPageModeEcu, 0, kStagedPage}), Bytes{kPidResponse});
  EXPECT_TRUE(test::same_bytes(pages.active(), second));
}

}  // namespace
}  // namespace rths
