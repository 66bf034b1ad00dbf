#pragma once
#include <cstddef>
#include <cstdint>
// One CAN frame, classic (ISO 11898-1, up to 8 data bytes) or CAN FD (up to 64 data bytes, in
// the lengths 0..8, 12, 16, 20, 24, 32, 48, 64), the unit that every CAN binding of the project
// exchanges: the SocketCAN driver on Linux and an MCU's CAN (FD) controller on the target. Kept
// free of OS headers so that the firmware's XCP slave can use it.
namespace rths {

inline constexpr int kCanMaxDataLength = 8;     // classic CAN
inline constexpr int kCanFdMaxDataLength = 64;  // CAN FD
inline constexpr std::uint32_t kCanStandardIdMask = 0x7FFu;      // 11-bit identifier
inline constexpr std::uint32_t kCanExtendedIdMask = 0x1FFFFFFFu; // 29-bit identifier

struct CanFrame {
  std::uint32_t id = 0;          // 11 or 29 bits, without flag bits
  bool extended = false;         // 29-bit identifier
  bool fd = false;               // CAN FD frame (FDF)
  bool bit_rate_switch = false;  // CAN FD: the data phase at the data bit rate (BRS)
  std::uint8_t length = 0;       // data bytes: 0..8, or a CAN FD length
  std::uint8_t data[kCanFdMaxDataLength] = {};
};

// The shortest CAN FD frame length that holds `bytes` (up to 64); 0..8 are themselves.
constexpr std::size_t can_fd_length_at_least(std::size_t bytes) {
  if (bytes <= 8) return bytes;
  constexpr std::size_t lengths[] = {12, 16, 20, 24, 32, 48, 64};
  for (std::size_t length : lengths)
    if (bytes <= length) return length;
  return 64;
}

// The 4-bit data length code of a frame length (0..8 themselves; 12 -> 9 ... 64 -> 15).
constexpr std::uint8_t can_dlc_for_length(std::size_t length) {
  if (length <= 8) return std::uint8_t(length);
  constexpr std::size_t lengths[] = {12, 16, 20, 24, 32, 48, 64};
  for (std::uint8_t i = 0; i < 7; ++i)
    if (length <= lengths[i]) return std::uint8_t(9 + i);
  return 15;
}

}  // namespace rths
