#pragma once
#include <cstddef>
#include <cstdint>

#include "firmware/calibration/calibration_pages.hpp"
#include "firmware/xcp/xcp_memory_map.hpp"
#include "firmware/xcp/xcp_protocol.hpp"
#include "firmware/xcp/xcp_seed_key.hpp"
// The XCP slave's protocol layer: command packets in, response packets out, independent of the
// transport (xcp_on_can.hpp binds it to a CAN controller) so that tests and the fuzzer drive it
// directly. Statically sized; no heap, no exceptions.
//
// Commands: CONNECT, DISCONNECT, GET_STATUS, SYNCH, GET_COMM_MODE_INFO, GET_ID, GET_SEED,
// UNLOCK, SET_MTA, UPLOAD (slave block mode up to 255 bytes), SHORT_UPLOAD, DOWNLOAD,
// DOWNLOAD_NEXT (master block mode), BUILD_CHECKSUM (XCP_CRC_32), GET_CAL_PAGE, SET_CAL_PAGE.
// Anything else: ERR_CMD_UNKNOWN. Before CONNECT the slave answers nothing but CONNECT.
//
// Sessions. XCP on CAN cannot tell two masters apart (they share the identifiers), so the slave
// keeps one session and ends it, with the event EV_SESSION_TERMINATED (FD 07), when
//   - a CONNECT arrives during a session: the protocol's state machine answers it positively, so
//     the slave sends the event and then the CONNECT's RES, and the new session starts as any
//     does (CAL/PAG locked, XCP page 0, no MTA). The master of the old session sees the event
//     (and its calibration commands now fail with ERR_ACCESS_LOCKED);
//   - no command arrived for `session_timeout_ms` (clock()): a master that vanished does not
//     leave the node connected and unlocked. The slave locks and disconnects.
//
// Activation: SET_CAL_PAGE with mode ECU (bit 0) and page 1 (staged) asks the node to make the
// staged set active. Answered RES when the set was validated, persisted and published (the
// tick switches at its next start); otherwise ERR with byte 2 = the rths::Status saying why:
//   ERR_PAGE_NOT_VALID   the staged set fails the activation check (CRC, layout, ...)
//   ERR_ACCESS_DENIED    a test runs and the set is not bumpless
//   ERR_CMD_BUSY         the previous activation has not been taken by the tick yet
//   ERR_GENERIC          persisting failed
//   ERR_ACCESS_LOCKED    calibration still locked
namespace rths::xcp {

struct XcpPacket {
  std::uint8_t length = 0;
  std::uint8_t data[kMaxCtoCanFd] = {};
};

struct XcpSlaveConfiguration {
  std::uint32_t tick_rate_hz = 0;
  const std::uint8_t* seed_key_secret = kDefaultSeedKeySecret;  // kSeedKeySecretLength bytes
  bool calibration_protected = true;  // false: no seed & key (bench use only)
  std::uint32_t seed_entropy = 0;     // mixed into the seed generator (e.g. a boot counter)
  std::uint8_t max_block_size = 42;   // MAX_BS: command packets (DOWNLOAD and DOWNLOAD_NEXT) a block may have
  std::uint8_t max_cto = kMaxCto;     // MAX_CTO = MAX_DTO: 8 on classic CAN, up to 64 on CAN FD
  CoefficientStore* store = nullptr;  // where activated sets persist
  std::uint8_t boot_source = 0;       // shown in the status block
  std::uint32_t session_timeout_ms = 0;  // a session idle this long ends (locked, disconnected); 0: never
};

// Most response packets one command can produce: UPLOAD of 255 bytes at 7 a packet (classic
// CAN; 5 packets of up to 63 on CAN FD).
inline constexpr int kMaxResponsePackets = 37;

class XcpSlave {
 public:
  XcpSlave(CalibrationPages& pages, const XcpSlaveConfiguration& configuration);

