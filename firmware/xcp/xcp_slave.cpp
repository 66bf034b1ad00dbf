#include "firmware/xcp/xcp_slave.hpp"

#include <cstring>

#include "firmware/core/crc32.hpp"

namespace rths::xcp {
namespace {

std::uint32_t read_le32(const std::uint8_t* bytes) {
  return std::uint32_t(bytes[0]) | (std::uint32_t(bytes[1]) << 8) | (std::uint32_t(bytes[2]) << 16) |
         (std::uint32_t(bytes[3]) << 24);
}

void write_le32(std::uint8_t* bytes, std::uint32_t value) {
  bytes[0] = std::uint8_t(value);
  bytes[1] = std::uint8_t(value >> 8);
  bytes[2] = std::uint8_t(value >> 16);
  bytes[3] = std::uint8_t(value >> 24);
}

// The XCP error for each reason an activation is refused (byte 2 of the ERR packet carries the
// Status itself, so the tool can say exactly which check failed).
std::uint8_t activation_error(Status status) {
  switch (status) {
    case Status::refused_while_running: return ERR_ACCESS_DENIED;
    case Status::activation_pending: return ERR_CMD_BUSY;
    case Status::store_failed: return ERR_GENERIC;
    default: return ERR_PAGE_NOT_VALID;
  }
}

}  // namespace

XcpSlave::XcpSlave(CalibrationPages& pages, const XcpSlaveConfiguration& configuration)
    : pages_(pages), configuration_(configuration) {
  seed_state_ = configuration.seed_entropy ^ 0x9E3779B9u;
  if (seed_state_ == 0) seed_state_ = 0x2545F491u;  // xorshift must not start at zero
  if (configuration_.seed_key_secret == nullptr) configuration_.seed_key_secret = kDefaultSeedKeySecret;
  if (configuration_.max_cto < kMaxCto) configuration_.max_cto = kMaxCto;
  if (configuration_.max_cto > kMaxCtoCanFd) configuration_.max_cto = kMaxCtoCanFd;
  max_data_in_command_ = std::uint8_t(configuration_.max_cto - 2);
  max_data_in_response_ = std::uint8_t(configuration_.max_cto - 1);
}

int XcpSlave::handle(const std::uint8_t* packet, std::size_t length) {
  if (packet == nullptr || length == 0) return 0;
  if (length > configuration_.max_cto) length = configuration_.max_cto;  // a frame's padding is no part of it
  const std::uint8_t command = packet[0];
  if (!connected_) return command == CONNECT ? connect(packet, length) : 0;
  last_command_ms_ = now_ms_;
  // Any command but DOWNLOAD_NEXT ends a download block under way: the master gave it up.
  if (command != DOWNLOAD_NEXT) {
    block_remaining_ = 0;
    block_broken_ = false;
  }

  switch (command) {
    case CONNECT: {
      // In a session: the old one ends (its master is told), then the CONNECT is answered.
      if (length < 2 || packet[1] > 1) return answer_error(ERR_CMD_SYNTAX);
      end_session();
      ++sessions_taken_over_;
      connect(packet, length);
      responses_[1] = responses_[0];
      put_session_terminated(responses_[0]);
      return 2;
    }
    case DISCONNECT:
      connected_ = false;
      seed_outstanding_ = false;
      return answer_ok(1);
    case GET_STATUS: return get_status();
    case SYNCH: return answer_error(ERR_CMD_SYNCH);
    case GET_COMM_MODE_INFO: return get_comm_mode_info();
    case GET_ID: return get_id(packet, length);
    case GET_SEED: return get_seed(packet, length);
    case UNLOCK: return unlock(packet, length);
    case SET_MTA: return set_mta(packet, length);
    case UPLOAD:
      if (length < 2) return answer_error(ERR_CMD_SYNTAX);
      return upload(packet[1]);
    case SHORT_UPLOAD: return short_upload(packet, length);
    case DOWNLOAD: return download(packet, length);
    case DOWNLOAD_NEXT: return download_next(packet, length);
    case BUILD_CHECKSUM: return build_checksum(packet, length);
    // The page commands belong to the CAL/PAG resource: refused while it is locked, like the
    // writes (the XCP page, too, is calibration state).
    case GET_CAL_PAGE:
      if (calibration_locked()) return answer_error(ERR_ACCESS_LOCKED);
      return get_cal_page(packet, length);
    case SET_CAL_PAGE:
      if (calibration_locked()) return answer_error(ERR_ACCESS_LOCKED);
      return set_cal_page(packet, length);
    default: return answer_error(ERR_CMD_UNKNOWN);
  }
}

int XcpSlave::answer_ok(std::uint8_t length) {
  responses_[0].data[0] = kPidResponse;
  responses_[0].length = length;
  return 1;
}

int XcpSlave::answer_error(std::uint8_t code) {
  responses_[0] = XcpPacket{};
  responses_[0].data[0] = kPidError;
  responses_[0].data[1] = code;
  responses_[0].length = 2;
  return 1;
}

int XcpSlave::answer_error(std::uint8_t code, std::uint8_t detail) {
  answer_error(code);
  responses_[0].data[2] = detail;
  responses_[0].length = 3;
  return 1;
}

XcpSlave::Region XcpSlave::region_at(std::uint32_t address) {
  if (address >= kCalibrationSegmentAddress && address - kCalibrationSegmentAddress < kCalibrationSegmentSize) {
    const std::uint32_t offset = address - kCalibrationSegmentAddress;
    const std::uint32_t left = kCalibrationSegmentSize - offset;
    if (xcp_page_ == kStagedPage) {
      auto* staged = reinterpret_cast<std::uint8_t*>(&pages_.staged()) + offset;
      return {staged, staged, left};
    }
    return {reinterpret_cast<const std::uint8_t*>(&pages_.active()) + offset, nullptr, left};
  }
  if (address >= kNodeStatusAddress && address - kNodeStatusAddress < sizeof(NodeStatusBlock)) {
    refresh_status_block();
    const std::uint32_t offset = address - kNodeStatusAddress;
    return {reinterpret_cast<const std::uint8_t*>(&status_block_) + offset, nullptr,
            std::uint32_t(sizeof(NodeStatusBlock)) - offset};
  }
  if (address >= kIdentificationAddress && address - kIdentificationAddress < identification_length_) {
    const std::uint32_t offset = address - kIdentificationAddress;
    return {reinterpret_cast<const std::uint8_t*>(identification_) + offset, nullptr, identification_length_ - offset};
  }
  return {nullptr, nullptr, 0};
}

void XcpSlave::refresh_status_block() {
  const CoefficientImage& active = pages_.active();
  status_block_.magic = kNodeStatusMagic;
  status_block_.active_crc32 = active.crc32;
  status_block_.active_design_id = active.design_id;
  status_block_.active_strategy = active.strategy;
  status_block_.active_layout_version = active.layout_version;
  status_block_.active_flags = active.flags;
  status_block_.activations = pages_.activations();
  status_block_.test_running = test_running_ ? 1 : 0;
  status_block_.activation_pending = pages_.activation_pending() ? 1 : 0;
  status_block_.last_activation_status = static_cast<std::uint8_t>(pages_.last_activation_status());
  status_block_.boot_source = configuration_.boot_source;
  status_block_.staged_crc32 = coefficient_image_crc(pages_.staged());
}

int XcpSlave::clock(std::uint32_t now_ms) {
  now_ms_ = now_ms;
  const std::uint32_t timeout = configuration_.session_timeout_ms;
  if (!connected_ || timeout == 0 || std::uint32_t(now_ms - last_command_ms_) < timeout) return 0;
  end_session();
  ++sessions_timed_out_;
  put_session_terminated(responses_[0]);
  return 1;
}

void XcpSlave::end_session() {
  connected_ = false;
  reset_session_state();
}

// What every session starts from and leaves behind: locked, XCP page 0, no MTA, no seed, no block.
void XcpSlave::reset_session_state() {
  protection_ = configuration_.calibration_protected ? kResourceCalibrationPaging : 0;
  xcp_page_ = kActivePage;
  mta_valid_ = false;
  seed_outstanding_ = false;
  block_remaining_ = 0;
  block_broken_ = false;
}

void XcpSlave::put_session_terminated(XcpPacket& packet) {
  packet = XcpPacket{};
  packet.data[0] = kPidEvent;
  packet.data[1] = kEventSessionTerminated;
  packet.length = 2;
}

int XcpSlave::connect(const std::uint8_t* packet, std::size_t length) {
  if (length < 2 || packet[1] > 1) return answer_error(ERR_CMD_SYNTAX);  // mode: 0 normal, 1 user
  connected_ = true;
  last_command_ms_ = now_ms_;
  reset_session_state();
  XcpPacket& r = responses_[0];
  r.data[0] = kPidResponse;
  r.data[1] = kResourceCalibrationPaging;
  r.data[2] = kCommModeSlaveBlockMode | kCommModeOptional;  // Intel, byte granularity
  r.data[3] = configuration_.max_cto;  // MAX_CTO
  r.data[4] = configuration_.max_cto;  // MAX_DTO (little-endian word)
  r.data[5] = 0;
  r.data[6] = kProtocolLayerVersion;
  r.data[7] = kTransportLayerVersion;
  r.length = 8;
  return 1;
}

int XcpSlave::get_status() {
  XcpPacket& r = responses_[0];
  r = XcpPacket{};
  r.data[0] = kPidResponse;
  r.data[1] = 0;  // session status: no store/DAQ requests pending
  r.data[2] = protection_;
  r.length = 6;   // reserved byte and session configuration id (0) follow
  return 1;
}

int XcpSlave::get_comm_mode_info() {
  XcpPacket& r = responses_[0];
  r = XcpPacket{};
  r.data[0] = kPidResponse;
  r.data[2] = kCommModeMasterBlockMode;
  r.data[4] = configuration_.max_block_size;  // MAX_BS
  r.data[5] = 0;                              // MIN_ST: no gap needed between block frames
  r.data[6] = 0;                              // QUEUE_SIZE: no interleaved mode
  r.data[7] = 0x10;                           // driver version 1.0
  r.length = 8;
  return 1;
}

int XcpSlave::get_id(const std::uint8_t* packet, std::size_t length) {
  if (length < 2) return answer_error(ERR_CMD_SYNTAX);
  const char* text = "";
  if (packet[1] == kIdAsciiText) text = "RTHS coefficient node";
  if (packet[1] == kIdAsamMc2FileName) text = "rths_coefficients";
  identification_length_ = static_cast<std::uint32_t>(std::strlen(text));
  std::memcpy(identification_, text, identification_length_);
  mta_ = kIdentificationAddress;
  mta_valid_ = true;
  XcpPacket& r = responses_[0];
  r = XcpPacket{};
  r.data[0] = kPidResponse;
  r.data[1] = 0;  // mode: read the text with UPLOAD from the MTA
  write_le32(&r.data[4], identification_length_);
  r.length = 8;
  return 1;
}

std::uint32_t XcpSlave::next_seed() {
  std::uint32_t x = seed_state_;
  x ^= x << 13;
  x ^= x >> 17;
  x ^= x << 5;
  seed_state_ = x;
  return x;
}

int XcpSlave::get_seed(const std::uint8_t* packet, std::size_t length) {
  if (length < 3) return answer_error(ERR_CMD_SYNTAX);
  const std::uint8_t mode = packet[1];
  const std::uint8_t resource = packet[2];
  if (mode == 1) return answer_error(ERR_SEQUENCE);  // the seed always fits one packet
  if (mode != 0) return answer_error(ERR_CMD_SYNTAX);
  if (resource != kResourceCalibrationPaging) return answer_error(ERR_OUT_OF_RANGE);
  XcpPacket& r = responses_[0];
  r = XcpPacket{};
  r.data[0] = kPidResponse;
  if (!calibration_locked()) {
    r.data[1] = 0;  // seed length 0: the resource is not protected
    r.length = 2;
    return 1;
  }
  seed_ = next_seed();
  seed_outstanding_ = true;
  r.data[1] = kSeedLength;
  write_le32(&r.data[2], seed_);
  r.length = 2 + kSeedLength;
  return 1;
}

int XcpSlave::unlock(const std::uint8_t* packet, std::size_t length) {
  if (length < 2) return answer_error(ERR_CMD_SYNTAX);
  if (!seed_outstanding_) return answer_error(ERR_SEQUENCE);
  seed_outstanding_ = false;  // one try per seed
  if (packet[1] != kKeyLength || length < 2 + kKeyLength) return answer_error(ERR_CMD_SYNTAX);
  if (read_le32(&packet[2]) != key_from_seed(seed_, configuration_.seed_key_secret)) {
    connected_ = false;  // the specification's answer to a wrong key: locked, and disconnected
    return answer_error(ERR_ACCESS_LOCKED);
  }
  protection_ &= std::uint8_t(~kResourceCalibrationPaging);
  XcpPacket& r = responses_[0];
  r.data[0] = kPidResponse;
  r.data[1] = protection_;
  r.length = 2;
  return 1;
}

int XcpSlave::set_mta(const std::uint8_t* packet, std::size_t length) {
  if (length < 8) return answer_error(ERR_CMD_SYNTAX);
  if (packet[3] != 0) return answer_error(ERR_OUT_OF_RANGE);  // address extension 0 only
  mta_ = read_le32(&packet[4]);
  mta_valid_ = true;
  return answer_ok(1);
}

int XcpSlave::upload(std::uint8_t count) {
  if (count == 0) return answer_error(ERR_CMD_SYNTAX);
  const Region region = mta_valid_ ? region_at(mta_) : Region{nullptr, nullptr, 0};
  if (region.read == nullptr || count > region.size) return answer_error(ERR_OUT_OF_RANGE);
  int packets = 0;
  for (std::uint32_t sent = 0; sent < count; sent += max_data_in_response_) {
    const std::uint32_t chunk = count - sent < max_data_in_response_ ? count - sent : max_data_in_response_;
    XcpPacket& r = responses_[packets++];
    r.data[0] = kPidResponse;
    std::memcpy(&r.data[1], region.read + sent, chunk);
    r.length = std::uint8_t(1 + chunk);
  }
  mta_ += count;
  return packets;
}

int XcpSlave::short_upload(const std::uint8_t* packet, std::size_t length) {
  if (length < 8) return answer_error(ERR_CMD_SYNTAX);
  const std::uint8_t count = packet[1];
  if (count == 0 || count > max_data_in_response_ || packet[3] != 0) return answer_error(ERR_OUT_OF_RANGE);
  mta_ = read_le32(&packet[4]);
  mta_valid_ = true;
  return upload(count);
}

int XcpSlave::download(const std::uint8_t* packet, std::size_t length) {
  if (calibration_locked()) return answer_error(ERR_ACCESS_LOCKED);
  if (length < 2 || packet[1] == 0) return answer_error(ERR_CMD_SYNTAX);
  const std::uint8_t count = packet[1];
  // A block is at most MAX_BS command packets (the DOWNLOAD and its DOWNLOAD_NEXT frames).
  if (count > max_data_in_command_ * std::uint32_t(configuration_.max_block_size)) return answer_error(ERR_OUT_OF_RANGE);
  const std::uint8_t in_this_packet = count < max_data_in_command_ ? count : max_data_in_command_;
  if (length < 2u + in_this_packet) return answer_error(ERR_CMD_SYNTAX);
  const Region region = mta_valid_ ? region_at(mta_) : Region{nullptr, nullptr, 0};
  if (region.read == nullptr || count > region.size) return answer_error(ERR_OUT_OF_RANGE);
  if (region.write == nullptr) return answer_error(ERR_WRITE_PROTECTED);
  std::memcpy(region.write, &packet[2], in_this_packet);
  mta_ += in_this_packet;
  block_remaining_ = count - in_this_packet;
  return block_remaining_ == 0 ? answer_ok(1) : 0;
}

int XcpSlave::download_next(const std::uint8_t* packet, std::size_t length) {
  // The rest of a block that was already answered with an error: one error a block is enough
  // (answering each of up to MAX_BS frames would only flood the bus and the master's queue,
  // where late errors are taken for the answers to the master's next commands).
  if (block_broken_) return 0;
  block_broken_ = true;  // until this frame proves good
  // No block under way (its DOWNLOAD was lost): the same, one error for the whole run.
  if (block_remaining_ == 0) return answer_error(ERR_SEQUENCE);
  const std::uint32_t expected = block_remaining_;
  block_remaining_ = 0;
  if (length < 2) return answer_error(ERR_CMD_SYNTAX);
  if (packet[1] != expected) {
    // A lost or repeated frame: the block is void; byte 2 says how many elements were expected.
    return answer_error(ERR_SEQUENCE, std::uint8_t(expected));
  }
  const std::uint8_t in_this_packet = expected < max_data_in_command_ ? std::uint8_t(expected) : max_data_in_command_;
  if (length < 2u + in_this_packet) return answer_error(ERR_CMD_SYNTAX);
  // The whole block's range was checked by DOWNLOAD, and nothing can change the page or the
  // MTA within a block (any other command ends it).
  const Region region = region_at(mta_);
  if (region.write == nullptr || in_this_packet > region.size) return answer_error(ERR_OUT_OF_RANGE);
  std::memcpy(region.write, &packet[2], in_this_packet);
  mta_ += in_this_packet;
  block_broken_ = false;
  block_remaining_ = expected - in_this_packet;
  return block_remaining_ == 0 ? answer_ok(1) : 0;
}

int XcpSlave::build_checksum(const std::uint8_t* packet, std::size_t length) {
  if (length < 8) return answer_error(ERR_CMD_SYNTAX);
  const std::uint32_t size = read_le32(&packet[4]);
  const Region region = mta_valid_ ? region_at(mta_) : Region{nullptr, nullptr, 0};
  if (region.read == nullptr || size == 0 || size > region.size) {
    // The specification's ERR_OUT_OF_RANGE for BUILD_CHECKSUM carries the largest block size
    // allowed at the MTA in bytes 4..7.
    answer_error(ERR_OUT_OF_RANGE);
    XcpPacket& r = responses_[0];
    write_le32(&r.data[4], region.size);
    r.length = 8;
    return 1;
  }
  const std::uint32_t checksum = crc32(region.read, size);
  mta_ += size;
  XcpPacket& r = responses_[0];
  r = XcpPacket{};
  r.data[0] = kPidResponse;
  r.data[1] = kChecksumCrc32;
  write_le32(&r.data[4], checksum);
  r.length = 8;
  return 1;
}

int XcpSlave::get_cal_page(const std::uint8_t* packet, std::size_t length) {
  if (length < 3) return answer_error(ERR_CMD_SYNTAX);
  if (packet[2] != 0) return answer_error(ERR_SEGMENT_NOT_VALID);
  std::uint8_t page = 0;
  if (packet[1] == kPageModeEcu) {
    page = kActivePage;  // the tick always runs the active page
  } else if (packet[1] == kPageModeXcp) {
    page = xcp_page_;
  } else {
    return answer_error(ERR_MODE_NOT_VALID);
  }
  XcpPacket& r = responses_[0];
  r = XcpPacket{};
  r.data[0] = kPidResponse;
  r.data[3] = page;
  r.length = 4;
  return 1;
}

int XcpSlave::set_cal_page(const std::uint8_t* packet, std::size_t length) {
  if (length < 4) return answer_error(ERR_CMD_SYNTAX);
  const std::uint8_t mode = packet[1];
  const std::uint8_t segment = packet[2];
  const std::uint8_t page = packet[3];
  if ((mode & ~(kPageModeEcu | kPageModeXcp | kPageModeAllSegments)) != 0 || (mode & (kPageModeEcu | kPageModeXcp)) == 0)
    return answer_error(ERR_MODE_NOT_VALID);
  if ((mode & kPageModeAllSegments) == 0 && segment != 0) return answer_error(ERR_SEGMENT_NOT_VALID);
  if (page != kActivePage && page != kStagedPage) return answer_error(ERR_PAGE_NOT_VALID);
  if ((mode & kPageModeEcu) && page == kStagedPage) {
    ActivationRequest request;
    request.test_running = test_running_;
    request.tick_rate_hz = configuration_.tick_rate_hz;
    request.store = configuration_.store;
    const Status status = pages_.activate_staged(request);
    if (status != Status::ok) return answer_error(activation_error(status), static_cast<std::uint8_t>(status));
  }
  if (mode & kPageModeXcp) xcp_page_ = page;
  return answer_ok(1);
}

}  // namespace rths::xcp
