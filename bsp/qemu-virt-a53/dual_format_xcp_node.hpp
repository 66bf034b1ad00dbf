#pragma once
#include <cstdint>
#include <new>

#include "drivers/can/can_frame.hpp"
#include "drivers/can/ctucanfd.hpp"
#include "firmware/xcp/xcp_on_can.hpp"
#include "firmware/xcp/xcp_slave.hpp"
// The image's XCP node on the CTU CAN FD controller, for classic CAN and CAN FD masters on the
// same bus without a restart: a session takes the frame format of its CONNECT. A CONNECT in a
// classic frame gives a classic session (MAX_CTO 8, responses in classic frames); one in a CAN
// FD frame an FD session (MAX_CTO 64, FD responses, with BRS when the CONNECT had it). On a
// format change the slave is made anew with the new MAX_CTO; the old session ends as any
// CONNECT during a session ends it (a new session starts locked). Same format: the slave is kept,
// and a CONNECT during a session is the slave's own business (EV_SESSION_TERMINATED).
// Statically allocated (placement into fixed storage).
namespace rths::target {

class DualFormatXcpNode {
 public:
  DualFormatXcpNode(ctucanfd::CtuCanFd& can, CalibrationPages& pages, const xcp::XcpSlaveConfiguration& configuration)
      : port_(can), pages_(pages), configuration_(configuration) {
    build(xcp::XcpCanFrameFormat{});
  }

  void set_test_running(bool running) {
    test_running_ = running;
    slave().set_test_running(running);
  }

  // From the main loop: every frame received since the last call.
  int poll(std::uint32_t now_ms) {
    int handled = binding().poll(now_ms);
    if (port_.format_change) {
      port_.format_change = false;
      build(port_.wanted);
      ++format_changes_;
      handled += binding().poll(now_ms);  // the held CONNECT first
    }
    return handled;
  }

  bool fd_session() const { return format_.fd; }
  std::uint32_t format_changes() const { return format_changes_; }
  std::uint32_t responses_lost() const { return binding().responses_lost(); }
  const xcp::XcpSlave& slave() const { return *reinterpret_cast<const xcp::XcpSlave*>(slave_storage_); }

 private:
  // The controller as XcpOnCan sees it: holds back a CONNECT in another format than the
  // session's, so that the slave can be rebuilt before it is handled.
  struct FormatWatchingPort {
    explicit FormatWatchingPort(ctucanfd::CtuCanFd& controller) : can(controller) {}
    bool send(const CanFrame& frame) { return can.send(frame); }
    bool receive(CanFrame& frame) {
      if (holding) {
        frame = held;
        holding = false;
        return true;
      }
      if (!can.receive(frame)) return false;
      const bool connect = frame.id == identifiers.command_id && frame.extended == identifiers.extended &&
                           frame.length >= 1 && frame.data[0] == xcp::CONNECT;
      const bool brs = frame.fd && frame.bit_rate_switch;
      if (connect && (frame.fd != current.fd || brs != current.bit_rate_switch)) {
        held = frame;
        holding = true;
        format_change = true;
        wanted = xcp::XcpCanFrameFormat{frame.fd, brs};
        return false;  // ends this poll; the node rebuilds and polls again
      }
      return true;
    }
    ctucanfd::CtuCanFd& can;
    xcp::XcpCanIdentifiers identifiers{};
    xcp::XcpCanFrameFormat current{};
    xcp::XcpCanFrameFormat wanted{};
    CanFrame held{};
    bool holding = false;
    bool format_change = false;
  };
  using Binding = xcp::XcpOnCan<FormatWatchingPort>;

  void build(const xcp::XcpCanFrameFormat& format) {
    format_ = format;
    port_.current = format;
    xcp::XcpSlaveConfiguration configuration = configuration_;
    configuration.max_cto = format.fd ? xcp::kMaxCtoCanFd : xcp::kMaxCto;
    auto* slave = new (slave_storage_) xcp::XcpSlave(pages_, configuration);
    slave->set_test_running(test_running_);
    new (binding_storage_) Binding(*slave, port_, port_.identifiers, format);
  }
  xcp::XcpSlave& slave() { return *reinterpret_cast<xcp::XcpSlave*>(slave_storage_); }
  Binding& binding() { return *reinterpret_cast<Binding*>(binding_storage_); }
  const Binding& binding() const { return *reinterpret_cast<const Binding*>(binding_storage_); }

  FormatWatchingPort port_;
  CalibrationPages& pages_;
  xcp::XcpSlaveConfiguration configuration_;
  xcp::XcpCanFrameFormat format_{};
  bool test_running_ = false;
  std::uint32_t format_changes_ = 0;
  alignas(xcp::XcpSlave) unsigned char slave_storage_[sizeof(xcp::XcpSlave)];
  alignas(Binding) unsigned char binding_storage_[sizeof(Binding)];
};

}  // namespace rths::target
