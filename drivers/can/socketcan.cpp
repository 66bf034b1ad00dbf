#include "drivers/can/socketcan.hpp"

#include <fcntl.h>
#include <linux/can.h>
#include <linux/can/netlink.h>
#include <linux/can/raw.h>
#include <linux/netlink.h>
#include <linux/rtnetlink.h>
#include <net/if.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <sys/time.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <system_error>

namespace rths {
namespace {

[[noreturn]] void fail(const std::string& interface, const char* call) {
  throw std::system_error(errno, std::generic_category(), "CAN interface '" + interface + "': " + call);
}

}  // namespace

SocketCan::SocketCan(const std::string& interface, const std::vector<CanReceiveFilter>& filters, bool fd)
    : interface_(interface), fd_(fd) {
  if (interface.empty() || interface.size() >= IFNAMSIZ)
    throw std::invalid_argument("CAN interface name '" + interface + "' is empty or too long");
  socket_ = ::socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_RAW);
  if (socket_ < 0) fail(interface, "socket(PF_CAN) (is CAN support in this kernel? see docs/can-upload.md)");
  try {
    interface_index_ = ::if_nametoindex(interface.c_str());
    if (interface_index_ == 0) fail(interface, "no such network interface");
    if (fd) {
      ifreq request{};
      std::memcpy(request.ifr_name, interface.c_str(), interface.size());
      if (::ioctl(socket_, SIOCGIFMTU, &request) != 0) fail(interface, "ioctl(SIOCGIFMTU)");
      if (request.ifr_mtu != int(CANFD_MTU))
        throw std::invalid_argument("CAN interface '" + interface + "' takes no CAN FD frames (its MTU is " +
                                    std::to_string(request.ifr_mtu) + ", CAN FD needs " + std::to_string(CANFD_MTU) +
                                    ": ip link set " + interface + " mtu 72)");
      const int on = 1;
      if (::setsockopt(socket_, SOL_CAN_RAW, CAN_RAW_FD_FRAMES, &on, sizeof(on)) != 0)
        fail(interface, "setsockopt(CAN_RAW_FD_FRAMES)");
    }

    std::vector<can_filter> kernel_filters;
    for (const CanReceiveFilter& filter : filters) {
      can_filter f{};
      f.can_id = filter.extended ? (filter.id | CAN_EFF_FLAG) : filter.id;
      // Matching on the EFF and RTR flags too keeps a standard-id filter from accepting an
      // extended frame with the same low bits, and remote frames.
      f.can_mask = filter.mask | CAN_EFF_FLAG | CAN_RTR_FLAG;
      kernel_filters.push_back(f);
    }
    if (!kernel_filters.empty() &&
        ::setsockopt(socket_, SOL_CAN_RAW, CAN_RAW_FILTER, kernel_filters.data(),
                     static_cast<socklen_t>(kernel_filters.size() * sizeof(can_filter))) != 0)
      fail(interface, "setsockopt(CAN_RAW_FILTER)");

    const can_err_mask_t error_mask = CAN_ERR_MASK;  // every error class
    if (::setsockopt(socket_, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &error_mask, sizeof(error_mask)) != 0)
      fail(interface, "setsockopt(CAN_RAW_ERR_FILTER)");
    const int on = 1;
    if (::setsockopt(socket_, SOL_SOCKET, SO_TIMESTAMP, &on, sizeof(on)) != 0) fail(interface, "setsockopt(SO_TIMESTAMP)");
    if (::setsockopt(socket_, SOL_SOCKET, SO_RXQ_OVFL, &on, sizeof(on)) != 0) fail(interface, "setsockopt(SO_RXQ_OVFL)");

    sockaddr_can address{};
    address.can_family = AF_CAN;
    address.can_ifindex = static_cast<int>(interface_index_);
    if (::bind(socket_, reinterpret_cast<sockaddr*>(&address), sizeof(address)) != 0) fail(interface, "bind");
  } catch (...) {
    ::close(socket_);
    throw;
  }
}

SocketCan::~SocketCan() {
  if (socket_ >= 0) ::close(socket_);
}

