#pragma once
#include <cstdint>

#include "drivers/can/can_frame.hpp"
#include "drivers/can/ctucanfd_registers.hpp"
// Driver of one CTU CAN FD core (docs/ctucanfd.md), a CanController for XcpOnCan
// (drivers/can/can_controller.hpp): bool send(const CanFrame&), bool receive(CanFrame&), both
// non-blocking. The main loop calls receive() and service(); the core's interrupt output is used
// only to wake it: arm_receive_interrupt() enables RBNEI (frames wait in the RX FIFO), and the
// board's handler calls disarm_receive_interrupt(), so the line stays quiet until the main loop
// has drained the FIFO and arms it again (a frame that arrived meanwhile raises it at once).
//
//  - start(): soft reset, the device ID checked, bit timing for the nominal and data rates,
//    ISO CAN FD on, the core enabled. QEMU's model keeps no bit timing (BTR/BTR_FD read 0);
//    the values are written as for the silicon, and timing_retained() tells which it is.
//  - TX: the four TX buffers used in turn as a FIFO. The core sends the ready buffer of highest
//    TX_PRIORITY, so the priorities rotate with the oldest queued buffer highest: frames leave in
//    the order they were given (an XCP master relies on it). TX_PRIORITY resets to 0 in QEMU's
//    model, which then sends nothing, so it is always written.
//  - RX: one frame per call out of the RX FIFO (format word, its RWCNT words).
//  - Errors: TEC/REC, the fault state (error-active / -passive / bus-off) and the error counters
//    are read by health(); service() counts entries into error-passive and bus-off and, in
//    bus-off, asks for recovery (COMMAND.ERCRST: the core rejoins after 128 x 11 recessive bits,
//    ISO 11898-1 12.1.4.2). A data overrun (RX FIFO full) is cleared and counted.
namespace rths::ctucanfd {

struct CtuCanFdConfiguration {
  std::uint32_t clock_hz = 100000000;  // the core's clock (the CTU PCIe card: 100 MHz)
  std::uint32_t nominal_bit_rate = 1000000;
  std::uint32_t data_bit_rate = 2000000;
  std::uint32_t sample_point_permille = 875;
  bool fd = true;  // CAN FD frames accepted and sent (ISO CAN FD)
};

enum class StartResult : std::uint8_t { ok, no_device, bad_nominal_timing, bad_data_timing };
constexpr const char* start_result_name(StartResult r) {
  switch (r) {
    case StartResult::ok: return "ok";
    case StartResult::no_device: return "no CTU CAN FD core at this address (DEVICE_ID is not 0xCAFD)";
    case StartResult::bad_nominal_timing: return "no exact bit timing for the nominal bit rate at this clock";
    default: return "no exact bit timing for the data bit rate at this clock";
  }
}

struct CtuCanFdHealth {
  FaultState state = FaultState::not_reported;
  std::uint32_t transmit_errors = 0;  // TEC
  std::uint32_t receive_errors = 0;   // REC
  std::uint32_t nominal_bit_errors = 0;  // ERR_NORM
  std::uint32_t data_bit_errors = 0;     // ERR_FD
};

struct CtuCanFdCounters {
  std::uint32_t frames_sent = 0;
  std::uint32_t frames_received = 0;
  std::uint32_t send_refused_full = 0;     // all four TX buffers busy
  std::uint32_t send_refused_invalid = 0;  // a frame the controller cannot send as given
  std::uint32_t transmit_failures = 0;     // buffers that ended in the failed or aborted state
  std::uint32_t remote_frames_dropped = 0;
  std::uint32_t data_overruns = 0;
  std::uint32_t error_passive_entries = 0;
  std::uint32_t bus_off_entries = 0;
  std::uint32_t bus_off_recoveries_requested = 0;
};

class CtuCanFd {
 public:
  explicit CtuCanFd(std::uintptr_t base) : base_(base) {}

  StartResult start(const CtuCanFdConfiguration& configuration) {
    write(kMode, kModeReset);  // self-clearing; the core is disabled after it
    if ((read(kDeviceId) & 0xFFFFu) != kDeviceIdValue) return StartResult::no_device;
    BitTiming nominal, data;
    if (!compute_bit_timing(configuration.clock_hz, configuration.nominal_bit_rate, configuration.sample_point_permille,
                            kNominalLimits, nominal))
      return StartResult::bad_nominal_timing;
    if (configuration.fd && !compute_bit_timing(configuration.clock_hz, configuration.data_bit_rate,
                                                configuration.sample_point_permille, kDataLimits, data))
      return StartResult::bad_data_timing;
    nominal_timing_ = nominal_timing_register(nominal);
    data_timing_ = configuration.fd ? data_timing_register(data) : 0;
    // Bit timing is written while the core is disabled (the IP ignores it when enabled).
    write(kBitTiming, nominal_timing_);
    write(kBitTimingFd, data_timing_);
    write(kInterruptEnableClear, kInterruptAll);  // nothing until arm_receive_interrupt()
    write(kInterruptStatus, kInterruptAll);
    for (int i = 0; i < kTxBufferCount; ++i) write(kTxCommand, kTxCommandEmpty | tx_command_buffer(i));
    head_ = tail_ = queued_ = 0;
    write_priorities();
    write(kCommand, kCommandReleaseRxBuffer | kCommandClearDataOverrun);
    const std::uint32_t mode = configuration.fd ? kModeFdEnable : 0u;
    write(kMode, mode | kSettingsEnable);  // ISO CAN FD (NISOFD 0), enabled: joins the bus
    fd_ = configuration.fd;
    return StartResult::ok;
  }

