// The pure parts of the CTU CAN FD driver (drivers/can/ctucanfd_registers.hpp): frame words for
// the TX buffers and from the RX FIFO, DLC lengths, bit timing, fault state. The register I/O
// itself runs against QEMU's model of the controller in the A53 image (tests/target-a53,
// tests/can/uml); these are the computations that must be right whatever the bus does.
#include <gtest/gtest.h>

#include "drivers/can/ctucanfd_registers.hpp"

namespace rths::ctucanfd {
namespace {

CanFrame frame_of(std::uint32_t id, int length, bool fd = false, bool brs = false, bool extended = false) {
  CanFrame f;
  f.id = id;
  f.length = std::uint8_t(length);
  f.fd = fd;
  f.bit_rate_switch = brs;
  f.extended = extended;
  for (int i = 0; i < length; ++i) f.data[i] = std::uint8_t(0x30 + 7 * i);
  return f;
}

// A TX buffer's words read back as the RX FIFO would give them: the format word's RWCNT is the
// count of words after it, which the controller fills in on reception.
CanFrame round_trip(const CanFrame& f) {
  FrameWords words;
  EXPECT_TRUE(encode_frame(f, words));
  words.words[0] |= std::uint32_t(words.count - 1) << 11;
  CanFrame back;
  EXPECT_TRUE(decode_frame(words.words, back));
  return back;
}

TEST(CtuCanFdFrames, ClassicFdAndExtendedFramesSurviveTheWordLayout) {
  for (const CanFrame& f : {frame_of(0x7F0, 8), frame_of(0x7F1, 3), frame_of(0x123, 0), frame_of(0x7F0, 64, true),
                            frame_of(0x7F0, 12, true, true), frame_of(0x1ABCDEF1, 48, true, false, true)}) {
    const CanFrame back = round_trip(f);
    EXPECT_EQ(back.id, f.id);
    EXPECT_EQ(back.extended, f.extended);
    EXPECT_EQ(back.fd, f.fd);
    EXPECT_EQ(back.bit_rate_switch, f.bit_rate_switch);
    ASSERT_EQ(back.length, f.length);
    for (int i = 0; i < f.length; ++i) EXPECT_EQ(back.data[i], f.data[i]) << "byte " << i;
  }
}

TEST(CtuCanFdFrames, WordLayoutIsTheDatasheets) {
  FrameWords words;
  ASSERT_TRUE(encode_frame(frame_of(0x7F0, 64, true, true), words));
  EXPECT_EQ(words.count, 4 + 16);
  EXPECT_EQ(words.words[0], 15u | kFrameFd | kFrameBitRateSwitch);  // DLC 15 = 64 bytes
  EXPECT_EQ(words.words[1], 0x7F0u << 18);                          // base identifier in bits 28:18
  EXPECT_EQ(words.words[4], 0x30u | (0x37u << 8) | (0x3Eu << 16) | (0x45u << 24));  // data byte 1 lowest
  ASSERT_TRUE(encode_frame(frame_of(0x1ABCDEF1, 0, false, false, true), words));
  EXPECT_EQ(words.words[1], ((0x1ABCDEF1u >> 18) << 18) | (0x1ABCDEF1u & 0x3FFFFu));
  EXPECT_EQ(words.words[0], kFrameExtended);
}

TEST(CtuCanFdFrames, FramesTheControllerCannotSendAreRefused) {
  FrameWords words;
  EXPECT_FALSE(encode_frame(frame_of(0x800, 1), words)) << "11-bit identifier too wide";
  EXPECT_FALSE(encode_frame(frame_of(0x7F0, 9), words)) << "classic frame with 9 bytes";
  EXPECT_FALSE(encode_frame(frame_of(0x7F0, 13, true), words)) << "13 is no CAN FD length";
  EXPECT_FALSE(encode_frame(frame_of(0x7F0, 8, false, true), words)) << "BRS without FD";
  EXPECT_FALSE(encode_frame(frame_of(0x20000000, 1, false, false, true), words)) << "29-bit identifier too wide";
}

TEST(CtuCanFdFrames, RemoteFramesAreNotTakenAndClassicDlcAboveEightMeansEight) {
  std::uint32_t words[kFrameMaxWords] = {kFrameRtr | 2u, 0x7F0u << 18};
  CanFrame f;
  EXPECT_FALSE(decode_frame(words, f));
  for (std::uint32_t dlc = 0; dlc < 16; ++dlc) {
    EXPECT_EQ(length_of_dlc(dlc, false), dlc <= 8 ? dlc : 8u);
    EXPECT_EQ(can_dlc_for_length(length_of_dlc(dlc, true)), dlc) << "FD DLC " << dlc;
  }
}

// Rate and sample point recomputed from the fields, independently of the search.
void expect_timing(std::uint32_t clock, std::uint32_t rate, const BitTimingLimits& limits) {
  BitTiming t;
  ASSERT_TRUE(compute_bit_timing(clock, rate, 875, limits, t)) << rate;
  EXPECT_EQ(std::uint64_t(t.prescaler) * t.quanta_per_bit() * rate, clock) << "exact bit rate";
  const double sample_point = double(1 + t.propagation + t.phase1) / t.quanta_per_bit();
  EXPECT_NEAR(sample_point, 0.875, 0.5 / t.quanta_per_bit() + 1e-12);
  EXPECT_LE(t.propagation, limits.propagation_max);
  EXPECT_LE(t.phase1, limits.phase1_max);
  EXPECT_LE(t.phase2, limits.phase2_max);
  EXPECT_GE(t.quanta_per_bit(), 8u);
  EXPECT_LE(t.jump_width, t.phase2);
}

TEST(CtuCanFdBitTiming, NominalAndDataRatesAt100MHz) {
  expect_timing(100000000, 1000000, kNominalLimits);
  expect_timing(100000000, 500000, kNominalLimits);
  expect_timing(100000000, 125000, kNominalLimits);
  expect_timing(100000000, 2000000, kDataLimits);
  expect_timing(100000000, 5000000, kDataLimits);
  expect_timing(80000000, 4000000, kDataLimits);
}

TEST(CtuCanFdBitTiming, RatesWithoutAnExactDivisionAreRefused) {
  BitTiming t;
  EXPECT_FALSE(compute_bit_timing(100000000, 3000000, 875, kDataLimits, t)) << "100 MHz / 3 Mbit/s is not whole";
  EXPECT_FALSE(compute_bit_timing(100000000, 0, 875, kNominalLimits, t));
  EXPECT_FALSE(compute_bit_timing(100000000, 50000000, 875, kDataLimits, t)) << "2 quanta a bit";
}

TEST(CtuCanFdBitTiming, RegisterFieldsSitWhereTheDatasheetPutsThem) {
  BitTiming t;
  t.propagation = 0x55;
  t.phase1 = 0x2A;
  t.phase2 = 0x15;
  t.prescaler = 0xC3;
  t.jump_width = 0x11;
  const std::uint32_t btr = nominal_timing_register(t);
  EXPECT_EQ(btr & 0x7Fu, 0x55u);
  EXPECT_EQ((btr >> 7) & 0x3Fu, 0x2Au);
  EXPECT_EQ((btr >> 13) & 0x3Fu, 0x15u);
  EXPECT_EQ((btr >> 19) & 0xFFu, 0xC3u);
  EXPECT_EQ(btr >> 27, 0x11u);
  const std::uint32_t fd = data_timing_register(t);
  EXPECT_EQ(fd & 0x3Fu, 0x15u) << "PROP_FD is 6 bits";
  EXPECT_EQ((fd >> 7) & 0x1Fu, 0x0Au) << "PH1_FD is 5 bits";
}

TEST(CtuCanFdFaultState, DecodedFromFaultStateBits) {
  EXPECT_EQ(fault_state(1u << 16), FaultState::error_active);
  EXPECT_EQ(fault_state(2u << 16), FaultState::error_passive);
  EXPECT_EQ(fault_state(4u << 16), FaultState::bus_off);
  EXPECT_EQ(fault_state(0x0000FFFFu), FaultState::not_reported) << "limits only, no state bit: QEMU's model";
  EXPECT_EQ(tx_buffer_state(0x8484u, 1), TxBufferState::empty);
  EXPECT_EQ(tx_buffer_state(0x8484u, 2), TxBufferState::done);
  EXPECT_EQ(rx_frame_count(0x0035u), 3u);
}

}  // namespace
}  // namespace rths::ctucanfd