bool SocketCan::send(const CanFrame& frame) {
  if (bus_state_ == CanBusState::bus_off) return false;
  if (!frame.fd && frame.length > kCanMaxDataLength)
    throw std::invalid_argument("CAN frame with " + std::to_string(frame.length) + " data bytes (at most 8)");
  if (frame.fd && (!fd_ || frame.length > kCanFdMaxDataLength || can_fd_length_at_least(frame.length) != frame.length))
    throw std::invalid_argument(!fd_ ? "CAN FD frame on '" + interface_ + "', opened for classic frames only"
                                     : "CAN FD frame of " + std::to_string(frame.length) + " bytes (not a CAN FD length)");
  canfd_frame raw{};  // a classic can_frame is its first CAN_MTU bytes
  raw.can_id = frame.extended ? ((frame.id & CAN_EFF_MASK) | CAN_EFF_FLAG) : (frame.id & CAN_SFF_MASK);
  raw.len = frame.length;
  if (frame.fd) raw.flags = CANFD_FDF | (frame.bit_rate_switch ? CANFD_BRS : 0);
  std::memcpy(raw.data, frame.data, frame.length);
  const std::size_t size = frame.fd ? CANFD_MTU : CAN_MTU;
  const ssize_t written = ::write(socket_, &raw, size);
  if (written == static_cast<ssize_t>(size)) {
    ++counters_.frames_sent;
    return true;
  }
  if (written < 0 && (errno == EAGAIN || errno == EWOULDBLOCK || errno == ENOBUFS)) {
    ++counters_.send_queue_full;
    return false;
  }
  fail(interface_, "write");
}

bool SocketCan::wait_writable(int timeout_ms) {
  pollfd descriptor{socket_, POLLOUT, 0};
  const int ready = ::poll(&descriptor, 1, timeout_ms);
  if (ready < 0 && errno != EINTR) fail(interface_, "poll");
  return ready > 0 && (descriptor.revents & POLLOUT);
}

bool SocketCan::receive(ReceivedCanFrame& received, int timeout_ms) {
  for (;;) {
    canfd_frame raw{};
    iovec vector{&raw, sizeof(raw)};
    alignas(cmsghdr) char control[CMSG_SPACE(sizeof(timeval)) + CMSG_SPACE(sizeof(std::uint32_t))];
    msghdr message{};
    message.msg_iov = &vector;
    message.msg_iovlen = 1;
    message.msg_control = control;
    message.msg_controllen = sizeof(control);
    const ssize_t length = ::recvmsg(socket_, &message, 0);
    if (length < 0) {
      if (errno == EINTR) continue;
      if (errno != EAGAIN && errno != EWOULDBLOCK) fail(interface_, "recvmsg");
      if (timeout_ms <= 0) return false;
      pollfd descriptor{socket_, POLLIN, 0};
      const int ready = ::poll(&descriptor, 1, timeout_ms);
      if (ready < 0 && errno != EINTR) fail(interface_, "poll");
      if (ready <= 0) return false;
      timeout_ms = 0;  // one wait per call: after it, take what is there
      continue;
    }
    if (length != static_cast<ssize_t>(CAN_MTU) && length != static_cast<ssize_t>(CANFD_MTU)) continue;
    const bool fd_frame = length == static_cast<ssize_t>(CANFD_MTU);

    received.timestamp_ns = 0;
    for (cmsghdr* c = CMSG_FIRSTHDR(&message); c != nullptr; c = CMSG_NXTHDR(&message, c)) {
      if (c->cmsg_level == SOL_SOCKET && c->cmsg_type == SCM_TIMESTAMP) {
        timeval stamp{};
        std::memcpy(&stamp, CMSG_DATA(c), sizeof(stamp));
        received.timestamp_ns = std::int64_t(stamp.tv_sec) * 1000000000 + std::int64_t(stamp.tv_usec) * 1000;
      } else if (c->cmsg_level == SOL_SOCKET && c->cmsg_type == SO_RXQ_OVFL) {
        std::uint32_t drops = 0;
        std::memcpy(&drops, CMSG_DATA(c), sizeof(drops));
        // The kernel reports a running total per socket; count the increase (wraps at 2^32).
        counters_.dropped_by_kernel += std::uint32_t(drops - last_kernel_drop_count_);
        last_kernel_drop_count_ = drops;
      }
    }

    CanFrame frame;
    const int most = fd_frame ? kCanFdMaxDataLength : kCanMaxDataLength;
    frame.length = raw.len > most ? std::uint8_t(most) : raw.len;
    frame.fd = fd_frame;
    frame.bit_rate_switch = fd_frame && (raw.flags & CANFD_BRS) != 0;
    std::memcpy(frame.data, raw.data, frame.length);
    if (raw.can_id & CAN_ERR_FLAG) {
      note_error_frame(raw.can_id & CAN_ERR_MASK, frame);
      continue;
    }
    if (raw.can_id & CAN_RTR_FLAG) continue;  // remote frames carry no data for us
    frame.extended = raw.can_id & CAN_EFF_FLAG;
    frame.id = raw.can_id & (frame.extended ? CAN_EFF_MASK : CAN_SFF_MASK);
    received.frame = frame;
    ++counters_.frames_received;
    return true;
  }
}

