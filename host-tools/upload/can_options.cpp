#include "host-tools/upload/can_options.hpp"

#include <CLI/CLI.hpp>
#include <cstring>

#include "host-tools/command_line/usage_error.hpp"

namespace rths::host {

std::uint32_t parse_can_identifier(const std::string& option, const std::string& text, bool extended) {
  std::size_t used = 0;
  unsigned long value = 0;
  try {
    value = std::stoul(text, &used, 0);
  } catch (const std::exception&) {
    used = 0;
  }
  if (text.empty() || used != text.size() || value > (extended ? kCanExtendedIdMask : kCanStandardIdMask))
    throw UsageError(option + " '" + text + "': not a CAN identifier (0x000..0x7FF, or 29 bits with --extended)");
  return std::uint32_t(value);
}

XcpMasterOptions master_options_for(const CanOptions& options) {
  XcpMasterOptions master_options;
  master_options.identifiers = options.identifiers;
  master_options.format = options.format;
  master_options.timeout_ms = options.timeout_ms;
  master_options.retries = options.retries;
  master_options.total_timeout_s = options.total_timeout_s;
  return master_options;
}

CanOptions::CanOptions() { std::memcpy(secret, xcp::kDefaultSeedKeySecret, sizeof(secret)); }

void add_can_options(CLI::App& command, CanArguments& arguments) {
  command.add_option("--iface", arguments.interface, "CAN interface, e.g. can0 or vcan0")->required();
  command.add_option("--command-id", arguments.command_id, "XCP command identifier, master -> node");
  command.add_option("--response-id", arguments.response_id, "XCP response identifier, node -> master");
  command.add_flag("--extended", arguments.extended, "29-bit identifiers");
  command.add_flag("--fd", arguments.fd, "CAN FD: XCP packets up to 64 bytes (MAX_CTO 64); the interface needs MTU 72");
  command.add_flag("--brs", arguments.bit_rate_switch, "with --fd: bit-rate switch (the data phase at the data bit rate)");
  command.add_option("--timeout-ms", arguments.timeout_ms, "per-command timeout (ms)")->check(CLI::Range(1, 60000));
  command.add_option("--retries", arguments.retries, "repeats after a timeout or a damaged answer")->check(CLI::Range(0, 100));
  command.add_option("--total-timeout-s", arguments.total_timeout_s, "give up after this many seconds in all")
      ->check(CLI::Range(1, 3600));
  command.add_option("--secret", arguments.secret, "seed & key secret, 16 characters")->default_str("the lab default");
}

CanOptions resolve_can_options(const CanArguments& arguments) {
  CanOptions options;
  options.interface = arguments.interface;
  options.identifiers.extended = arguments.extended;
  options.identifiers.command_id = parse_can_identifier("--command-id", arguments.command_id, arguments.extended);
  options.identifiers.response_id = parse_can_identifier("--response-id", arguments.response_id, arguments.extended);
  if (options.identifiers.command_id == options.identifiers.response_id)
    throw UsageError("--command-id and --response-id must differ");
  if (arguments.bit_rate_switch && !arguments.fd) throw UsageError("--brs needs --fd (a classic frame has no data phase)");
  options.format.fd = arguments.fd;
  options.format.bit_rate_switch = arguments.bit_rate_switch;
  options.timeout_ms = arguments.timeout_ms;
  options.retries = arguments.retries;
  options.total_timeout_s = arguments.total_timeout_s;
  if (!arguments.secret.empty()) {
    if (arguments.secret.size() != xcp::kSeedKeySecretLength)
      throw UsageError("--secret: must be exactly 16 characters, got " + std::to_string(arguments.secret.size()));
    std::memcpy(options.secret, arguments.secret.data(), xcp::kSeedKeySecretLength);
  }
  return options;
}

}  // namespace rths::host
