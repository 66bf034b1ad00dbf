#pragma once
#include <cstdint>
#include <string>

#include "firmware/xcp/xcp_on_can.hpp"
#include "firmware/xcp/xcp_seed_key.hpp"
#include "host-tools/upload/xcp_master.hpp"
// The command-line options that `rths upload`, `rths status` and `rths node` share: which bus,
// which identifiers, timing, and the seed & key secret.
namespace CLI {
class App;
}

namespace rths::host {

// What the command line said, as CLI11 reads it (identifiers and secret still text).
struct CanArguments {
  std::string interface;
  std::string command_id = "0x7F0", response_id = "0x7F1";
  bool extended = false;
  bool fd = false, bit_rate_switch = false;
  int timeout_ms = 100;
  int retries = 3;
  int total_timeout_s = 60;
  std::string secret;  // empty: the lab default
};

// What the commands use, every value checked.
struct CanOptions {
  std::string interface;
  xcp::XcpCanIdentifiers identifiers;
  xcp::XcpCanFrameFormat format;  // --fd, --brs
  int timeout_ms = 100;
  int retries = 3;
  int total_timeout_s = 60;
  std::uint8_t secret[xcp::kSeedKeySecretLength];

  CanOptions();
};

// Adds --iface (required), --command-id, --response-id, --extended, --fd, --brs, --timeout-ms,
// --retries, --total-timeout-s and --secret to `command`, read into `arguments`.
void add_can_options(CLI::App& command, CanArguments& arguments);

// The checks CLI11 cannot make alone (an identifier's width depends on --extended; the two
// identifiers must differ; the secret's length). Throws UsageError naming the option.
CanOptions resolve_can_options(const CanArguments& arguments);

// The XCP master's options from the command line's.
XcpMasterOptions master_options_for(const CanOptions& options);

// A CAN identifier in C notation (0x7F0, 2032): 11 bits, or 29 with `extended`. Throws
// UsageError naming `option`.
std::uint32_t parse_can_identifier(const std::string& option, const std::string& text, bool extended);

}  // namespace rths::host
