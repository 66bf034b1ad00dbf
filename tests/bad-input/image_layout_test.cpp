#include <gtest/gtest.h>

#include <cstring>
#include <fstream>
#include <string>
#include <vector>

#include "firmware/coefficients/coefficient_image.hpp"
#include "firmware/core/crc32.hpp"
#include "host-tools/command_line/build_identity.hpp"
#include "host-tools/design/coefficient_image_file.hpp"
#include "tests/bad-input/bad_input_support.hpp"

// Coefficient image layout 2 (issue 21): every image file rths writes names the rths version and
// commit that made it, and the layout-1 files made before still read, with their coefficients.
namespace rths::bad_input {
namespace {

void write_bytes(const std::string& path, const void* data, std::size_t size) {
  std::ofstream stream(path, std::ios::binary | std::ios::trunc);
  stream.write(static_cast<const char*>(data), std::streamsize(size));
}

std::string refusal(const std::string& path) {
  try {
    host::read_coefficient_image(path);
  } catch (const std::runtime_error& error) {
    return error.what();
  }
  return "accepted";
}

// A set with something in every part the CRC covers: a filter, a 2-state controller.
CoefficientImage sample_image() {
  CoefficientImage image = make_inner_loop_only_image(1024);
  image.strategy = static_cast<std::uint16_t>(TrackingStrategy::linear_inverse);
  image.controller_order = 2;
  image.a[0][0] = 0.5;
  image.a[1][0] = 0.25;
  image.a[1][1] = -0.125;
  image.b[0][0] = 1.0;
  image.c[0] = 0.75;
  image.c[1] = -0.5;
  image.design_id = 0x1234;
  seal_coefficient_image(image);
  return image;
}

// The bytes of a layout-1 file of the same set: layout 2's bytes up to the producer, layout 1
// in the header, its CRC over those bytes, the 4-byte tail.
std::vector<unsigned char> layout1_bytes(CoefficientImage image) {
  image.layout_version = 1;
  std::vector<unsigned char> bytes(kLayout1ImageBytes, 0);
  std::memcpy(bytes.data(), &image, kLayout1ImageBytes - 8);
  const std::uint32_t crc = crc32(bytes.data(), kLayout1ImageBytes - 8);
  std::memcpy(bytes.data() + kLayout1ImageBytes - 8, &crc, sizeof crc);
  return bytes;
}

TEST(ImageLayout, AWrittenImageNamesTheBuildThatMadeIt) {
  const std::string path = scratch("image-layout") + "/designed.img";
  host::write_coefficient_image(path, sample_image());
  const CoefficientImage read = host::read_coefficient_image(path);
  EXPECT_EQ(read.layout_version, 2);
  EXPECT_STREQ(read.rths_version, host::rths_version());
  EXPECT_STREQ(read.rths_commit, host::rths_commit());
  const std::string producer = host::image_producer(read);
  EXPECT_EQ(producer, std::string("rths ") + host::rths_version() + " (commit " + host::rths_commit() + ")");
  // The binary's own --version names the same commit (another path to the build's identity).
  const CommandResult version = run_rths("--version");
  EXPECT_EQ(version.status, 0);
  EXPECT_NE(version.output.find(read.rths_commit), std::string::npos) << version.output;
}

TEST(ImageLayout, ALayoutOneFileReadsWithItsCoefficientsAndNoProducer) {
  const std::string path = scratch("image-layout") + "/layout1.img";
  const CoefficientImage original = sample_image();
  const std::vector<unsigned char> bytes = layout1_bytes(original);
  write_bytes(path, bytes.data(), bytes.size());
  const CoefficientImage read = host::read_coefficient_image(path);
  EXPECT_EQ(read.layout_version, kCoefficientLayoutVersion);
  EXPECT_EQ(check_coefficient_image(read, 1024), Status::ok);
  // Everything but the layout number is the file's, byte for byte.
  CoefficientImage expected = original;
  EXPECT_EQ(std::memcmp(&read, &expected, offsetof(CoefficientImage, rths_version)), 0);
  EXPECT_EQ(read.rths_version[0], '\0');
  EXPECT_NE(host::image_producer(read).find("not recorded"), std::string::npos) << host::image_producer(read);
  // The firmware takes only layout 2: the host tools upgrade the file before it is sent.
  CoefficientImage as_stored{};
  std::memcpy(&as_stored, bytes.data(), kLayout1ImageBytes - 8);
  EXPECT_EQ(check_coefficient_image(as_stored, 1024), Status::bad_layout_version);
}

TEST(ImageLayout, BadLayoutOneAndLayoutTwoFilesAreRefusedWithWhatIsWrong) {
  const std::string folder = scratch("image-layout");
  std::vector<unsigned char> damaged = layout1_bytes(sample_image());
  damaged[300] ^= 0x40;  // inside the controller's matrix
  write_bytes(folder + "/layout1-damaged.img", damaged.data(), damaged.size());
  const std::string crc = refusal(folder + "/layout1-damaged.img");
  EXPECT_NE(crc.find("layout-1 image (2664 bytes) whose CRC does not match"), std::string::npos) << crc;

  CoefficientImage unterminated = sample_image();
  std::memset(unterminated.rths_version, 'x', sizeof unterminated.rths_version);
  seal_coefficient_image(unterminated);
  write_bytes(folder + "/unterminated.img", &unterminated, sizeof unterminated);
  const std::string text = refusal(folder + "/unterminated.img");
  EXPECT_NE(text.find("unterminated.img: invalid coefficient image: rths_version or rths_commit is not NUL-terminated"),
            std::string::npos)
      << text;

  const std::vector<unsigned char> short_file(2000, 0);
  write_bytes(folder + "/short.img", short_file.data(), short_file.size());
  const std::string size = refusal(folder + "/short.img");
  EXPECT_NE(size.find("is 2000 bytes, expected 2704 (layout 2) or 2664 (layout 1)"), std::string::npos) << size;
}

}  // namespace
}  // namespace rths::bad_input
