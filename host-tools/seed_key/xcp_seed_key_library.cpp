// The seed & key function as a calibration tool loads it (the A2L's SEED_AND_KEY_EXTERNAL_FUNCTION
// "librths_seed_key.so"): the two C entry points of ASAM XCP's seed & key library interface,
// over the algorithm the node and `rths upload` share (firmware/xcp/xcp_seed_key.hpp) with the
// lab default secret (a lab with its own secret changes it there, for node, tool and library).
#include <cstdint>
#include <cstring>

#include "firmware/xcp/xcp_protocol.hpp"
#include "firmware/xcp/xcp_seed_key.hpp"

namespace {

enum XcpSkExtFncRet : unsigned {
  XcpSkExtFncAck = 0,
  XcpSkExtFncErrPrivilegeNotAvailable = 1,
  XcpSkExtFncErrInvalidSeedLength = 2,
  XcpSkExtFncErrUnsufficientKeyLength = 3,
};

}  // namespace

extern "C" {

// The resources this library can unlock: CAL/PAG only.
__attribute__((visibility("default"))) unsigned XCP_GetAvailablePrivileges(std::uint8_t* privilege) {
  if (privilege == nullptr) return XcpSkExtFncErrPrivilegeNotAvailable;
  *privilege = rths::xcp::kResourceCalibrationPaging;
  return XcpSkExtFncAck;
}

// key = CRC-32(secret || seed), 4 bytes little-endian, for the 4-byte seed of CAL/PAG.
__attribute__((visibility("default"))) unsigned XCP_ComputeKeyFromSeed(std::uint8_t privilege, std::uint8_t seed_length,
                                                                      const std::uint8_t* seed, std::uint8_t* key_length,
                                                                      std::uint8_t* key) {
  if (privilege != rths::xcp::kResourceCalibrationPaging) return XcpSkExtFncErrPrivilegeNotAvailable;
  if (seed == nullptr || seed_length != rths::xcp::kSeedLength) return XcpSkExtFncErrInvalidSeedLength;
  if (key_length == nullptr || key == nullptr || *key_length < rths::xcp::kKeyLength) return XcpSkExtFncErrUnsufficientKeyLength;
  const std::uint32_t seed_value = std::uint32_t(seed[0]) | (std::uint32_t(seed[1]) << 8) | (std::uint32_t(seed[2]) << 16) |
                                   (std::uint32_t(seed[3]) << 24);
  const std::uint32_t value = rths::xcp::key_from_seed(seed_value, rths::xcp::kDefaultSeedKeySecret);
  for (std::size_t i = 0; i < rths::xcp::kKeyLength; ++i) key[i] = std::uint8_t(value >> (8 * i));
  *key_length = std::uint8_t(rths::xcp::kKeyLength);
  return XcpSkExtFncAck;
}

}  // extern "C"
