#include "host-tools/upload/node_status.hpp"

#include <cstdio>
#include <cstring>

#include "firmware/core/status.hpp"
#include "host-tools/design/coefficient_image_file.hpp"
#include "host-tools/upload/can_port.hpp"

namespace rths::host {

NodeStatus read_node_status(XcpMaster& master, int attempts) {
  // XCP on CAN has no sequence numbers, and a block of 32 bytes comes back in five classic
  // frames: a gateway or relay that reorders them hands over a block whose magic (in the first
  // frame) is right and whose later fields are not (an activation count of 0x02000100 was
  // taken for the node's once). So a block counts only when two reads in a row agree byte for
  // byte; a node whose status changes between them (an activation taken at that tick) is
  // simply read again. `attempts` + 1 reads at most.
  NodeStatus previous{};
  bool have_previous = false, any_magic = false;
  for (int read = 0; read <= attempts; ++read) {
    const std::vector<std::uint8_t> bytes = master.upload(xcp::kNodeStatusAddress, sizeof(xcp::NodeStatusBlock));
    NodeStatus status{};
    std::memcpy(&status.block, bytes.data(), sizeof(status.block));
    if (status.block.magic != xcp::kNodeStatusMagic) {  // damaged, or not an rths node
      have_previous = false;
      continue;
    }
    any_magic = true;
    if (have_previous && std::memcmp(&previous.block, &status.block, sizeof(status.block)) == 0) return status;
    previous = status;
    have_previous = true;
  }
  if (!any_magic)
    throw XcpFailure(XcpFailure::Kind::protocol, "the node status block has the wrong magic number (not an rths node?)");
  throw XcpFailure(XcpFailure::Kind::protocol,
                   "the node status block read differently " + std::to_string(attempts + 1) +
                       " times (frames reordered or damaged on the way?)");
}

std::string hex32(std::uint32_t value) {
  char text[16];
  std::snprintf(text, sizeof(text), "0x%08X", value);
  return text;
}

void print_node_status(std::ostream& out, const NodeStatus& status) {
  const xcp::NodeStatusBlock& b = status.block;
  const std::string crc = hex32(b.active_crc32), design = hex32(b.active_design_id), staged = hex32(b.staged_crc32);
  out << "active set: crc " << crc << ", strategy " << strategy_name(static_cast<TrackingStrategy>(b.active_strategy))
      << ", design_id " << design << ", layout " << b.active_layout_version
      << ((b.active_flags & kFlagBumpless) ? ", bumpless" : "") << "\n";
  out << "boot source: " << (b.boot_source ? "persisted set" : "default (inner loop only)") << "\n";
  out << "test running: " << (b.test_running ? "yes" : "no") << "\n";
  out << "activations since start: " << b.activations << "\n";
  out << "activation pending: " << (b.activation_pending ? "yes" : "no") << "\n";
  out << "last activation: " << describe(static_cast<Status>(b.last_activation_status)) << "\n";
  out << "staged set: crc " << staged << " (computed)\n";
}

NodeState read_node_state(const CanOptions& options) {
  auto port = open_socketcan_port(options.interface, options.identifiers.response_id, options.identifiers.extended,
                                  options.format.fd);
  XcpMaster master(*port, master_options_for(options));
  NodeState state;
  state.interface = options.interface;
  const XcpConnection connection = master.connect();
  state.calibration_locked = (connection.protection & xcp::kResourceCalibrationPaging) != 0;
  state.name = master.get_id(xcp::kIdAsciiText);
  state.a2l = master.get_id(xcp::kIdAsamMc2FileName);
  state.status = read_node_status(master);
  master.disconnect();
  return state;
}

nlohmann::json node_state_json(const NodeState& state) {
  const xcp::NodeStatusBlock& b = state.status.block;
  return {{"node", state.name},
          {"a2l", state.a2l},
          {"interface", state.interface},
          {"calibration_locked", state.calibration_locked},
          {"active_crc32", hex32(b.active_crc32)},
          {"active_design_id", hex32(b.active_design_id)},
          {"active_strategy", strategy_name(static_cast<TrackingStrategy>(b.active_strategy))},
          {"active_layout_version", b.active_layout_version},
          {"active_flags", b.active_flags},
          {"activations", b.activations},
          {"test_running", b.test_running != 0},
          {"activation_pending", b.activation_pending != 0},
          {"last_activation_status", describe(static_cast<Status>(b.last_activation_status))},
          {"boot_source", b.boot_source ? "stored set" : "inner-loop-only default"},
          {"staged_crc32", hex32(b.staged_crc32)}};
}

}  // namespace rths::host
