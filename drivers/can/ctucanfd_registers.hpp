#pragma once
#include <cstddef>
#include <cstdint>

#include "drivers/can/can_frame.hpp"
// The CTU CAN FD controller's registers (CTU CAN FD IP core, version 2.x; docs/ctucanfd.md) and
// the pure parts of its driver: the frame words a TX buffer takes and the RX FIFO gives, the
// bit-timing register values, the fault state. Kept free of register access so that the host
// tests check them (tests/can/ctucanfd_encoding_test.cpp); ctucanfd.hpp does the I/O.
namespace rths::ctucanfd {

// Register offsets from the core's base (32-bit accesses; the half-word names share a word).
enum Register : std::uint32_t {
  kDeviceId = 0x00,       // DEVICE_ID (15:0) = 0xCAFD, VERSION (31:16) major.minor
  kMode = 0x04,           // MODE (15:0) | SETTINGS (31:16)
  kStatus = 0x08,
  kCommand = 0x0C,
  kInterruptStatus = 0x10,
  kInterruptEnableSet = 0x14,
  kInterruptEnableClear = 0x18,
  kInterruptMaskSet = 0x1C,
  kInterruptMaskClear = 0x20,
  kBitTiming = 0x24,      // BTR: nominal (arbitration) bit rate
  kBitTimingFd = 0x28,    // BTR_FD: data bit rate
  kErrorLimits = 0x2C,    // EWL (7:0) | ERP (15:8) | FAULT_STATE (18:16)
  kErrorCounters = 0x30,  // REC (8:0) | TEC (24:16)
  kErrorCountersSpecial = 0x34,  // ERR_NORM (15:0) | ERR_FD (31:16)
  kRxMemoryInfo = 0x60,
  kRxPointers = 0x64,
  kRxStatus = 0x68,       // RX_STATUS (15:0) | RX_SETTINGS (31:16)
  kRxData = 0x6C,
  kTxStatus = 0x70,
  kTxCommand = 0x74,
  kTxPriority = 0x78,
  kRxFrameCounter = 0x84,
  kTxFrameCounter = 0x88,
  kTxBuffer1 = 0x100,     // TXTB1 .. TXTB4, 0x100 apart, each one frame (20 words)
};
inline constexpr std::uint32_t kTxBufferSpan = 0x100;
inline constexpr int kTxBufferCount = 4;
inline constexpr std::uint16_t kDeviceIdValue = 0xCAFD;

// MODE and SETTINGS bits (the word at kMode).
inline constexpr std::uint32_t kModeReset = 1u << 0;           // RST: soft reset (self-clearing)
inline constexpr std::uint32_t kModeFdEnable = 1u << 4;        // FDE: CAN FD frames accepted and sent
inline constexpr std::uint32_t kModeAcknowledgeForbidden = 1u << 7;
inline constexpr std::uint32_t kSettingsEnable = 1u << 22;     // ENA: the core takes part in the bus
inline constexpr std::uint32_t kSettingsNonIsoFd = 1u << 23;   // NISOFD: 0 = ISO CAN FD (the CRC with stuff count)

// STATUS bits.
inline constexpr std::uint32_t kStatusRxNotEmpty = 1u << 0;
inline constexpr std::uint32_t kStatusDataOverrun = 1u << 1;
inline constexpr std::uint32_t kStatusTxNotFull = 1u << 2;
inline constexpr std::uint32_t kStatusErrorWarning = 1u << 6;

// INT_STAT / INT_ENA_SET / INT_ENA_CLR bits.
inline constexpr std::uint32_t kInterruptRxBufferNotEmpty = 1u << 10;  // RBNEI: frames wait in the RX FIFO
inline constexpr std::uint32_t kInterruptAll = 0xFFFu;

// COMMAND bits.
inline constexpr std::uint32_t kCommandReleaseRxBuffer = 1u << 2;
inline constexpr std::uint32_t kCommandClearDataOverrun = 1u << 3;
inline constexpr std::uint32_t kCommandErrorCounterReset = 1u << 4;  // ERCRST: leave bus-off after 128 x 11 recessive bits

// TX_COMMAND: the command (empty / ready / abort) applied to the buffers whose bits are set.
inline constexpr std::uint32_t kTxCommandEmpty = 1u << 0;
inline constexpr std::uint32_t kTxCommandReady = 1u << 1;
inline constexpr std::uint32_t kTxCommandAbort = 1u << 2;
constexpr std::uint32_t tx_command_buffer(int index) { return 1u << (8 + index); }

// TX_STATUS: 4 bits per buffer.
enum class TxBufferState : std::uint8_t {
  ready = 0x1, transmitting = 0x2, abort_in_progress = 0x3, done = 0x4, failed = 0x6, aborted = 0x7, empty = 0x8
};
constexpr TxBufferState tx_buffer_state(std::uint32_t tx_status, int index) {
  return TxBufferState((tx_status >> (4 * index)) & 0xFu);
}

// RX_STATUS: frames waiting in the FIFO.
constexpr std::uint32_t rx_frame_count(std::uint32_t rx_status) { return (rx_status >> 4) & 0x7FFu; }

// ---- frame words (the layout of a TX buffer and of one frame read from RX_DATA) -------------
// FRAME_FORMAT_W: DLC (3:0), RTR (5), IDE (6), FDF (7), BRS (9), ESI (10), RWCNT (15:11):
// the words that follow it in the RX FIFO. IDENTIFIER_W: extension (17:0), base (28:18).
// Then two words of time stamp, then the data, four bytes a word, little-endian.
inline constexpr std::uint32_t kFrameDlcMask = 0xFu;
inline constexpr std::uint32_t kFrameRtr = 1u << 5;
inline constexpr std::uint32_t kFrameExtended = 1u << 6;
inline constexpr std::uint32_t kFrameFd = 1u << 7;
inline constexpr std::uint32_t kFrameBitRateSwitch = 1u << 9;
inline constexpr int kFrameHeaderWords = 4;  // format, identifier, time stamp low and high
inline constexpr int kFrameMaxWords = kFrameHeaderWords + kCanFdMaxDataLength / 4;
constexpr std::uint32_t frame_word_count_field(std::uint32_t format) { return (format >> 11) & 0x1Fu; }

// The frame length (bytes) of a data length code: 0..8, then 12, 16, 20, 24, 32, 48, 64 for FD.
// A classic frame's DLC 9..15 means 8 bytes (ISO 11898-1).
constexpr std::uint8_t length_of_dlc(std::uint32_t dlc, bool fd) {
  constexpr std::uint8_t fd_lengths[] = {12, 16, 20, 24, 32, 48, 64};
  if (dlc <= 8) return std::uint8_t(dlc);
  return fd ? fd_lengths[dlc - 9] : 8;
}

struct FrameWords {
  std::uint32_t words[kFrameMaxWords] = {};
  int count = 0;  // words to write into a TX buffer
};

// The words of `frame` for a TX buffer. False (nothing to send) when the frame cannot be sent as
// it is: a length that no DLC codes, more than 8 bytes on a classic frame, BRS without FD, an
// identifier wider than its format.
inline bool encode_frame(const CanFrame& frame, FrameWords& out) {
  const std::uint32_t id_limit = frame.extended ? kCanExtendedIdMask : kCanStandardIdMask;
  if (frame.id > id_limit) return false;
  if (!frame.fd && (frame.length > kCanMaxDataLength || frame.bit_rate_switch)) return false;
  if (frame.length > kCanFdMaxDataLength || can_fd_length_at_least(frame.length) != frame.length) return false;
  std::uint32_t format = can_dlc_for_length(frame.length);
  if (frame.extended) format |= kFrameExtended;
  if (frame.fd) format |= kFrameFd;
  if (frame.bit_rate_switch) format |= kFrameBitRateSwitch;
  const std::uint32_t identifier =
      frame.extended ? (((frame.id >> 18) & 0x7FFu) << 18) | (frame.id & 0x3FFFFu) : (frame.id & 0x7FFu) << 18;
  out.words[0] = format;
  out.words[1] = identifier;
  out.words[2] = 0;  // time stamp: transmit at once (time-triggered transmission off)
  out.words[3] = 0;
  const int data_words = (frame.length + 3) / 4;
  for (int w = 0; w < data_words; ++w) {
    std::uint32_t word = 0;
    for (int b = 0; b < 4; ++b) {
      const int index = 4 * w + b;
      if (index < frame.length) word |= std::uint32_t(frame.data[index]) << (8 * b);
    }
    out.words[kFrameHeaderWords + w] = word;
  }
  out.count = kFrameHeaderWords + data_words;
  return true;
}

// A frame from the words read out of the RX FIFO (`words[0]` the format word, then as many as
// its RWCNT says). False for what the node does not take: remote frames (no data).
inline bool decode_frame(const std::uint32_t* words, CanFrame& frame) {
  const std::uint32_t format = words[0];
  if (format & kFrameRtr) return false;
  frame = CanFrame{};
  frame.fd = (format & kFrameFd) != 0;
  frame.bit_rate_switch = frame.fd && (format & kFrameBitRateSwitch) != 0;
  frame.extended = (format & kFrameExtended) != 0;
  const std::uint32_t identifier = words[1];
  frame.id = frame.extended ? (((identifier >> 18) & 0x7FFu) << 18) | (identifier & 0x3FFFFu) : (identifier >> 18) & 0x7FFu;
  frame.length = length_of_dlc(format & kFrameDlcMask, frame.fd);
  for (int i = 0; i < frame.length; ++i) frame.data[i] = std::uint8_t(words[kFrameHeaderWords + i / 4] >> (8 * (i % 4)));
  return true;
}

// ---- bit timing ---------------------------------------------------------------------------
// One bit is 1 (sync) + PROP + PH1 + PH2 time quanta of BRP clock periods each; the sample point
// is after sync + PROP + PH1. BTR: PROP (6:0), PH1 (12:7), PH2 (18:13), BRP (26:19), SJW (31:27).
// BTR_FD: PROP (5:0), PH1 (11:7), PH2 (17:13), BRP (26:19), SJW (31:27).
struct BitTiming {
  std::uint32_t prescaler = 0;      // BRP, >= 1
  std::uint32_t propagation = 0;    // PROP
  std::uint32_t phase1 = 0;         // PH1
  std::uint32_t phase2 = 0;         // PH2
  std::uint32_t jump_width = 0;     // SJW
  std::uint32_t quanta_per_bit() const { return 1 + propagation + phase1 + phase2; }
};

struct BitTimingLimits {
  std::uint32_t propagation_max, phase1_max, phase2_max, prescaler_max, jump_width_max;
};
inline constexpr BitTimingLimits kNominalLimits{127, 63, 63, 255, 31};
inline constexpr BitTimingLimits kDataLimits{63, 31, 31, 255, 31};

// The timing for `bit_rate` from a `clock_hz` core clock with the sample point nearest
// `sample_point_permille` (875: 87.5 %, CiA 301's choice). Exact rates only: false when no
// prescaler divides the clock into a whole number of quanta per bit within the register limits
// (the caller names the rate it asked for).
inline bool compute_bit_timing(std::uint32_t clock_hz, std::uint32_t bit_rate, std::uint32_t sample_point_permille,
                               const BitTimingLimits& limits, BitTiming& out) {
  if (bit_rate == 0 || clock_hz % bit_rate != 0 || sample_point_permille >= 1000) return false;
  const std::uint32_t clocks_per_bit = clock_hz / bit_rate;
  // The smallest prescaler gives the most quanta, the finest sample point; at least 8 quanta.
  for (std::uint32_t prescaler = 1; prescaler <= limits.prescaler_max; ++prescaler) {
    if (clocks_per_bit % prescaler != 0) continue;
    const std::uint32_t quanta = clocks_per_bit / prescaler;
    if (quanta < 8) break;
    const std::uint32_t before_sample = (quanta * sample_point_permille + 500) / 1000;  // sync + PROP + PH1
    if (before_sample < 3 || before_sample >= quanta) continue;
    const std::uint32_t phase2 = quanta - before_sample;
    const std::uint32_t segment1 = before_sample - 1;  // PROP + PH1
    const std::uint32_t phase1 = segment1 / 2 < limits.phase1_max ? segment1 / 2 : limits.phase1_max;
    const std::uint32_t propagation = segment1 - phase1;
    if (phase2 > limits.phase2_max || propagation > limits.propagation_max || phase1 == 0) continue;
    out.prescaler = prescaler;
    out.propagation = propagation;
    out.phase1 = phase1;
    out.phase2 = phase2;
    out.jump_width = phase2 < limits.jump_width_max ? phase2 : limits.jump_width_max;
    return true;
  }
  return false;
}

constexpr std::uint32_t nominal_timing_register(const BitTiming& t) {
  return (t.propagation & 0x7Fu) | (t.phase1 & 0x3Fu) << 7 | (t.phase2 & 0x3Fu) << 13 | (t.prescaler & 0xFFu) << 19 |
         (t.jump_width & 0x1Fu) << 27;
}
constexpr std::uint32_t data_timing_register(const BitTiming& t) {
  return (t.propagation & 0x3Fu) | (t.phase1 & 0x1Fu) << 7 | (t.phase2 & 0x1Fu) << 13 | (t.prescaler & 0xFFu) << 19 |
         (t.jump_width & 0x1Fu) << 27;
}

// ---- fault confinement (ISO 11898-1, 12.1.4) ------------------------------------------------
enum class FaultState : std::uint8_t { error_active, error_passive, bus_off, not_reported };
constexpr FaultState fault_state(std::uint32_t error_limits_word) {
  const std::uint32_t bits = (error_limits_word >> 16) & 0x7u;  // ERA, ERP, BOF
  if (bits & 0x4u) return FaultState::bus_off;
  if (bits & 0x2u) return FaultState::error_passive;
  if (bits & 0x1u) return FaultState::error_active;
  return FaultState::not_reported;  // none set: QEMU's model, which keeps no fault state
}
constexpr const char* fault_state_name(FaultState state) {
  switch (state) {
    case FaultState::error_active: return "error-active";
    case FaultState::error_passive: return "error-passive";
    case FaultState::bus_off: return "bus-off";
    default: return "not reported";
  }
}

}  // namespace rths::ctucanfd
