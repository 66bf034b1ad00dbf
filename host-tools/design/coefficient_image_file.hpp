#pragma once
#include <string>

#include "firmware/coefficients/coefficient_image.hpp"
// Coefficient images on disk: the exact bytes of rths::CoefficientImage (little-endian), so the
// file is what the CAN upload sends and what the firmware stores. Reading checks everything the
// firmware's activation checks, and says which check failed.
namespace rths::host {

// Seals (CRC) and writes an image; refuses one that the firmware would refuse.
void write_coefficient_image(const std::string& path, CoefficientImage image);

// Reads and fully validates an image (sample rate must equal the tick rate). A layout-1 file
// (2664 bytes, before the producer was recorded) is read as layout 2 with no producer and
// sealed again: its CRC changes, its coefficients do not.
CoefficientImage read_coefficient_image(const std::string& path);

// The producer fields: this build's version and commit (write_coefficient_image does it).
void stamp_producer(CoefficientImage& image);
// "rths 0.1.0 (commit 0123456789ab)", or why there is none.
std::string image_producer(const CoefficientImage& image);
// The file's bytes as an image, only its size checked (exactly sizeof(CoefficientImage)): for
// `rths upload --no-local-check`, which sends a damaged image on purpose so that the node's
// own checks can be seen refusing it. read_coefficient_image reads through it.
CoefficientImage read_coefficient_image_bytes(const std::string& path);

const char* strategy_name(TrackingStrategy strategy);

}  // namespace rths::host
