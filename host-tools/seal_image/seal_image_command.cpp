#include "host-tools/seal_image/seal_image_command.hpp"

#include <CLI/CLI.hpp>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iostream>
#include <iterator>
#include <memory>
#include <stdexcept>

#include "bsp/mps2-an386/image_header.hpp"

namespace rths::host {

namespace {

struct SealImageArguments {
  std::string image_path, header_path;
};

int seal_image(const SealImageArguments& arguments);

}  // namespace

SubcommandAction add_seal_image_subcommand(CLI::App& rths) {
  auto arguments = std::make_shared<SealImageArguments>();
  CLI::App* seal_app = rths.add_subcommand("seal-image", "length and CRC-32 header of a flashable target image");
  seal_app->add_option("IMAGE.bin", arguments->image_path, "the linked flat binary")->required();
  seal_app->add_option("HEADER.bin", arguments->header_path, "the 16 header bytes to write")->required();
  return [arguments] { return seal_image(*arguments); };
}

int seal_image_command(const std::vector<std::string>& arguments) { return run_single_subcommand(add_seal_image_subcommand, arguments); }

namespace {

int seal_image(const SealImageArguments& arguments) {
  using namespace rths::target;
  const std::string& image_path = arguments.image_path;
  std::ifstream input(image_path, std::ios::binary);
  if (!input) throw std::runtime_error(image_path + ": cannot open");
  std::vector<unsigned char> image((std::istreambuf_iterator<char>(input)), std::istreambuf_iterator<char>());
  if (image.size() < kImageHeaderOffset + sizeof(ImageHeader))
    throw std::runtime_error(image_path + ": " + std::to_string(image.size()) + " bytes, too short to hold an image header at offset " +
                             std::to_string(kImageHeaderOffset));
  if (image.size() > 0xFFFFFFFFu) throw std::runtime_error(image_path + ": larger than 4 GiB");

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

  const std::string& header_path = arguments.header_path;
  std::ofstream output(header_path, std::ios::binary | std::ios::trunc);
  output.write(reinterpret_cast<const char*>(&header), sizeof header);
  output.close();
  if (!output) throw std::runtime_error(header_path + ": write failed");
  std::printf("rths seal-image: %s: %u bytes, CRC-32 0x%08x\n", image_path.c_str(), header.length, header.crc32);
  return 0;
}

}  // namespace
}  // namespace rths::host
