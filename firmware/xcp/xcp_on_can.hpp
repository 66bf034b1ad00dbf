#pragma once
#include <cstdint>

#include "drivers/can/can_controller.hpp"
#include "firmware/xcp/xcp_slave.hpp"
// XCP on CAN (ASAM XCP part 3): one XCP packet per CAN frame, one identifier for the master's
// commands and one for the slave's responses, both configurable. Classic CAN: responses go out
// with their own length as DLC (no padding to 8). CAN FD: each response in the shortest frame
// length that holds it (12, 16, 20, 24, 32, 48 or 64 bytes past 8), padded with zeros, with the
// bit-rate switch if configured; the slave's MAX_CTO is then up to 64 (XcpSlaveConfiguration).
// The frame format is all this layer adds, so any controller that moves CanFrames (SocketCAN
// here, a CAN FD controller's driver on a target) carries the same XCP packets.
//
// `CanController` is bound at compile time (drivers/can/can_controller.hpp): the MCU driver on
// the target, the SocketCAN binding on the host-emulation board.
namespace rths::xcp {

struct XcpCanIdentifiers {
  std::uint32_t command_id = 0x7F0;   // master -> slave
  std::uint32_t response_id = 0x7F1;  // slave -> master
  bool extended = false;              // 29-bit identifiers
};

struct XcpCanFrameFormat {
  bool fd = false;               // CAN FD frames
  bool bit_rate_switch = false;  // CAN FD: data phase at the data bit rate
};

template <class CanController>
class XcpOnCan {
  static_assert(is_can_controller<CanController>::value,
                "CanController needs bool send(const CanFrame&) and bool receive(CanFrame&)");

 public:
  XcpOnCan(XcpSlave& slave, CanController& can, const XcpCanIdentifiers& identifiers, const XcpCanFrameFormat& format = {})
      : slave_(slave), can_(can), identifiers_(identifiers), format_(format) {}

  // Serves every frame received since the last call (main loop), after telling the slave the
  // time (a millisecond count; it ends idle sessions). Returns the commands handled.
  int poll(std::uint32_t now_ms) {
    const int events = slave_.clock(now_ms);
    for (int i = 0; i < events; ++i) send_response(slave_.response(i));
    int handled = 0;
    CanFrame frame;
    while (can_.receive(frame)) {
      if (frame.id != identifiers_.command_id || frame.extended != identifiers_.extended) continue;
      const int responses = slave_.handle(frame.data, frame.length);
      for (int i = 0; i < responses; ++i) send_response(slave_.response(i));
      ++handled;
    }
    return handled;
  }

  // Responses the controller could not take (the master times out and repeats the command).
  std::uint32_t responses_lost() const { return responses_lost_; }

 private:
  void send_response(const XcpPacket& packet) {
    CanFrame frame;
    frame.id = identifiers_.response_id;
    frame.extended = identifiers_.extended;
    frame.fd = format_.fd;
    frame.bit_rate_switch = format_.fd && format_.bit_rate_switch;
    frame.length = std::uint8_t(format_.fd ? can_fd_length_at_least(packet.length) : packet.length);
    for (int i = 0; i < packet.length; ++i) frame.data[i] = packet.data[i];  // the rest stays 0
    if (!can_.send(frame)) ++responses_lost_;
  }

  XcpSlave& slave_;
  CanController& can_;
  XcpCanIdentifiers identifiers_;
  XcpCanFrameFormat format_;
  std::uint32_t responses_lost_ = 0;
};

}  // namespace rths::xcp
