#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "drivers/can/can_error_frame.hpp"
#include "drivers/can/can_frame.hpp"
// Linux SocketCAN binding: one raw PF_CAN socket bound to one interface (can0, vcan0, ...).
//
// - Classic CAN frames, and CAN FD frames when opened with `fd` (CAN_RAW_FD_FRAMES; the
//   interface must take them: MTU 72, e.g. `ip link set vcan0 mtu 72`, else the constructor
//   says so).
// - Non-blocking: send() never waits (false when the socket's queue is full), receive() waits
//   at most its timeout (poll), so one thread can serve the bus and a deadline.
// - Receive filters in the kernel (CAN_RAW_FILTER): a node sees only its command identifier.
// - Error frames (CAN_RAW_ERR_FILTER) are decoded into the bus state and counters instead of
//   being returned as data; while bus-off, send() refuses, and restart() asks the controller to
//   restart (netlink, like `ip link set IFACE type can restart`).
// - Every received frame carries the kernel's receive timestamp (SO_TIMESTAMP), and the
//   kernel's count of frames dropped because this socket's queue was full (SO_RXQ_OVFL) is kept
//   in the counters.
// Errors of the OS (no such interface, no CAN in the kernel) throw std::system_error naming the
// interface and the call that failed: this is host code.
namespace rths {

struct CanReceiveFilter {
  std::uint32_t id;
  std::uint32_t mask;      // bits of the identifier that must match
  bool extended = false;
};

struct ReceivedCanFrame {
  CanFrame frame;
  std::int64_t timestamp_ns = 0;  // kernel receive time (CLOCK_REALTIME), 0 if unavailable
};

struct SocketCanCounters {
  std::uint64_t frames_sent = 0;
  std::uint64_t frames_received = 0;
  std::uint64_t send_queue_full = 0;    // send() returned false
  std::uint64_t dropped_by_kernel = 0;  // SO_RXQ_OVFL: receive queue overflowed
  std::uint64_t error_frames = 0;
  std::uint64_t bus_off_events = 0;
  std::uint64_t restarts = 0;
};

class SocketCan {
 public:
  // Opens and binds; an empty filter list receives every data frame. `fd`: CAN FD frames too.
  SocketCan(const std::string& interface, const std::vector<CanReceiveFilter>& filters, bool fd = false);
  ~SocketCan();
  SocketCan(const SocketCan&) = delete;
  SocketCan& operator=(const SocketCan&) = delete;

  // Queues one frame; false when the queue is full or the controller is bus-off. A CAN FD frame
  // on a socket opened without `fd`, or of a length CAN FD has not, throws.
  bool send(const CanFrame& frame);

  // Waits until the socket can take a frame again (or the timeout); true when writable.
  bool wait_writable(int timeout_ms);

  // Next data frame within timeout_ms (0: only what is queued). Error frames are consumed here.
  bool receive(ReceivedCanFrame& received, int timeout_ms);

  // The controller-interface form (drivers/can/can_controller.hpp): never waits.
  bool receive(CanFrame& frame) {
    ReceivedCanFrame received;
    if (!receive(received, 0)) return false;
    frame = received.frame;
    return true;
  }

  // Asks the kernel to restart a bus-off controller. Virtual interfaces (vcan) cannot be
  // restarted: the reason is returned, empty on success.
  std::string restart();

  CanBusState bus_state() const { return bus_state_; }
  const CanErrorReport& last_error() const { return last_error_; }
  const SocketCanCounters& counters() const { return counters_; }
  const std::string& interface() const { return interface_; }
  int file_descriptor() const { return socket_; }

 private:
  void note_error_frame(std::uint32_t error_class, const CanFrame& frame);

  std::string interface_;
  int socket_ = -1;
  bool fd_ = false;
  unsigned interface_index_ = 0;
  CanBusState bus_state_ = CanBusState::error_active;
  CanErrorReport last_error_{};
  SocketCanCounters counters_{};
  std::uint32_t last_kernel_drop_count_ = 0;
};

}  // namespace rths