  // Whether the bit timing written reads back (the silicon: yes; QEMU's model: no, it is not emulated).
  bool timing_retained() const { return read(kBitTiming) == nominal_timing_ && read(kBitTimingFd) == data_timing_; }
  std::uint32_t nominal_timing_register_value() const { return nominal_timing_; }
  std::uint32_t data_timing_register_value() const { return data_timing_; }
  std::uint32_t version() const { return read(kDeviceId) >> 16; }  // major << 8 | minor

  bool send(const CanFrame& frame) {
    reclaim();
    FrameWords words;
    if ((frame.fd && !fd_) || !encode_frame(frame, words)) {
      ++counters_.send_refused_invalid;
      return false;
    }
    if (queued_ == kTxBufferCount) {
      ++counters_.send_refused_full;
      return false;
    }
    const int buffer = tail_;
    const std::uint32_t address = kTxBuffer1 + kTxBufferSpan * std::uint32_t(buffer);
    for (int w = 0; w < words.count; ++w) write(address + 4u * std::uint32_t(w), words.words[w]);
    tail_ = (tail_ + 1) % kTxBufferCount;
    ++queued_;
    write_priorities();
    write(kTxCommand, kTxCommandReady | tx_command_buffer(buffer));
    return true;
  }

  bool receive(CanFrame& frame) {
    for (;;) {
      if (rx_frame_count(read(kRxStatus)) == 0) return false;
      std::uint32_t words[kFrameMaxWords] = {};
      words[0] = read(kRxData);
      const int following = int(frame_word_count_field(words[0]));
      for (int w = 1; w <= following; ++w) {
        const std::uint32_t word = read(kRxData);  // always drained, even past what a frame can hold
        if (w < kFrameMaxWords) words[w] = word;
      }
      if (decode_frame(words, frame)) {
        ++counters_.frames_received;
        return true;
      }
      ++counters_.remote_frames_dropped;
    }
  }

  // The receive interrupt (level: asserted while RBNEI is set and enabled).
  void arm_receive_interrupt() {
    write(kInterruptStatus, kInterruptRxBufferNotEmpty);  // set again at once if frames still wait
    write(kInterruptEnableSet, kInterruptRxBufferNotEmpty);
  }
  void disarm_receive_interrupt() { write(kInterruptEnableClear, kInterruptRxBufferNotEmpty); }

  CtuCanFdHealth health() const {
    CtuCanFdHealth h;
    h.state = fault_state(read(kErrorLimits));
    const std::uint32_t counters = read(kErrorCounters);
    h.receive_errors = counters & 0x1FFu;
    h.transmit_errors = (counters >> 16) & 0x1FFu;
    const std::uint32_t special = read(kErrorCountersSpecial);
    h.nominal_bit_errors = special & 0xFFFFu;
    h.data_bit_errors = special >> 16;
    return h;
  }

  // From the main loop: finished TX buffers back to empty, data overruns cleared, fault-state
  // changes counted, bus-off recovery requested once per bus-off.
  void service() {
    reclaim();
    if (read(kStatus) & kStatusDataOverrun) {
      ++counters_.data_overruns;
      write(kCommand, kCommandClearDataOverrun);
    }
    const FaultState state = fault_state(read(kErrorLimits));
    if (state != last_state_) {
      if (state == FaultState::error_passive) ++counters_.error_passive_entries;
      if (state == FaultState::bus_off) {
        ++counters_.bus_off_entries;
        write(kCommand, kCommandErrorCounterReset);
        ++counters_.bus_off_recoveries_requested;
      }
      last_state_ = state;
    }
  }

  const CtuCanFdCounters& counters() const { return counters_; }
  std::uint32_t hardware_frames_sent() const { return read(kTxFrameCounter); }
  std::uint32_t hardware_frames_received() const { return read(kRxFrameCounter); }

 private:
  // Buffers the core has finished with, oldest first, back to empty.
  void reclaim() {
    bool changed = false;
    while (queued_ > 0) {
      const TxBufferState state = tx_buffer_state(read(kTxStatus), head_);
      if (state == TxBufferState::done) {
        ++counters_.frames_sent;
      } else if (state == TxBufferState::failed || state == TxBufferState::aborted) {
        ++counters_.transmit_failures;
      } else {
        break;  // still ready or on the bus
      }
      write(kTxCommand, kTxCommandEmpty | tx_command_buffer(head_));
      head_ = (head_ + 1) % kTxBufferCount;
      --queued_;
      changed = true;
    }
    if (changed) write_priorities();
  }

  // The oldest queued buffer (head) gets priority 7, the next 6, ...: FIFO order on the bus.
  void write_priorities() {
    std::uint32_t priorities = 0;
    for (int k = 0; k < kTxBufferCount; ++k) {
      const int buffer = (head_ + k) % kTxBufferCount;
      priorities |= std::uint32_t(7 - k) << (4 * buffer);
    }
    write(kTxPriority, priorities);
  }

  std::uint32_t read(std::uint32_t offset) const { return *reinterpret_cast<volatile const std::uint32_t*>(base_ + offset); }
  void write(std::uint32_t offset, std::uint32_t value) { *reinterpret_cast<volatile std::uint32_t*>(base_ + offset) = value; }

  std::uintptr_t base_;
  int head_ = 0, tail_ = 0, queued_ = 0;
  bool fd_ = false;
  std::uint32_t nominal_timing_ = 0, data_timing_ = 0;
  FaultState last_state_ = FaultState::not_reported;
  CtuCanFdCounters counters_;
};

}  // namespace rths::ctucanfd
