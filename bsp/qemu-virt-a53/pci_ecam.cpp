#include "bsp/qemu-virt-a53/pci_ecam.hpp"

namespace rths::target {
namespace {

constexpr int kVendorDevice = 0x00;
constexpr int kCommandStatus = 0x04;
constexpr int kClassRevision = 0x08;
constexpr int kHeaderType = 0x0C;  // byte 2 of this word
constexpr int kFirstBar = 0x10;
constexpr int kInterrupt = 0x3C;  // line (7:0), pin (15:8)
constexpr std::uint32_t kCommandMemory = 1u << 1;
constexpr std::uint32_t kCommandBusMaster = 1u << 2;
constexpr std::uint32_t kBarIo = 1u << 0;
constexpr std::uint32_t kBarType64 = 2u << 1;

}  // namespace

std::uint32_t PciEcam::read_config(int bus, int device, int function, int offset) const {
  const std::uintptr_t address = ecam_ + (std::uintptr_t(bus) << 20) + (std::uintptr_t(device) << 15) +
                                 (std::uintptr_t(function) << 12) + std::uintptr_t(offset);
  return *reinterpret_cast<volatile std::uint32_t*>(address);
}

void PciEcam::write_config(int bus, int device, int function, int offset, std::uint32_t value) const {
  const std::uintptr_t address = ecam_ + (std::uintptr_t(bus) << 20) + (std::uintptr_t(device) << 15) +
                                 (std::uintptr_t(function) << 12) + std::uintptr_t(offset);
  *reinterpret_cast<volatile std::uint32_t*>(address) = value;
}

bool PciEcam::assign_bars(PciFunction& found) {
  const int b = found.bus, d = found.device, f = found.function;
  // Decoding off while the BARs are sized (a BAR of all ones would otherwise claim addresses).
  const std::uint32_t command = read_config(b, d, f, kCommandStatus) & 0xFFFFu;
  write_config(b, d, f, kCommandStatus, command & ~(kCommandMemory | 1u));
  for (int index = 0; index < 6; ++index) {
    const int offset = kFirstBar + 4 * index;
    const std::uint32_t original = read_config(b, d, f, offset);
    write_config(b, d, f, offset, 0xFFFFFFFFu);
    const std::uint32_t mask = read_config(b, d, f, offset);
    if (mask == 0) continue;  // no BAR here
    PciBar& bar = found.bars[index];
    if (original & kBarIo) {
      bar.io = true;
      write_config(b, d, f, offset, original);
      continue;
    }
    const bool is64 = (original & 0x6u) == kBarType64;
    std::uint64_t size_mask = mask & ~0xFull;
    if (is64) {
      write_config(b, d, f, offset + 4, 0xFFFFFFFFu);
      size_mask |= std::uint64_t(read_config(b, d, f, offset + 4)) << 32;
    } else {
      size_mask |= 0xFFFFFFFF00000000ull;
    }
    bar.size = ~size_mask + 1;
    const std::uint64_t aligned = (next_mmio_ + bar.size - 1) & ~(bar.size - 1);
    if (aligned + bar.size > mmio_end_) {
      problem_ = "the 32-bit PCI MMIO window is too small for the BARs";
      return false;
    }
    bar.address = aligned;
    next_mmio_ = aligned + bar.size;
    write_config(b, d, f, offset, std::uint32_t(aligned));
    if (is64) {
      write_config(b, d, f, offset + 4, 0);
      ++index;  // the upper half is the next BAR slot
    }
  }
  write_config(b, d, f, kCommandStatus, command | kCommandMemory | kCommandBusMaster);
  return true;
}

int PciEcam::enumerate() {
  count_ = 0;
  for (int device = 0; device < 32; ++device) {
    for (int function = 0; function < 8; ++function) {
      const std::uint32_t ids = read_config(0, device, function, kVendorDevice);
      if ((ids & 0xFFFFu) == 0xFFFFu) {
        if (function == 0) break;  // no device: no other functions either
        continue;
      }
      if (count_ < kMaxFunctions) {
        PciFunction& found = functions_[count_++];
        found = PciFunction{};
        found.bus = 0;
        found.device = std::uint8_t(device);
        found.function = std::uint8_t(function);
        found.vendor_id = std::uint16_t(ids & 0xFFFFu);
        found.device_id = std::uint16_t(ids >> 16);
        found.class_revision = read_config(0, device, function, kClassRevision);
        found.interrupt_pin = std::uint8_t((read_config(0, device, function, kInterrupt) >> 8) & 0xFFu);
        const std::uint32_t header_type = (read_config(0, device, function, kHeaderType) >> 16) & 0x7Fu;
        if (header_type == 0 && !assign_bars(found)) return -1;  // type 0: an endpoint with six BARs
      }
      const bool multi_function = (read_config(0, device, 0, kHeaderType) >> 16) & 0x80u;
      if (function == 0 && !multi_function) break;
    }
  }
  return count_;
}

const PciFunction* PciEcam::find(std::uint16_t vendor_id, std::uint16_t device_id) const {
  for (int i = 0; i < count_; ++i)
    if (functions_[i].vendor_id == vendor_id && functions_[i].device_id == device_id) return &functions_[i];
  return nullptr;
}

}  // namespace rths::target
