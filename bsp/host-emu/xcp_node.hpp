#pragma once
#include <cstdint>
#include <functional>
#include <string>

#include "firmware/coefficients/coefficient_image.hpp"
#include "firmware/xcp/xcp_on_can.hpp"
#include "firmware/xcp/xcp_seed_key.hpp"
// The host-emulation board's calibration node: the firmware's XCP slave (firmware/xcp/) with the
// calibration pages on SocketCAN, and the board's persistent set in a file store
// (DIR/active.img, what `rths run` reads with "controller": {"store": "DIR"}). It is the board's
// part, as the FreeRTOS image's communication task is the target's; `rths node`
// (host-tools/upload/node_command.cpp) only reads its command line and starts it.
// Prints one line per event (boot, activation, session end, bus state) and runs until
// SIGINT/SIGTERM.
namespace rths {

struct XcpNodeSettings {
  std::string interface;
  xcp::XcpCanIdentifiers identifiers;
  xcp::XcpCanFrameFormat format;  // classic CAN or CAN FD (with or without BRS)
  std::uint8_t secret[xcp::kSeedKeySecretLength];
  std::string store_directory;
  bool test_running = false;      // only bumpless sets may be activated
  int session_timeout_s = 30;     // an idle session ends after this long (0: never)
  // The name of a set's tracking strategy in the node's lines (the host tool's words for it).
  std::function<std::string(const CoefficientImage&)> strategy_name;
};

// Serves until SIGINT/SIGTERM; 0 then. Throws std::runtime_error when the store's folder or
// the CAN interface cannot be opened.
int run_xcp_node(const XcpNodeSettings& settings);

}  // namespace rths