  // Handles one command packet. Returns how many response packets it produced (0 for the
  // packets of a download block before the last, and before CONNECT; 2 for a CONNECT that
  // ends a session: EV_SESSION_TERMINATED, then the RES).
  int handle(const std::uint8_t* packet, std::size_t length);

  // The time, in any millisecond count that only goes up (it may wrap at 2^32): commands are
  // stamped with the last value given. Ends a session idle for session_timeout_ms and then
  // returns 1: response(0) is the EV_SESSION_TERMINATED to send. Otherwise 0.
  int clock(std::uint32_t now_ms);
  const XcpPacket& response(int index) const { return responses_[index]; }

  // The node tells the slave whether a test runs (activations must then be bumpless).
  void set_test_running(bool running) { test_running_ = running; }

  bool connected() const { return connected_; }
  bool calibration_locked() const { return (protection_ & kResourceCalibrationPaging) != 0; }
  std::uint8_t xcp_page() const { return xcp_page_; }
  std::uint32_t sessions_taken_over() const { return sessions_taken_over_; }  // ended by a new CONNECT
  std::uint32_t sessions_timed_out() const { return sessions_timed_out_; }    // ended by the timeout

 private:
  struct Region {
    const std::uint8_t* read;  // nullptr: no such memory
    std::uint8_t* write;       // nullptr: read-only
    std::uint32_t size;        // bytes from the address to the end of its region
  };

  Region region_at(std::uint32_t address);
  void refresh_status_block();

  int answer_ok(std::uint8_t length);
  int answer_error(std::uint8_t code);
  int answer_error(std::uint8_t code, std::uint8_t detail);

  int connect(const std::uint8_t* packet, std::size_t length);
  void end_session();
  void reset_session_state();
  void put_session_terminated(XcpPacket& packet);
  int get_status();
  int get_comm_mode_info();
  int get_id(const std::uint8_t* packet, std::size_t length);
  int get_seed(const std::uint8_t* packet, std::size_t length);
  int unlock(const std::uint8_t* packet, std::size_t length);
  int set_mta(const std::uint8_t* packet, std::size_t length);
  int upload(std::uint8_t count);
  int short_upload(const std::uint8_t* packet, std::size_t length);
  int download(const std::uint8_t* packet, std::size_t length);
  int download_next(const std::uint8_t* packet, std::size_t length);
  int build_checksum(const std::uint8_t* packet, std::size_t length);
  int get_cal_page(const std::uint8_t* packet, std::size_t length);
  int set_cal_page(const std::uint8_t* packet, std::size_t length);

  std::uint32_t next_seed();

  CalibrationPages& pages_;
  XcpSlaveConfiguration configuration_;
  std::uint8_t max_data_in_command_ = kMaxCto - 2;   // DOWNLOAD / DOWNLOAD_NEXT payload
  std::uint8_t max_data_in_response_ = kMaxCto - 1;  // UPLOAD payload
  XcpPacket responses_[kMaxResponsePackets];

  bool connected_ = false;
  std::uint32_t now_ms_ = 0;
  std::uint32_t last_command_ms_ = 0;
  std::uint32_t sessions_taken_over_ = 0;
  std::uint32_t sessions_timed_out_ = 0;
  bool test_running_ = false;
  std::uint8_t protection_ = 0;
  std::uint8_t xcp_page_ = kActivePage;
  std::uint32_t mta_ = 0;
  bool mta_valid_ = false;

  bool seed_outstanding_ = false;
  std::uint32_t seed_ = 0;
  std::uint32_t seed_state_ = 0;

  // Master block mode: bytes still expected in the block under way (0: none).
  std::uint32_t block_remaining_ = 0;
  bool block_broken_ = false;  // the block under way failed; its remaining frames are ignored

  NodeStatusBlock status_block_{};
  char identification_[32] = {};
  std::uint32_t identification_length_ = 0;
};

}  // namespace rths::xcp
