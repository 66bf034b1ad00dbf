#pragma once
#include <chrono>
#include <cstdint>
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "firmware/xcp/xcp_memory_map.hpp"
#include "firmware/xcp/xcp_on_can.hpp"
#include "firmware/xcp/xcp_protocol.hpp"
#include "host-tools/upload/can_port.hpp"
// The host tool's XCP master on CAN: one command at a time, each with a timeout; on a timeout
// the master sends SYNCH and repeats (ASAM XCP's own recovery), up to `retries` times. Units
// that must be repeated together (SET_MTA + DOWNLOAD block, SET_MTA + UPLOAD, GET_SEED +
// UNLOCK) are retried as a unit, so a lost frame never leaves the MTA somewhere unexpected.
// Failures throw XcpFailure saying what failed.
//
// The node ends a session, with EV_SESSION_TERMINATED, when another master connects or the
// session stays idle past its timeout (firmware/xcp/xcp_slave.hpp). Seen at any point of the
// session but right after this master's own CONNECT (which ends the session before it, and so
// may a duplicate of that frame), the event is final: every further call throws
// Kind::session_lost and nothing more is sent, so this master never takes the node back from
// the other one (no reconnect, no DISCONNECT). "Right after": until the answer to the next
// command, and for a command timeout after sending a CONNECT; and one event for each reconnect
// this master sent during its session, however late; another master connecting inside
// that window goes unnoticed here, and the end
// check of `rths upload` (the active set and the node's activation count) still sees what it did.
namespace rths::host {

struct XcpFailure : std::runtime_error {
  enum class Kind { no_response, refused, protocol, out_of_time, session_lost };
  XcpFailure(Kind kind, const std::string& message, std::uint8_t error_code = 0, std::uint8_t detail = 0)
      : std::runtime_error(message), kind(kind), error_code(error_code), detail(detail) {}
  Kind kind;
  std::uint8_t error_code;  // XCP ERR code when kind == refused
  std::uint8_t detail;      // byte 2 of the ERR packet (rths::Status for activation refusals)
};

// Which refusals a repeat may cure (see xcp_master.cpp).
enum class RefusalPolicy { final_refusals, data_transfer, activation };

struct XcpMasterOptions {
  xcp::XcpCanIdentifiers identifiers;
  xcp::XcpCanFrameFormat format;  // classic CAN by default; CAN FD: packets up to the node's MAX_CTO
  int timeout_ms = 100;  // per command (the spec's T1 is typically much larger; the bus is local)
  int retries = 3;
  int total_timeout_s = 60;  // the whole session, however many repeats it takes
};

struct XcpConnection {
  std::uint8_t resources = 0;
  std::uint8_t comm_mode_basic = 0;
  std::uint8_t max_cto = 0;
  std::uint16_t max_dto = 0;
  std::uint8_t max_block_size = 0;  // from GET_COMM_MODE_INFO; 0: no master block mode
  std::uint8_t protection = 0;      // from GET_STATUS
};

class XcpMaster {
 public:
  XcpMaster(CanPort& port, const XcpMasterOptions& options)
      : port_(port), options_(options), give_up_at_(std::chrono::steady_clock::now() + std::chrono::seconds(options.total_timeout_s)) {}

  XcpConnection connect();
  void disconnect();
  std::uint8_t get_status_protection();
  std::string get_id(std::uint8_t type);
  // GET_SEED + UNLOCK for CAL/PAG with the shared key algorithm (firmware/xcp/xcp_seed_key.hpp).
  void unlock_calibration(const std::uint8_t* secret);
  void set_cal_page(std::uint8_t mode, std::uint8_t page);
  std::uint8_t get_cal_page(std::uint8_t mode);
  // Writes `bytes` from `address` in master-block-mode blocks (or single DOWNLOADs).
  void download(std::uint32_t address, const std::vector<std::uint8_t>& bytes,
                const std::function<void(std::size_t done, std::size_t total)>& progress = {});
  std::vector<std::uint8_t> upload(std::uint32_t address, std::size_t size);
  std::uint32_t build_checksum_crc32(std::uint32_t address, std::uint32_t size);

  const XcpConnection& connection() const { return connection_; }
  std::uint32_t retries_used() const { return retries_used_; }

 private:
  // Sends one command and collects `responses` response packets (several only for block UPLOAD).
  std::vector<xcp::XcpPacket> exchange(const std::vector<std::uint8_t>& command, int responses);
  // Repeats `unit` after a timeout (with SYNCH in between) or a retryable refusal.
  // `policy`: which refusals a corrupted or lost frame may explain; those are repeated after
  // restoring the session.
  template <class Unit>
  auto with_retries(const char* what, Unit unit, RefusalPolicy policy = RefusalPolicy::data_transfer) -> decltype(unit());
  // Re-establishes what the session had (connection, unlock, XCP page) after the node lost
  // it: a frame corrupted into DISCONNECT or CONNECT, or a node restart. Best effort.
  void restore_session();
  // After a failure: false when it is final; else recovers (SYNCH, session) for a repeat.
  bool recover(const XcpFailure& failure, RefusalPolicy policy);
  [[noreturn]] void give_up(const char* what, const XcpFailure& failure, int attempts);
  void send_block(std::uint32_t address, const std::uint8_t* data, std::size_t size);
  void send(const std::vector<std::uint8_t>& command);
  void drain();
  // An event packet from the node: EV_SESSION_TERMINATED ends this session (see above).
  void note_event(const CanFrame& frame);
  [[noreturn]] void session_lost();
  bool synch();  // true when the node answered
  void drain_late_frames();  // until the bus is quiet for a quarter of the timeout
  void set_mta(std::uint32_t address);
  [[noreturn]] void refused(const std::vector<std::uint8_t>& command, const xcp::XcpPacket& packet);

  CanPort& port_;
  XcpMasterOptions options_;
  XcpConnection connection_{};
  std::uint32_t retries_used_ = 0;
  const std::uint8_t* secret_ = nullptr;  // the caller's key from unlock_calibration, for restore_session
  int xcp_page_ = -1;                     // set by set_cal_page (XCP mode), for restore_session
  // Where the node's MTA stands after this master's last clean download block (the slave moves
  // it past the block); any other exchange forgets it. Consecutive blocks need no SET_MTA.
  std::optional<std::uint32_t> mta_after_block_;
  bool in_session_ = false;               // a CONNECT of this master was answered
  bool session_lost_ = false;             // the node ended this master's session
  bool connect_echo_window_ = false;      // between this master's CONNECT answer and the next answer
  std::chrono::steady_clock::time_point connect_sent_at_{};  // this master's last CONNECT
  std::uint32_t connects_in_session_ = 0;  // CONNECTs sent while in session (reconnects)
  std::uint32_t events_explained_ = 0;     // events taken as those reconnects' doing
  std::chrono::steady_clock::time_point give_up_at_;
};

}  // namespace rths::host
