#include "host-tools/seal_image/seal_image_command.hpp"

#include <CLI/CLI.hpp>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <stdexcept>

#include "bsp/mps2-an386/image_header.hpp"
#include "host-tools/report/atomic_file.hpp"

namespace rths::host {
namespace {

// The board's code memory (linker/mps2-an386.ld: FLASH, 4 MiB): no image is larger, so a file
// that is (or a device that never ends, /dev/zero) is refused after reading that much.
constexpr std::size_t kMostImageBytes = 4u << 20;

std::vector<unsigned char> read_image(const std::string& path) {
  std::ifstream input(path, std::ios::binary);
  if (!input) throw std::runtime_error(path + ": cannot open");
  std::vector<unsigned char> image(kMostImageBytes + 1);
  input.read(reinterpret_cast<char*>(image.data()), static_cast<std::streamsize>(image.size()));
  if (input.bad()) throw std::runtime_error(path + ": read failed");
  const auto count = static_cast<std::size_t>(input.gcount());
  if (count > kMostImageBytes)
    throw std::runtime_error(path + ": larger than the board's " + std::to_string(kMostImageBytes >> 20) +
                             " MiB code memory: not an image");
  image.resize(count);
  return image;
}

bool same_file(const std::string& a, const std::string& b) {
  std::error_code error;
  if (std::filesystem::equivalent(a, b, error)) return true;
  return std::filesystem::weakly_canonical(a, error) == std::filesystem::weakly_canonical(b, error) && !error;
}

}  // namespace

namespace {

struct SealImageArguments {
  std::string image_path, header_path;
};

int seal_image(const SealImageArguments& arguments);

}  // namespace

SubcommandAction add_seal_image_subcommand(CLI::App& rths) {
  auto arguments = std::make_shared<SealImageArguments>();
  CLI::App* seal_app = rths.add_subcommand("seal-image", "length and CRC-32 header of a flashable target image (in place, or to HEADER.bin)");
  seal_app->add_option("IMAGE.bin", arguments->image_path, "the linked flat binary")->required();
  seal_app->add_option("HEADER.bin", arguments->header_path,
                       "where the 16 header bytes go (not the image itself); left out: the image is sealed in place");
  return [arguments] { return seal_image(*arguments); };
}

int seal_image_command(const std::vector<std::string>& arguments) { return run_single_subcommand(add_seal_image_subcommand, arguments); }

namespace {

int seal_image(const SealImageArguments& arguments) {
  using namespace rths::target;
  const std::string& image_path = arguments.image_path;
  const std::string& header_path = arguments.header_path;
  // Writing the header over the image it was computed from would replace the image by 16 bytes.
  if (!header_path.empty() && same_file(image_path, header_path))
    throw std::runtime_error(header_path + ": is the image itself; give another file for the header, or only the image to seal it in place");
  std::vector<unsigned char> image = read_image(image_path);
  if (image.size() < kImageHeaderOffset + sizeof(ImageHeader))
    throw std::runtime_error(image_path + ": " + std::to_string(image.size()) + " bytes, too short to hold an image header at offset " +
                             std::to_string(kImageHeaderOffset));

  ImageHeader header;
  std::memcpy(&header, image.data() + kImageHeaderOffset, sizeof header);
  // The link puts the header in place with its magic and version: anything else at this
  // offset means the file is not this board's image (or the layout changed).
  if (header.magic != kImageHeaderMagic || header.version != kImageHeaderVersion || header.header_size != sizeof(ImageHeader)) {
    char found[64];
    std::snprintf(found, sizeof found, "magic 0x%08x, version %u, size %u", header.magic, unsigned(header.version),
                  unsigned(header.header_size));
    throw std::runtime_error(image_path + ": no image header at offset 0xC0 (found " + found + ")");
  }
  header.length = static_cast<std::uint32_t>(image.size());
  std::memcpy(image.data() + kImageHeaderOffset, &header, sizeof header);  // the length is covered too
  header.crc32 = image_crc(image.data(), header.length);

  if (!header_path.empty()) {
    AtomicFile output(header_path, std::ios::binary);
    output.stream().write(reinterpret_cast<const char*>(&header), sizeof header);
    output.commit();
  } else {
    std::memcpy(image.data() + kImageHeaderOffset, &header, sizeof header);
    AtomicFile output(image_path, std::ios::binary);
    output.stream().write(reinterpret_cast<const char*>(image.data()), static_cast<std::streamsize>(image.size()));
    output.commit();
  }
  const bool named = std::memchr(header.rths_version, '\0', sizeof header.rths_version) != nullptr &&
                     std::memchr(header.rths_commit, '\0', sizeof header.rths_commit) != nullptr;
  if (!named) throw std::runtime_error(image_path + ": the image header's rths_version or rths_commit is not NUL-terminated text");
  std::printf("rths seal-image: %s: %u bytes, CRC-32 0x%08x, built by rths %s (commit %s)\n", image_path.c_str(), header.length,
              header.crc32, header.rths_version, header.rths_commit);
  return 0;
}

}  // namespace
}  // namespace rths::host