void SocketCan::note_error_frame(std::uint32_t error_class, const CanFrame& frame) {
  ++counters_.error_frames;
  last_error_ = decode_can_error_frame(error_class, frame);
  if (last_error_.bus_off && bus_state_ != CanBusState::bus_off) ++counters_.bus_off_events;
  if (last_error_.restarted) ++counters_.restarts;
  if (last_error_.state_changed) bus_state_ = last_error_.state_change_to;
}

std::string SocketCan::restart() {
  // RTM_NEWLINK { ifinfomsg, IFLA_LINKINFO { IFLA_INFO_KIND "can", IFLA_INFO_DATA { IFLA_CAN_RESTART 1 } } }
  struct {
    nlmsghdr header;
    ifinfomsg link;
    char attributes[128];
  } request{};
  request.header.nlmsg_type = RTM_NEWLINK;
  request.header.nlmsg_flags = NLM_F_REQUEST | NLM_F_ACK;
  request.header.nlmsg_seq = 1;
  request.link.ifi_family = AF_UNSPEC;
  request.link.ifi_index = static_cast<int>(interface_index_);
  std::size_t used = 0;
  auto attribute = [&](unsigned short type, const void* payload, std::size_t size) -> rtattr* {
    auto* a = reinterpret_cast<rtattr*>(request.attributes + used);
    a->rta_type = type;
    a->rta_len = static_cast<unsigned short>(RTA_LENGTH(size));
    if (payload != nullptr) std::memcpy(RTA_DATA(a), payload, size);
    used += RTA_ALIGN(a->rta_len);
    return a;
  };
  rtattr* link_info = attribute(IFLA_LINKINFO, nullptr, 0);
  const std::size_t link_info_start = used - RTA_ALIGN(RTA_LENGTH(0));
  attribute(IFLA_INFO_KIND, "can", 4);
  rtattr* info_data = attribute(IFLA_INFO_DATA, nullptr, 0);
  const std::size_t info_data_start = used - RTA_ALIGN(RTA_LENGTH(0));
  const std::uint32_t restart_now = 1;
  attribute(IFLA_CAN_RESTART, &restart_now, sizeof(restart_now));
  info_data->rta_len = static_cast<unsigned short>(used - info_data_start);
  link_info->rta_len = static_cast<unsigned short>(used - link_info_start);
  request.header.nlmsg_len = static_cast<std::uint32_t>(NLMSG_LENGTH(sizeof(ifinfomsg)) + used);

  const int netlink = ::socket(AF_NETLINK, SOCK_RAW | SOCK_CLOEXEC, NETLINK_ROUTE);
  if (netlink < 0) return std::string("netlink socket: ") + std::strerror(errno);
  std::string outcome;
  if (::send(netlink, &request, request.header.nlmsg_len, 0) < 0) {
    outcome = std::string("netlink send: ") + std::strerror(errno);
  } else {
    char answer[512];
    const ssize_t length = ::recv(netlink, answer, sizeof(answer), 0);
    const auto* reply = reinterpret_cast<const nlmsghdr*>(answer);
    if (length < static_cast<ssize_t>(sizeof(nlmsghdr))) {
      outcome = "netlink: no answer";
    } else if (reply->nlmsg_type == NLMSG_ERROR) {
      const auto* error = static_cast<const nlmsgerr*>(NLMSG_DATA(reply));
      if (error->error != 0) outcome = std::string("restart refused: ") + std::strerror(-error->error);
    }
  }
  ::close(netlink);
  if (outcome.empty()) bus_state_ = CanBusState::error_active;
  return outcome.empty() ? outcome : "CAN interface '" + interface_ + "': " + outcome;
}

}  // namespace rths
