#pragma once
#include <nlohmann/json.hpp>
#include <ostream>
#include <string>

#include "firmware/xcp/xcp_memory_map.hpp"
#include "host-tools/upload/can_options.hpp"
#include "host-tools/upload/xcp_master.hpp"
// The node status block (firmware/xcp/xcp_memory_map.hpp) as the host tool reads and shows it.
namespace rths::host {

struct NodeStatus {
  xcp::NodeStatusBlock block;
};

// The node's status block, taken only when two reads in a row agree (at most attempts + 1 reads).
NodeStatus read_node_status(XcpMaster& master, int attempts = 3);
// A CRC or design_id as the commands print it: "0x0000ABCD".
std::string hex32(std::uint32_t value);
void print_node_status(std::ostream& out, const NodeStatus& status);

// What `rths status` and the dashboard's node view show: the node's identity, whether its
// calibration is locked, and its status block.
struct NodeState {
  std::string name;  // GET_ID ASCII text
  std::string a2l;   // GET_ID ASAM-MC2 file name
  std::string interface;
  bool calibration_locked = false;
  NodeStatus status{};
};

// Opens the interface, connects, reads, disconnects. Throws XcpFailure (no answer, refused,
// ...) or std::runtime_error (the interface cannot be opened), each naming what failed.
NodeState read_node_state(const CanOptions& options);
// `rths status --json`'s object.
nlohmann::json node_state_json(const NodeState& state);

}  // namespace rths::host
