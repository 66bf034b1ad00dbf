#pragma once
#include "host-tools/command_line/exit_status.hpp"
#include "host-tools/command_line/subcommand.hpp"
#include <cstdint>
#include <ostream>
#include <string>
#include <vector>

#include "firmware/coefficients/coefficient_image.hpp"
#include "host-tools/upload/can_port.hpp"
#include "host-tools/upload/xcp_master.hpp"
// `rths upload --iface IFACE IMAGE`: connect, unlock, download to the staged page with
// progress, verify with BUILD_CHECKSUM, activate, read the active page back and compare.
// `rths status --iface IFACE`: the node's state and active set.
// Exit status: 0 done; 2 usage; 3 the node refused (activation check, lock, running test);
// 4 no or garbled answer (timeouts after retries); 5 verification failed (checksum or
// read-back differ); 6 another master intervened (the node ended this session because another
// master connected, or another set was activated after this one); 1 anything else (e.g. the
// image file).
namespace rths::host {

// The whole upload on any CAN port (the command opens SocketCAN; tests use an in-memory bus).
// Progress lines go to `progress` (nullptr: none), the result to `out`, failures to `errors`.
// Returns the exit status above.
int upload_image(CanPort& port, const XcpMasterOptions& master_options, const CoefficientImage& image,
                 const std::uint8_t* secret, std::ostream* progress, std::ostream& out, std::ostream& errors);

SubcommandAction add_upload_subcommand(CLI::App& rths);
int upload_command(const std::vector<std::string>& arguments);  // the same, in-process (usage errors return 2)
SubcommandAction add_status_subcommand(CLI::App& rths);
int status_command(const std::vector<std::string>& arguments);  // the same, in-process (usage errors return 2)

}  // namespace rths::host
