#include "bsp/host-emu/xcp_node.hpp"

#include <poll.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <ctime>
#include <filesystem>

#include "bsp/host-emu/file_coefficient_store.hpp"
#include "drivers/can/socketcan.hpp"
#include "firmware/calibration/calibration_pages.hpp"
#include "firmware/core/status.hpp"
#include "firmware/tick/rig_configuration.hpp"
#include "firmware/xcp/xcp_slave.hpp"

namespace rths {
namespace {

volatile std::sig_atomic_t stop_requested = 0;
void request_stop(int) { stop_requested = 1; }

// The SocketCAN binding as the XCP slave's compile-time CAN controller: a response that finds
// the socket queue full waits briefly for room instead of being lost.
class NodeCanController {
 public:
  explicit NodeCanController(SocketCan& can) : can_(can) {}
  bool send(const CanFrame& frame) {
    for (int attempt = 0; attempt < 20; ++attempt) {
      if (can_.send(frame)) return true;
      can_.wait_writable(1);
    }
    return false;
  }
  bool receive(CanFrame& frame) { return can_.receive(frame); }

 private:
  SocketCan& can_;
};

}  // namespace

int run_xcp_node(const XcpNodeSettings& settings) {
  const std::string& store_directory = settings.store_directory;
  const bool test_running = settings.test_running;
  const auto print_set = [&settings](const char* what, const CoefficientImage& image) {
    std::printf("node: %s: crc 0x%08X, strategy %s, design_id 0x%08X%s\n", what, image.crc32,
                settings.strategy_name(image).c_str(), image.design_id,
                (image.flags & kFlagBumpless) ? ", bumpless" : "");
    std::fflush(stdout);
  };

  static CalibrationPages pages;  // 8 KiB: static like on the target
  FileCoefficientStore store(store_directory);
  // This node has no rig, so no rig file to take a tick rate from: it serves the thesis's.
  const Status boot = pages.boot(&store, make_inner_loop_only_image(kThesisTickRateHz), kThesisTickRateHz);
  if (boot == Status::ok) {
    print_set(("boot: active set from " + store.image_path()).c_str(), pages.active());
  } else if (!std::filesystem::exists(store.image_path())) {
    std::printf("node: boot: no stored set (%s does not exist yet); active set is the inner-loop-only default\n",
                store.image_path().c_str());
    print_set("boot: active set", pages.active());
  } else {
    std::printf("node: boot: no valid set in %s (%s); active set is the inner-loop-only default\n",
                store.image_path().c_str(), describe(boot));
    print_set("boot: active set", pages.active());
  }

  SocketCan can(settings.interface, {CanReceiveFilter{settings.identifiers.command_id,
                                                     settings.identifiers.extended ? kCanExtendedIdMask : kCanStandardIdMask,
                                                     settings.identifiers.extended}},
                settings.format.fd);
  NodeCanController controller(can);
  xcp::XcpSlaveConfiguration configuration;
  configuration.tick_rate_hz = kThesisTickRateHz;
  configuration.seed_key_secret = settings.secret;
  configuration.seed_entropy = std::uint32_t(std::time(nullptr)) ^ (std::uint32_t(::getpid()) << 16);
  configuration.store = &store;
  configuration.boot_source = boot == Status::ok ? 1 : 0;
  configuration.max_cto = settings.format.fd ? xcp::kMaxCtoCanFd : xcp::kMaxCto;
  configuration.session_timeout_ms = std::uint32_t(settings.session_timeout_s) * 1000u;
  xcp::XcpSlave slave(pages, configuration);
  slave.set_test_running(test_running);
  xcp::XcpOnCan<NodeCanController> binding(slave, controller, settings.identifiers, settings.format);

  std::signal(SIGINT, request_stop);
  std::signal(SIGTERM, request_stop);
  std::printf("node: serving XCP on %s (command id 0x%X, response id 0x%X, %s, session timeout %d s)%s\n",
              settings.interface.c_str(), settings.identifiers.command_id, settings.identifiers.response_id,
              settings.format.fd ? (settings.format.bit_rate_switch ? "CAN FD with BRS, MAX_CTO 64" : "CAN FD, MAX_CTO 64")
                                : "classic CAN, MAX_CTO 8",
              settings.session_timeout_s, test_running ? ", test running" : "");
  std::fflush(stdout);
  CanBusState reported_state = can.bus_state();
  const auto started = std::chrono::steady_clock::now();
  std::uint32_t taken_over = 0, timed_out = 0;
  while (!stop_requested) {
    pollfd descriptor{can.file_descriptor(), POLLIN, 0};
    ::poll(&descriptor, 1, 50);
    const auto now = std::chrono::steady_clock::now() - started;
    binding.poll(std::uint32_t(std::chrono::duration_cast<std::chrono::milliseconds>(now).count()));
    if (slave.sessions_taken_over() != taken_over || slave.sessions_timed_out() != timed_out) {
      std::printf("node: session ended (EV_SESSION_TERMINATED): %s\n",
                  slave.sessions_timed_out() != timed_out ? "idle past the timeout; locked and disconnected"
                                                          : "a CONNECT arrived during it; a new session starts, locked");
      std::fflush(stdout);
      taken_over = slave.sessions_taken_over();
      timed_out = slave.sessions_timed_out();
    }
    // This node has no control tick of its own, so it takes a published set itself, at the
    // point where a running board's tick would (ControlTick::apply_pending_coefficients).
    if (const CoefficientImage* image = pages.take_pending()) print_set("activated", *image);
    if (can.bus_state() != reported_state) {
      reported_state = can.bus_state();
      std::printf("node: CAN bus state %s (%s)\n", describe(reported_state), describe_can_error(can.last_error()).c_str());
      std::fflush(stdout);
      if (reported_state == CanBusState::bus_off) {
        const std::string refusal = can.restart();
        if (!refusal.empty()) std::printf("node: %s\n", refusal.c_str());
      }
    }
  }
  std::printf("node: stopping (%llu frames received, %llu dropped by the kernel, %u responses lost)\n",
              static_cast<unsigned long long>(can.counters().frames_received),
              static_cast<unsigned long long>(can.counters().dropped_by_kernel), binding.responses_lost());
  return 0;
}

}  // namespace rths
