#include <chrono>

#include "drivers/can/socketcan.hpp"
#include "host-tools/upload/can_port.hpp"

namespace rths::host {
namespace {

class SocketCanPort final : public CanPort {
 public:
  SocketCanPort(const std::string& interface, std::uint32_t receive_id, bool extended, bool fd)
      : can_(interface, {CanReceiveFilter{receive_id, extended ? kCanExtendedIdMask : kCanStandardIdMask, extended}}, fd) {}

  bool send(const CanFrame& frame, int timeout_ms) override {
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeout_ms);
    for (;;) {
      if (can_.send(frame)) return true;
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
      if (left.count() <= 0) return false;
      if (can_.bus_state() == CanBusState::bus_off) {
        // Bus-off: ask for a restart once, then wait for the controller to come back.
        can_.restart();
        ReceivedCanFrame ignored;
        can_.receive(ignored, int(left.count() < 10 ? left.count() : 10));  // consumes the restart report
        continue;
      }
      can_.wait_writable(int(left.count()));
    }
  }

  bool receive(CanFrame& frame, int timeout_ms) override {
    ReceivedCanFrame received;
    if (!can_.receive(received, timeout_ms)) return false;
    frame = received.frame;
    return true;
  }

  std::string health() const override {
    const SocketCanCounters& c = can_.counters();
    std::string text = std::string("bus ") + describe(can_.bus_state());
    if (c.error_frames) text += ", " + std::to_string(c.error_frames) + " error frames (last: " + describe_can_error(can_.last_error()) + ")";
    if (c.dropped_by_kernel) text += ", " + std::to_string(c.dropped_by_kernel) + " frames dropped by the kernel";
    return text;
  }

 private:
  SocketCan can_;
};

}  // namespace

std::unique_ptr<CanPort> open_socketcan_port(const std::string& interface, std::uint32_t receive_id, bool extended,
                                             bool fd) {
  return std::make_unique<SocketCanPort>(interface, receive_id, extended, fd);
}

}  // namespace rths::host
