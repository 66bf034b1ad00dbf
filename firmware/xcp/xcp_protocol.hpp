#pragma once
#include <cstdint>
// ASAM MCD-1 XCP 1.x protocol-layer constants used by this project's slave and master, named as
// in the specification (part 2, "Protocol Layer Specification"). Transport: XCP on CAN, one XCP
// packet per CAN frame, Intel byte order, byte address granularity; MAX_CTO = MAX_DTO = 8 on
// classic CAN, up to 64 on CAN FD.
namespace rths::xcp {

// Packet identifiers, slave -> master.
inline constexpr std::uint8_t kPidResponse = 0xFF;  // RES
inline constexpr std::uint8_t kPidError = 0xFE;     // ERR
inline constexpr std::uint8_t kPidEvent = 0xFD;     // EV
inline constexpr std::uint8_t kPidService = 0xFC;   // SERV

// Command codes, master -> slave (standard, calibration and page-switching groups).
enum Command : std::uint8_t {
  CONNECT = 0xFF,
  DISCONNECT = 0xFE,
  GET_STATUS = 0xFD,
  SYNCH = 0xFC,
  GET_COMM_MODE_INFO = 0xFB,
  GET_ID = 0xFA,
  SET_REQUEST = 0xF9,
  GET_SEED = 0xF8,
  UNLOCK = 0xF7,
  SET_MTA = 0xF6,
  UPLOAD = 0xF5,
  SHORT_UPLOAD = 0xF4,
  BUILD_CHECKSUM = 0xF3,
  TRANSPORT_LAYER_CMD = 0xF2,
  USER_CMD = 0xF1,
  DOWNLOAD = 0xF0,
  DOWNLOAD_NEXT = 0xEF,
  DOWNLOAD_MAX = 0xEE,
  SHORT_DOWNLOAD = 0xED,
  MODIFY_BITS = 0xEC,
  SET_CAL_PAGE = 0xEB,
  GET_CAL_PAGE = 0xEA,
};

// Error codes carried in ERR packets (byte 1).
enum ErrorCode : std::uint8_t {
  ERR_CMD_SYNCH = 0x00,
  ERR_CMD_BUSY = 0x10,
  ERR_DAQ_ACTIVE = 0x11,
  ERR_PGM_ACTIVE = 0x12,
  ERR_CMD_UNKNOWN = 0x20,
  ERR_CMD_SYNTAX = 0x21,
  ERR_OUT_OF_RANGE = 0x22,
  ERR_WRITE_PROTECTED = 0x23,
  ERR_ACCESS_DENIED = 0x24,
  ERR_ACCESS_LOCKED = 0x25,
  ERR_PAGE_NOT_VALID = 0x26,
  ERR_MODE_NOT_VALID = 0x27,
  ERR_SEGMENT_NOT_VALID = 0x28,
  ERR_SEQUENCE = 0x29,
  ERR_DAQ_CONFIG = 0x2A,
  ERR_MEMORY_OVERFLOW = 0x30,
  ERR_GENERIC = 0x31,
  ERR_VERIFY = 0x32,
};

// Event codes carried in EV packets (byte 1).
inline constexpr std::uint8_t kEventSessionTerminated = 0x07;  // EV_SESSION_TERMINATED

// Resource bits (CONNECT's RESOURCE, GET_STATUS's protection status, GET_SEED's resource).
inline constexpr std::uint8_t kResourceCalibrationPaging = 0x01;  // CAL/PAG
inline constexpr std::uint8_t kResourceDaq = 0x04;
inline constexpr std::uint8_t kResourceStim = 0x08;
inline constexpr std::uint8_t kResourceProgramming = 0x10;

// COMM_MODE_BASIC bits (CONNECT response).
inline constexpr std::uint8_t kCommModeMotorolaByteOrder = 0x01;
inline constexpr std::uint8_t kCommModeSlaveBlockMode = 0x40;
inline constexpr std::uint8_t kCommModeOptional = 0x80;  // GET_COMM_MODE_INFO gives more
// COMM_MODE_OPTIONAL bits (GET_COMM_MODE_INFO response).
inline constexpr std::uint8_t kCommModeMasterBlockMode = 0x01;

// SET_CAL_PAGE / GET_CAL_PAGE mode bits.
inline constexpr std::uint8_t kPageModeEcu = 0x01;
inline constexpr std::uint8_t kPageModeXcp = 0x02;
inline constexpr std::uint8_t kPageModeAllSegments = 0x80;

// BUILD_CHECKSUM types.
inline constexpr std::uint8_t kChecksumAdd11 = 0x01;
inline constexpr std::uint8_t kChecksumCrc16 = 0x07;
inline constexpr std::uint8_t kChecksumCrc32 = 0x09;  // XCP_CRC_32: CRC-32 as zlib (reflected 0x04C11DB7)

// GET_ID identification types.
inline constexpr std::uint8_t kIdAsciiText = 0;
inline constexpr std::uint8_t kIdAsamMc2FileName = 1;  // the A2L file's name, no path or extension

inline constexpr std::uint8_t kMaxCto = 8;        // classic CAN
inline constexpr std::uint8_t kMaxCtoCanFd = 64;  // CAN FD: the largest packet a frame carries
inline constexpr std::uint8_t kProtocolLayerVersion = 1;
inline constexpr std::uint8_t kTransportLayerVersion = 1;

const char* describe_error(std::uint8_t error_code);
const char* command_name(std::uint8_t command);

}  // namespace rths::xcp
