#pragma once
#include <cstddef>
#include <cstdint>
// The same CRC-32 as firmware/core/crc32.hpp (zlib's), a byte at a time from a 1 KiB table
// computed at compile time: about eight times fewer instructions than the bitwise one. For the
// one place a CRC runs inside the control tick: the RTOS images check the CRC of each
// coefficient set the tick is about to take (a torn set would fail it), and the bitwise CRC of
// a 2.6 KiB set would take a large part of the period.
namespace rths {

namespace crc32_detail {
struct Table {
  std::uint32_t entry[256];
};
constexpr Table make_table() {
  Table table{};
  for (std::uint32_t i = 0; i < 256; ++i) {
    std::uint32_t crc = i;
    for (int bit = 0; bit < 8; ++bit) crc = (crc >> 1) ^ (0xEDB88320u & (0u - (crc & 1u)));
    table.entry[i] = crc;
  }
  return table;
}
inline constexpr Table kTable = make_table();
}  // namespace crc32_detail

inline std::uint32_t crc32_by_table(const void* data, std::size_t length, std::uint32_t previous = 0) {
  const auto* bytes = static_cast<const std::uint8_t*>(data);
  std::uint32_t crc = ~previous;
  for (std::size_t i = 0; i < length; ++i) crc = (crc >> 8) ^ crc32_detail::kTable.entry[(crc ^ bytes[i]) & 0xFFu];
  return ~crc;
}

}  // namespace rths
