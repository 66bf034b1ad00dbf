#include "host-tools/upload/xcp_master.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <thread>

#include "firmware/core/status.hpp"
#include "firmware/xcp/xcp_seed_key.hpp"

namespace rths::host {
namespace {

using namespace rths::xcp;

void put_le32(std::vector<std::uint8_t>& bytes, std::uint32_t value) {
  for (int i = 0; i < 4; ++i) bytes.push_back(std::uint8_t(value >> (8 * i)));
}

std::uint32_t get_le32(const std::uint8_t* bytes) {
  return std::uint32_t(bytes[0]) | (std::uint32_t(bytes[1]) << 8) | (std::uint32_t(bytes[2]) << 16) |
         (std::uint32_t(bytes[3]) << 24);
}

std::string hex(std::uint32_t value) {
  char text[16];
  std::snprintf(text, sizeof(text), "0x%X", value);
  return text;
}

// Refusals worth repeating: the node was busy, or a block lost a frame on the way.
bool retryable(const XcpFailure& failure) {
  if (failure.kind == XcpFailure::Kind::session_lost) return false;
  if (failure.kind == XcpFailure::Kind::no_response || failure.kind == XcpFailure::Kind::protocol) return true;
  return failure.error_code == ERR_CMD_BUSY || failure.error_code == ERR_SEQUENCE;
}

// Refusals that a damaged frame explains as well as a real refusal does: one bit flipped in
// SET_MTA gives ERR_OUT_OF_RANGE, a frame turned into CONNECT resets the page (ERR_WRITE_
// PROTECTED) and the lock (ERR_ACCESS_LOCKED), a flipped bit in an ERR packet gives an unknown
// code. For data transfers every refusal is repeated (a real one repeats and is then reported).
// For the activation, the node's verdicts on the set (page not valid, access denied while
// running, generic = store failed) are final.
bool transient_refusal(const XcpFailure& failure, RefusalPolicy policy) {
  if (failure.kind != XcpFailure::Kind::refused || policy == RefusalPolicy::final_refusals) return false;
  if (policy == RefusalPolicy::activation)
    return failure.error_code != ERR_PAGE_NOT_VALID && failure.error_code != ERR_ACCESS_DENIED &&
           failure.error_code != ERR_GENERIC;
  return true;
}

}  // namespace

void XcpMaster::send(const std::vector<std::uint8_t>& command) {
  CanFrame frame;
  frame.id = options_.identifiers.command_id;
  frame.extended = options_.identifiers.extended;
  frame.fd = options_.format.fd;
  frame.bit_rate_switch = options_.format.fd && options_.format.bit_rate_switch;
  frame.length = std::uint8_t(frame.fd ? can_fd_length_at_least(command.size()) : command.size());
  for (std::size_t i = 0; i < command.size(); ++i) frame.data[i] = command[i];  // CAN FD padding stays 0
  if (command[0] == CONNECT) {
    connect_sent_at_ = std::chrono::steady_clock::now();
    if (in_session_) ++connects_in_session_;  // each may end a session of ours: one event
  }
  if (!port_.send(frame, options_.timeout_ms)) {
    const std::string health = port_.health();
    throw XcpFailure(XcpFailure::Kind::no_response, std::string("cannot send ") + command_name(command[0]) +
                                                        ": the CAN transmit queue stays full" +
                                                        (health.empty() ? "" : " (" + health + ")"));
  }
}

void XcpMaster::drain() {
  CanFrame stale;
  for (int frames = 0; frames < 1000 && port_.receive(stale, 0); ++frames) {
    note_event(stale);  // bounded: a babbling node must not keep the master here
  }
}

void XcpMaster::note_event(const CanFrame& frame) {
  if (frame.id != options_.identifiers.response_id || frame.extended != options_.identifiers.extended || frame.length < 2 ||
      frame.data[0] != kPidEvent || frame.data[1] != kEventSessionTerminated || !in_session_)
    return;
  // An event up to the first answer after this master's own CONNECT, or within a command timeout
  // of sending one, is that CONNECT's doing (it ended the session before it, or a duplicate of
  // it did): not this session's end. So is one event for each CONNECT this master sent during
  // its session (a reconnect after a lost frame), however late it comes (a slow or reordering
  // bus): only an event beyond those is another master's, or the timeout's.
  if (connect_echo_window_ ||
      std::chrono::steady_clock::now() - connect_sent_at_ < std::chrono::milliseconds(options_.timeout_ms))
    return;
  if (events_explained_ < connects_in_session_) {
    ++events_explained_;
    return;
  }
  session_lost_ = true;
}

[[noreturn]] void XcpMaster::session_lost() {
  throw XcpFailure(XcpFailure::Kind::session_lost,
                   "the node ended this session (EV_SESSION_TERMINATED): another master connected, or the session was idle "
                   "longer than the node's inactivity timeout; stopped without sending anything more");
}

std::vector<XcpPacket> XcpMaster::exchange(const std::vector<std::uint8_t>& command, int responses) {
  if (std::chrono::steady_clock::now() > give_up_at_)
    throw XcpFailure(XcpFailure::Kind::out_of_time, "gave up: the session took longer than " +
                                                        std::to_string(options_.total_timeout_s) + " s (--total-timeout-s)");
  drain();  // a late answer to an earlier, given-up command must not be taken for this one's
  if (session_lost_) session_lost();
  if (command[0] != DOWNLOAD && command[0] != DOWNLOAD_NEXT) mta_after_block_.reset();
  send(command);
  std::vector<XcpPacket> packets;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(options_.timeout_ms);
  while (int(packets.size()) < responses) {
    const auto now = std::chrono::steady_clock::now();
    // Rounded up, so that a wait shorter than a millisecond still waits instead of giving up.
    const long left_ms = long((std::chrono::duration_cast<std::chrono::microseconds>(deadline - now).count() + 999) / 1000);
    CanFrame frame;
    if (now >= deadline || !port_.receive(frame, int(left_ms))) {
      const std::string health = port_.health();
      throw XcpFailure(XcpFailure::Kind::no_response,
                       std::string("no response to ") + command_name(command[0]) + " within " +
                           std::to_string(options_.timeout_ms) + " ms" + (health.empty() ? "" : " (" + health + ")"));
    }
    if (frame.id != options_.identifiers.response_id || frame.extended != options_.identifiers.extended ||
        frame.length == 0)
      continue;
    if (command[0] != CONNECT) note_event(frame);  // a CONNECT of ours ends the session it replaces
    if (session_lost_) session_lost();
    XcpPacket packet;
    packet.length = frame.length;
    for (int i = 0; i < frame.length; ++i) packet.data[i] = frame.data[i];
    // ERR_CMD_SYNCH answers only SYNCH: for any other command it is a late answer to an
    // earlier SYNCH, not this command's.
    if (packet.data[0] == kPidError && packet.length >= 2 && packet.data[1] == ERR_CMD_SYNCH && command[0] != SYNCH)
      continue;
    if (packet.data[0] == kPidError) refused(command, packet);
    if (packet.data[0] != kPidResponse) continue;  // events and service requests: not ours
    packets.push_back(packet);
  }
  in_session_ = in_session_ || command[0] == CONNECT;
  connect_echo_window_ = command[0] == CONNECT;
  return packets;
}

void XcpMaster::refused(const std::vector<std::uint8_t>& command, const XcpPacket& packet) {
  const std::uint8_t code = packet.length > 1 ? packet.data[1] : 0xFF;
  const std::uint8_t detail = packet.length > 2 ? packet.data[2] : 0;
  std::string message = std::string(command_name(command[0])) + " refused by the node: " + describe_error(code);
  throw XcpFailure(XcpFailure::Kind::refused, message, code, detail);
}

bool XcpMaster::synch() {
  bool answered = false;
  try {
    exchange({SYNCH}, 1);
    answered = true;  // a RES to SYNCH: a damaged frame, but the node is there
  } catch (const XcpFailure& failure) {
    if (failure.kind == XcpFailure::Kind::out_of_time || failure.kind == XcpFailure::Kind::session_lost) throw;
    // ERR_CMD_SYNCH is the normal answer; any other answer still shows the node is there.
    answered = failure.kind != XcpFailure::Kind::no_response;
  }
  drain_late_frames();
  return answered;
}

void XcpMaster::drain_late_frames() {
  // Let late frames of the abandoned command arrive and discard them, so that the repeat is
  // not answered by its predecessor's response (XCP on CAN has no sequence numbers). They may
  // also be the node's answers to another master's commands still in flight: that master's
  // block goes on arriving after our CONNECT took the node over, and each of its frames is
  // answered with an error that looks like ours. Wait for the bus to go quiet.
  const int quiet_ms = std::max(1, options_.timeout_ms / 4);
  CanFrame late;
  for (int frames = 0; frames < 1000 && port_.receive(late, quiet_ms); ++frames) note_event(late);
  if (session_lost_) session_lost();
}

void XcpMaster::restore_session() {
  // Each step is tried a few times on its own: on a bad bus a one-shot restore rarely gets
  // all of its five exchanges through.
  auto step = [&](auto&& exchange_step) {
    for (int attempt = 0; attempt < 3; ++attempt) {
      try {
        return exchange_step();
      } catch (const XcpFailure& failure) {
        if (failure.kind == XcpFailure::Kind::out_of_time || failure.kind == XcpFailure::Kind::session_lost) throw;
      }
    }
    throw XcpFailure(XcpFailure::Kind::no_response, "session restore failed");
  };
  try {
    step([&] {
      const XcpPacket r = exchange({CONNECT, 0x00}, 1)[0];
      if (r.length < 8) throw XcpFailure(XcpFailure::Kind::protocol, "short CONNECT response");
      return 0;
    });
    const bool locked = step([&] {
      const XcpPacket status = exchange({GET_STATUS}, 1)[0];
      if (status.length < 3) throw XcpFailure(XcpFailure::Kind::protocol, "short GET_STATUS response");
      return (status.data[2] & kResourceCalibrationPaging) != 0;
    });
    if (locked && secret_ != nullptr) {
      step([&] {
        const XcpPacket seed = exchange({GET_SEED, 0x00, kResourceCalibrationPaging}, 1)[0];
        if (seed.length < 2 + kSeedLength || seed.data[1] != kSeedLength)
          throw XcpFailure(XcpFailure::Kind::protocol, "bad seed");
        std::vector<std::uint8_t> command{UNLOCK, std::uint8_t(kKeyLength)};
        put_le32(command, key_from_seed(get_le32(&seed.data[2]), secret_));
        try {
          exchange(command, 1);
        } catch (const XcpFailure& failure) {
          // A damaged key is refused and disconnects the node: connect again for the next try.
          if (failure.kind == XcpFailure::Kind::refused) exchange({CONNECT, 0x00}, 1);
          throw;
        }
        return 0;
      });
    }
    if (xcp_page_ >= 0)
      step([&] {
        exchange({SET_CAL_PAGE, kPageModeXcp, 0x00, std::uint8_t(xcp_page_)}, 1);
        return 0;
      });
  } catch (const XcpFailure& failure) {
    if (failure.kind == XcpFailure::Kind::out_of_time || failure.kind == XcpFailure::Kind::session_lost) throw;
    // Otherwise the repeated command fails and says why.
  }
}

bool XcpMaster::recover(const XcpFailure& failure, RefusalPolicy policy) {
  const bool transient = transient_refusal(failure, policy);
  if (!(retryable(failure) || transient)) return false;
  ++retries_used_;
  if (failure.kind == XcpFailure::Kind::refused && failure.error_code == ERR_CMD_BUSY)
    std::this_thread::sleep_for(std::chrono::milliseconds(options_.timeout_ms));
  // Resynchronise; a node that does not answer SYNCH may have dropped the session. A refusal
  // may be an answer to someone else's frame (can_uml_two_masters: master A's DOWNLOAD_NEXT
  // frames, delayed by a relay, were refused as locked while master B waited for its own
  // answers, and B's eleven quick reconnects all fell inside A's tail): drain before restoring.
  if (transient) drain_late_frames();
  if (transient || !synch()) restore_session();
  return true;
}

[[noreturn]] void XcpMaster::give_up(const char* what, const XcpFailure& failure, int attempts) {
  std::string message = std::string(what) + ": " + failure.what();
  if (attempts > 1) message += " (after " + std::to_string(attempts) + " attempts)";
  throw XcpFailure(failure.kind, message, failure.error_code, failure.detail);
}

template <class Unit>
auto XcpMaster::with_retries(const char* what, Unit unit, RefusalPolicy policy) -> decltype(unit()) {
  for (int attempt = 0;; ++attempt) {
    try {
      return unit();
    } catch (const XcpFailure& failure) {
      if (attempt >= options_.retries || !recover(failure, policy)) give_up(what, failure, attempt + 1);
    }
  }
}

XcpConnection XcpMaster::connect() {
  return with_retries("connect", [&] {
    const XcpPacket r = exchange({CONNECT, 0x00}, 1)[0];
    if (r.length < 8) throw XcpFailure(XcpFailure::Kind::protocol, "CONNECT response has " + std::to_string(r.length) + " bytes, expected 8");
    XcpConnection c;
    c.resources = r.data[1];
    c.comm_mode_basic = r.data[2];
    c.max_cto = r.data[3];
    c.max_dto = std::uint16_t(r.data[4] | (r.data[5] << 8));
    if (c.comm_mode_basic & kCommModeMotorolaByteOrder)
      throw XcpFailure(XcpFailure::Kind::protocol, "the node uses Motorola byte order; this tool speaks Intel only");
    if ((c.comm_mode_basic & 0x06) != 0)
      throw XcpFailure(XcpFailure::Kind::protocol, "the node's address granularity is not BYTE");
    if (!options_.format.fd && c.max_cto != kMaxCto)
      throw XcpFailure(XcpFailure::Kind::protocol, "the node's MAX_CTO is " + std::to_string(c.max_cto) +
                                                       ", expected 8 on classic CAN (a CAN FD node? --fd)");
    if (options_.format.fd && (c.max_cto < kMaxCto || c.max_cto > kMaxCtoCanFd))
      throw XcpFailure(XcpFailure::Kind::protocol, "the node's MAX_CTO is " + std::to_string(c.max_cto) + ", expected 8..64");
    if (!(c.resources & kResourceCalibrationPaging))
      throw XcpFailure(XcpFailure::Kind::protocol, "the node offers no calibration resource (CAL/PAG)");
    // Our CONNECT may just have taken the node over from another master whose frames are still
    // in flight (can_uml_two_masters: master A's DOWNLOAD, 2 ms late through a relay, reached
    // the node after B's CONNECT and was refused as locked 2 ms after B's CONNECT answer; B
    // drained before sending GET_COMM_MODE_INFO, but that refusal reached B's socket 0.6 ms
    // after the drain and was taken for GET_COMM_MODE_INFO's answer). XCP on CAN answers
    // carry no master or sequence number: wait for the bus to go quiet before the next command.
    drain_late_frames();
    if (c.comm_mode_basic & kCommModeOptional) {
      const XcpPacket info = exchange({GET_COMM_MODE_INFO}, 1)[0];
      if (info.length >= 6 && (info.data[2] & kCommModeMasterBlockMode)) c.max_block_size = info.data[4];
    }
    const XcpPacket status = exchange({GET_STATUS}, 1)[0];
    c.protection = status.length >= 3 ? status.data[2] : 0xFF;
    connection_ = c;
    return c;
  }, RefusalPolicy::final_refusals);
}

void XcpMaster::disconnect() {
  if (session_lost_) return;  // the session is another master's now
  try {
    exchange({DISCONNECT}, 1);
  } catch (const XcpFailure&) {
    // Leaving anyway; the node drops the session on the next CONNECT or its timeout.
  }
  in_session_ = false;
}

std::uint8_t XcpMaster::get_status_protection() {
  return with_retries("get status", [&] {
    const XcpPacket r = exchange({GET_STATUS}, 1)[0];
    if (r.length < 3) throw XcpFailure(XcpFailure::Kind::protocol, "GET_STATUS response too short");
    return r.data[2];
  });
}

std::string XcpMaster::get_id(std::uint8_t type) {
  std::uint32_t length = with_retries("get id", [&] {
    const XcpPacket r = exchange({GET_ID, type}, 1)[0];
    if (r.length < 8) throw XcpFailure(XcpFailure::Kind::protocol, "GET_ID response too short");
    return get_le32(&r.data[4]);
  });
  if (length == 0) return "";
  if (length > 255) throw XcpFailure(XcpFailure::Kind::protocol, "GET_ID text of " + std::to_string(length) + " bytes");
  const std::vector<std::uint8_t> text = upload(kIdentificationAddress, length);
  return std::string(text.begin(), text.end());
}

void XcpMaster::unlock_calibration(const std::uint8_t* secret) {
  // The key is kept for restore_session whatever this session needed: a reconnect locks the node
  // again, and a "not protected" answer to GET_SEED may have been a stale frame taken for it
  // (can_uml_two_masters, once: master B then never unlocked, and every retry was refused as
  // locked). restore_session unlocks only when GET_STATUS says the node is locked.
  secret_ = secret;
  for (int attempt = 0;; ++attempt) {
    try {
      with_retries("unlock", [&] {
        const XcpPacket seed_packet = exchange({GET_SEED, 0x00, kResourceCalibrationPaging}, 1)[0];
        if (seed_packet.length < 2) throw XcpFailure(XcpFailure::Kind::protocol, "GET_SEED response too short");
        if (seed_packet.data[1] == 0) return 0;  // not protected
        if (seed_packet.data[1] != kSeedLength || seed_packet.length < 2 + kSeedLength)
          throw XcpFailure(XcpFailure::Kind::protocol, "GET_SEED gave a seed of " + std::to_string(seed_packet.data[1]) +
                                                           " bytes, expected 4");
        const std::uint32_t key = key_from_seed(get_le32(&seed_packet.data[2]), secret);
        std::vector<std::uint8_t> command{UNLOCK, std::uint8_t(kKeyLength)};
        put_le32(command, key);
        const XcpPacket r = exchange(command, 1)[0];
        if (r.length >= 2 && (r.data[1] & kResourceCalibrationPaging))
          throw XcpFailure(XcpFailure::Kind::protocol, "UNLOCK answered but calibration is still locked");
        return 0;
      }, RefusalPolicy::final_refusals);
      return;
    } catch (const XcpFailure& failure) {
      // A wrong key disconnects the node. A corrupted frame looks the same, so reconnect and try
      // again before calling the key wrong.
      if (failure.kind != XcpFailure::Kind::refused || failure.error_code != ERR_ACCESS_LOCKED || attempt >= options_.retries)
        throw XcpFailure(failure.kind,
                         failure.error_code == ERR_ACCESS_LOCKED
                             ? std::string(failure.what()) + ": the key was refused (does the seed & key secret match the node's?)"
                             : failure.what(),
                         failure.error_code, failure.detail);
      ++retries_used_;
      connect();
    }
  }
}

void XcpMaster::set_cal_page(std::uint8_t mode, std::uint8_t page) {
  with_retries("set calibration page", [&] {
    exchange({SET_CAL_PAGE, mode, 0x00, page}, 1);
    if (mode & kPageModeXcp) xcp_page_ = page;
    return 0;
  }, (mode & kPageModeEcu) ? RefusalPolicy::activation : RefusalPolicy::data_transfer);
}

std::uint8_t XcpMaster::get_cal_page(std::uint8_t mode) {
  return with_retries("get calibration page", [&] {
    const XcpPacket r = exchange({GET_CAL_PAGE, mode, 0x00}, 1)[0];
    if (r.length < 4) throw XcpFailure(XcpFailure::Kind::protocol, "GET_CAL_PAGE response too short");
    return r.data[3];
  });
}

void XcpMaster::set_mta(std::uint32_t address) {
  std::vector<std::uint8_t> command{SET_MTA, 0, 0, 0};
  put_le32(command, address);
  exchange(command, 1);
}

void XcpMaster::download(std::uint32_t address, const std::vector<std::uint8_t>& bytes,
                         const std::function<void(std::size_t, std::size_t)>& progress) {
  const std::size_t kPayload = std::size_t(connection_.max_cto) - 2;
  // A block is at most MAX_BS command packets (the DOWNLOAD and its DOWNLOAD_NEXT frames) and
  // at most 255 bytes (n is a byte).
  const std::size_t largest_block = connection_.max_block_size == 0
                                        ? kPayload
                                        : std::min<std::size_t>(255 / kPayload * kPayload, kPayload * connection_.max_block_size);
  // One lost, repeated or damaged frame voids a whole block, so on a bad bus long blocks rarely
  // get through: the block halves after each failure (down to one DOWNLOAD) and doubles again
  // after four clean blocks.
  std::size_t block_limit = largest_block;
  int clean_blocks = 0;
  for (std::size_t offset = 0; offset < bytes.size();) {
    std::size_t block = std::min(block_limit, bytes.size() - offset);
    for (int attempt = 0;; ++attempt) {
      try {
        send_block(address + std::uint32_t(offset), bytes.data() + offset, block);
        break;
      } catch (const XcpFailure& failure) {
        const std::string what = "download block at offset " + std::to_string(offset);
        if (attempt >= options_.retries || !recover(failure, RefusalPolicy::data_transfer)) give_up(what.c_str(), failure, attempt + 1);
        block_limit = std::max(kPayload, block_limit / 2 / kPayload * kPayload);
        block = std::min(block_limit, bytes.size() - offset);
        clean_blocks = 0;
      }
    }
    offset += block;
    if (++clean_blocks >= 4 && block_limit < largest_block) {
      block_limit = std::min(largest_block, block_limit * 2);
      clean_blocks = 0;
    }
    if (progress) progress(offset, bytes.size());
  }
}

void XcpMaster::send_block(std::uint32_t address, const std::uint8_t* data, std::size_t size) {
  const std::size_t kPayload = std::size_t(connection_.max_cto) - 2;
  if (mta_after_block_ != address) set_mta(address);
  mta_after_block_.reset();  // until this block's answer
  std::size_t sent = 0;
  while (sent < size) {
    const std::size_t chunk = std::min(kPayload, size - sent);
    std::vector<std::uint8_t> command{std::uint8_t(sent == 0 ? DOWNLOAD : DOWNLOAD_NEXT), std::uint8_t(size - sent)};
    command.insert(command.end(), data + sent, data + sent + chunk);
    sent += chunk;
    if (sent == size) {
      exchange(command, 1);
      mta_after_block_ = address + std::uint32_t(size);
      return;
    }
    send(command);  // no answer inside a block, except an error: stop sending into a void block
    CanFrame early;
    while (port_.receive(early, 0)) {
      note_event(early);
      if (session_lost_) session_lost();
      if (early.id == options_.identifiers.response_id && early.length >= 2 && early.data[0] == kPidError) {
        XcpPacket packet;
        packet.length = early.length;
        std::memcpy(packet.data, early.data, early.length);
        refused(command, packet);
      }
    }
  }
}

std::vector<std::uint8_t> XcpMaster::upload(std::uint32_t address, std::size_t size) {
  const std::size_t kPayload = std::size_t(connection_.max_cto) - 1;
  const bool block_mode = connection_.comm_mode_basic & kCommModeSlaveBlockMode;
  // n is a byte: 252 = 36 packets of 7 (classic), 4 of 63 (CAN FD).
  const std::size_t largest_request = block_mode ? 255 / kPayload * kPayload : kPayload;
  // As for downloads: a long slave block is lost with any one of its frames, so the request
  // halves after a failure and doubles again after four clean ones.
  std::size_t request_limit = largest_request;
  int clean_requests = 0;
  std::vector<std::uint8_t> bytes;
  for (std::size_t offset = 0; offset < size;) {
    for (int attempt = 0;; ++attempt) {
      const std::size_t count = std::min(request_limit, size - offset);
      try {
        set_mta(address + std::uint32_t(offset));
        const int expected = int((count + kPayload - 1) / kPayload);
        const std::vector<XcpPacket> answer = exchange({UPLOAD, std::uint8_t(count)}, expected);
        // The length comes from the request: XCP on CAN lets a slave pad every frame (to 8
        // bytes, or to the next CAN FD length), so a frame's DLC may exceed its packet.
        std::vector<std::uint8_t> chunk;
        for (const XcpPacket& packet : answer) {
          const std::size_t wanted = std::min(kPayload, count - chunk.size());
          if (std::size_t(packet.length) < 1 + wanted)
            throw XcpFailure(XcpFailure::Kind::protocol, "UPLOAD response packet of " + std::to_string(packet.length) +
                                                             " bytes, expected " + std::to_string(1 + wanted) + " or more");
          chunk.insert(chunk.end(), packet.data + 1, packet.data + 1 + wanted);
        }
        bytes.insert(bytes.end(), chunk.begin(), chunk.end());
        offset += count;
        break;
      } catch (const XcpFailure& failure) {
        if (attempt >= options_.retries || !recover(failure, RefusalPolicy::data_transfer))
          give_up(("upload at offset " + std::to_string(offset)).c_str(), failure, attempt + 1);
        request_limit = std::max(kPayload, request_limit / 2 / kPayload * kPayload);
        clean_requests = 0;
      }
    }
    if (++clean_requests >= 4 && request_limit < largest_request) {
      request_limit = std::min(largest_request, request_limit * 2);
      clean_requests = 0;
    }
  }
  return bytes;
}

std::uint32_t XcpMaster::build_checksum_crc32(std::uint32_t address, std::uint32_t size) {
  return with_retries("checksum", [&] {
    set_mta(address);
    std::vector<std::uint8_t> command{BUILD_CHECKSUM, 0, 0, 0};
    put_le32(command, size);
    const XcpPacket r = exchange(command, 1)[0];
    if (r.length < 8) throw XcpFailure(XcpFailure::Kind::protocol, "BUILD_CHECKSUM response too short");
    if (r.data[1] != kChecksumCrc32)
      throw XcpFailure(XcpFailure::Kind::protocol, "BUILD_CHECKSUM type " + hex(r.data[1]) + ", expected XCP_CRC_32 (0x9)");
    return get_le32(&r.data[4]);
  });
}

}  // namespace rths::host
