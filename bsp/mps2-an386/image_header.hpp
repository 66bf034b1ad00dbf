#pragma once
#include <cstddef>
#include <cstdint>

#include "firmware/core/crc32.hpp"
// The header of a flashable image: magic, layout version, length and CRC-32, at a fixed
// offset just after the vector table, so that the startup code can refuse an image that was
// written incompletely or corrupted before it runs anything (bsp/mps2-an386/startup.cpp), and
// a loader can recognise an image file. The link leaves length and CRC zero; `rths seal-image`
// (host-tools/seal_image/) fills them in on the linked binary, and the build writes the header
// back into the ELF, so the ELF, the .bin and what a debugger flashes are the same bytes.
//
// Shared by the image and the host tool: plain data, fixed-width fields, little-endian.
namespace rths::target {

inline constexpr std::uint32_t kImageHeaderMagic = 0x49485452u;  // "RTHI" little-endian
// Version 2 added the producer (rths_version, rths_commit), as the coefficient image has it.
inline constexpr std::uint16_t kImageHeaderVersion = 2;
inline constexpr std::uint32_t kImageHeaderOffset = 0xC0;  // after the 48-entry vector table

struct ImageHeader {
  std::uint32_t magic;
  std::uint16_t version;
  std::uint16_t header_size;  // sizeof(ImageHeader)
  std::uint32_t length;       // bytes of the image from its first (address 0), header included
  std::uint32_t crc32;        // CRC-32 of those bytes with this field taken as zero
  // The rths version and git commit this image was built from (build_identity.cmake, the same
  // as the host tools of that configure), NUL-terminated text: a target's result traces to its code.
  char rths_version[16];
  char rths_commit[24];
};
static_assert(sizeof(ImageHeader) == 56, "the image header layout is fixed");
static_assert(offsetof(ImageHeader, crc32) == 12, "the image header layout is fixed");

// The CRC as the header defines it, over `length` bytes of an image that starts at `image`.
inline std::uint32_t image_crc(const unsigned char* image, std::uint32_t length) {
  const std::uint32_t crc_field = kImageHeaderOffset + offsetof(ImageHeader, crc32);
  const unsigned char zeros[4] = {0, 0, 0, 0};
  std::uint32_t crc = rths::crc32(image, crc_field);
  crc = rths::crc32(zeros, sizeof zeros, crc);
  return rths::crc32(image + crc_field + 4, length - crc_field - 4, crc);
}

}  // namespace rths::target
