// Bit counts of classic CAN frames and the candump log reader; error-frame decoding.
#include <gtest/gtest.h>

#include <linux/can/error.h>

#include <random>
#include <sstream>

#include "drivers/can/can_error_frame.hpp"
#include "host-tools/upload/can_bus_time.hpp"

namespace rths {
namespace {

// Unstuffed: 1 SOF + 11 id + RTR + IDE + r0 + 4 DLC + 8n data + 15 CRC + 13 tail = 47 + 8n;
// stuff bits can only come from the 34 + 8n bits before the tail, at most one per 4 after the
// first 5 (the stuff bit begins the next run): (34 + 8n - 1) / 4.
TEST(CanFrameBits, EightByteFramesLieBetween111And135) {
  std::mt19937 random(7);
  for (int trial = 0; trial < 2000; ++trial) {
    CanFrame frame;
    frame.id = random() & 0x7FF;
    frame.length = std::uint8_t(random() % 9);
    for (int i = 0; i < frame.length; ++i) frame.data[i] = std::uint8_t(random());
    const int bits = host::can_frame_bits(frame);
    const int stuff = host::can_frame_stuff_bits(frame);
    EXPECT_EQ(bits, 47 + 8 * frame.length + stuff);
    EXPECT_LE(stuff, (34 + 8 * frame.length - 1) / 4);
    if (frame.length == 8) {
      EXPECT_GE(bits, 111);
      EXPECT_LE(bits, 135);
    }
  }
}

TEST(CanFrameBits, RunsOfEqualBitsAreStuffed) {
  // Identifier 0 and zero data: SOF, the identifier, RTR, IDE and r0 are 15 dominant bits in
  // a row, so at least three stuff bits come before the DLC.
  CanFrame zeros;
  zeros.length = 8;
  EXPECT_GE(host::can_frame_stuff_bits(zeros), 3 + 12);  // and the 64 zero data bits: 64 / 4 more
  CanFrame alternating;
  alternating.id = 0x555;
  alternating.length = 8;
  for (auto& byte : alternating.data) byte = 0x55;
  EXPECT_LE(host::can_frame_stuff_bits(alternating), 4) << "only the DLC and CRC can make runs";
  CanFrame extended;
  extended.extended = true;
  extended.id = 0x1ABCDEF;
  extended.length = 8;
  EXPECT_EQ(host::can_frame_bits(extended), 67 + 64 + host::can_frame_stuff_bits(extended));
}

TEST(CandumpLog, ReadsLinesAndNamesBadOnes) {
  std::istringstream log("(1700000000.000100) vcan0 7F0#FF00\n(1700000000.000300) vcan0 7F1#FF01C0080800 0101\n");
  // The second line has a space inside its data: the reader takes the first field only.
  const auto frames = host::read_candump_log(log, "log");
  ASSERT_EQ(frames.size(), 2u);
  EXPECT_EQ(frames[0].frame.id, 0x7F0u);
  EXPECT_EQ(frames[0].frame.length, 2);
  EXPECT_EQ(frames[0].frame.data[0], 0xFF);
  EXPECT_EQ(frames[1].frame.length, 6);
  std::istringstream bad("(1.0) vcan0 12#00\n");
  try {
    host::read_candump_log(bad, "bad.log");
    FAIL() << "a 2-digit identifier was accepted";
  } catch (const std::runtime_error& error) {
    EXPECT_NE(std::string(error.what()).find("bad.log:1"), std::string::npos);
  }
}

TEST(CanErrorFrame, BusOffPassiveAndRestart) {
  CanFrame frame;
  frame.length = 8;
  CanErrorReport report = decode_can_error_frame(CAN_ERR_BUSOFF, frame);
  EXPECT_TRUE(report.bus_off);
  EXPECT_TRUE(report.state_changed);
  EXPECT_EQ(report.state_change_to, CanBusState::bus_off);
  EXPECT_NE(describe_can_error(report).find("bus-off"), std::string::npos);

  frame.data[1] = CAN_ERR_CRTL_TX_PASSIVE;
  frame.data[6] = 130;
  frame.data[7] = 5;
  report = decode_can_error_frame(CAN_ERR_CRTL | CAN_ERR_CNT, frame);
  EXPECT_EQ(report.state_change_to, CanBusState::error_passive);
  EXPECT_EQ(report.transmit_error_count, 130);
  EXPECT_EQ(report.receive_error_count, 5);

  frame.data[1] = CAN_ERR_CRTL_RX_OVERFLOW;
  report = decode_can_error_frame(CAN_ERR_CRTL, frame);
  EXPECT_TRUE(report.receive_overflow);
  EXPECT_FALSE(report.state_changed);

  report = decode_can_error_frame(CAN_ERR_RESTARTED, CanFrame{});
  EXPECT_TRUE(report.restarted);
  EXPECT_EQ(report.state_change_to, CanBusState::error_active);

  report = decode_can_error_frame(CAN_ERR_ACK, CanFrame{});
  EXPECT_TRUE(report.no_ack);
  EXPECT_FALSE(report.state_changed);
}


// CAN FD (ISO 11898-1:2015), base format: SOF, 11 id, RRS, IDE, FDF, res, BRS, ESI, 4 DLC, 8n
// data (dynamically stuffed), then the stuff count (4) and CRC-17 (n <= 16) or CRC-21 with 6 or
// 7 fixed stuff bits, and the 13-bit tail: 62 + 8n bits (n <= 16) or 67 + 8n, plus dynamic
// stuff bits, at most one per 4 bits after the first 5 of the 22 + 8n stuffed ones.
TEST(CanFrameBits, CanFdFramesHaveTheirFormatsLength) {
  std::mt19937 random(11);
  const int lengths[] = {0, 1, 8, 12, 16, 20, 24, 32, 48, 64};
  for (int trial = 0; trial < 2000; ++trial) {
    CanFrame frame;
    frame.fd = true;
    frame.id = random() & 0x7FF;
    frame.length = std::uint8_t(lengths[random() % 10]);
    for (int i = 0; i < frame.length; ++i) frame.data[i] = std::uint8_t(random());
    const host::CanFrameBits bits = host::count_can_frame_bits(frame);
    const int format = frame.length <= 16 ? 62 + 8 * frame.length : 67 + 8 * frame.length;
    EXPECT_EQ(bits.total(), format + bits.dynamic_stuff());
    EXPECT_EQ(bits.data, 0) << "no bit-rate switch: all at the nominal rate";
    EXPECT_LE(bits.dynamic_stuff(), (22 + 8 * frame.length - 1) / 4);
    // With BRS: SOF..BRS (17 bits) and the 13-bit tail at the nominal rate, the rest at the data rate.
    frame.bit_rate_switch = true;
    const host::CanFrameBits switched = host::count_can_frame_bits(frame);
    EXPECT_EQ(switched.nominal - switched.stuff_nominal, 17 + 13);
    EXPECT_EQ(switched.total(), format + switched.dynamic_stuff()) << "the same format, split between the two rates";
    EXPECT_DOUBLE_EQ(switched.seconds(1e6, 1e6), switched.total() / 1e6);
    EXPECT_DOUBLE_EQ(switched.seconds(1e6, 4e6), switched.nominal / 1e6 + switched.data / 4e6);
    EXPECT_LT(switched.seconds(1e6, 4e6), switched.seconds(1e6, 1e6));
  }
}

TEST(CanFrameBits, CanFdLengths) {
  EXPECT_EQ(can_fd_length_at_least(8), 8u);
  EXPECT_EQ(can_fd_length_at_least(9), 12u);
  EXPECT_EQ(can_fd_length_at_least(33), 48u);
  EXPECT_EQ(can_fd_length_at_least(64), 64u);
  EXPECT_EQ(can_dlc_for_length(8), 8);
  EXPECT_EQ(can_dlc_for_length(12), 9);
  EXPECT_EQ(can_dlc_for_length(64), 15);
}

TEST(CandumpLog, ReadsCanFdLinesWithTheirFlags) {
  std::string data(128, 'A');
  std::istringstream log("(1.5) vcan2 7F0##1EF" + data.substr(0, 126) + "\n(1.6) vcan2 7F1##0FF\n");
  const auto frames = host::read_candump_log(log, "fd.log");
  ASSERT_EQ(frames.size(), 2u);
  EXPECT_TRUE(frames[0].frame.fd);
  EXPECT_TRUE(frames[0].frame.bit_rate_switch);
  EXPECT_EQ(frames[0].frame.length, 64);
  EXPECT_EQ(frames[0].frame.data[63], 0xAA);
  EXPECT_TRUE(frames[1].frame.fd);
  EXPECT_FALSE(frames[1].frame.bit_rate_switch);
  EXPECT_EQ(frames[1].frame.length, 1);
  std::istringstream nine("(1.0) vcan2 7F0##0" + data.substr(0, 18) + "\n");
  EXPECT_THROW(host::read_candump_log(nine, "bad.log"), std::runtime_error) << "9 bytes is no CAN FD length";
  std::istringstream classic_long("(1.0) vcan0 7F0#" + data.substr(0, 18) + "\n");
  EXPECT_THROW(host::read_candump_log(classic_long, "bad.log"), std::runtime_error) << "a classic frame has at most 8";
}

}  // namespace
}  // namespace rths
