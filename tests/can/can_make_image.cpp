// Writes coefficient images for the UML scenarios, valid or damaged on purpose:
//   can_make_image OUT --alpha A --design-id N [--bumpless] [--break-crc] [--layout V]
// A valid image goes through host::write_coefficient_image (which refuses invalid ones); a
// damaged one is written byte for byte so that the node's own checks can be seen refusing it.
#include <cstdio>
#include <fstream>
#include <string>

#include "firmware/tick/rig_configuration.hpp"
#include "host-tools/design/coefficient_image_file.hpp"
#include "host-tools/design/linear_inverse_compensation.hpp"

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: can_make_image OUT [--alpha A] [--design-id N] [--bumpless] [--break-crc] [--layout V]\n");
    return 2;
  }
  double alpha = 15.0;
  unsigned long design_id = 0;
  bool bumpless = false, break_crc = false;
  int layout = -1;
  for (int i = 2; i < argc; ++i) {
    const std::string option = argv[i];
    if (option == "--alpha" && i + 1 < argc) alpha = std::stod(argv[++i]);
    else if (option == "--design-id" && i + 1 < argc) design_id = std::stoul(argv[++i], nullptr, 0);
    else if (option == "--bumpless") bumpless = true;
    else if (option == "--break-crc") break_crc = true;
    else if (option == "--layout" && i + 1 < argc) layout = std::stoi(argv[++i]);
    else {
      std::fprintf(stderr, "can_make_image: bad option %s\n", option.c_str());
      return 2;
    }
  }
  rths::CoefficientImage image = rths::host::make_linear_inverse_image(alpha, rths::kThesisTickRateHz);
  image.design_id = std::uint32_t(design_id);
  if (bumpless) image.flags |= rths::kFlagBumpless;
  if (layout >= 0) image.layout_version = std::uint16_t(layout);
  rths::seal_coefficient_image(image);
  if (break_crc) image.crc32 ^= 0x00010000u;
  if (!break_crc && layout < 0) {
    rths::host::write_coefficient_image(argv[1], image);
    return 0;
  }
  std::ofstream out(argv[1], std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(&image), sizeof(image));
  return out ? 0 : 1;
}
