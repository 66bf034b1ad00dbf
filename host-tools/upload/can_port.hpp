#pragma once
#include <memory>
#include <string>

#include "drivers/can/can_frame.hpp"
// The host tool's view of a CAN bus: send with a deadline, receive with a deadline. SocketCAN
// in real use (open_socketcan_port), an in-memory bus in the unit tests (no CAN needed there).
namespace rths::host {

class CanPort {
 public:
  virtual ~CanPort() = default;
  // False when the frame could not be queued within timeout_ms.
  virtual bool send(const CanFrame& frame, int timeout_ms) = 0;
  // False when no frame arrived within timeout_ms.
  virtual bool receive(CanFrame& frame, int timeout_ms) = 0;
  // A line about the bus's health for error messages ("" when nothing to say).
  virtual std::string health() const { return ""; }
};

// A SocketCAN port on `interface` that receives only `receive_id` (kernel filter); `fd`: CAN FD
// frames too.
std::unique_ptr<CanPort> open_socketcan_port(const std::string& interface, std::uint32_t receive_id, bool extended,
                                             bool fd = false);

}  // namespace rths::host
