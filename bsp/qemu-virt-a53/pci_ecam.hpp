#pragma once
#include <cstdint>
// PCI enumeration and BAR assignment on QEMU's `virt` (no firmware does them there: every BAR
// reads 0 and the command register leaves memory decoding off until someone sets them).
//
// Configuration space through ECAM (PCI Express Base Specification, 7.2.2): one 4 KiB page per
// function at base + (bus << 20 | device << 15 | function << 12). The image walks bus 0 (the
// virt machine's root bus; the image adds no bridges), sizes each memory BAR (write all ones,
// read the size mask back), places it at the next address of its own alignment in the 32-bit
// MMIO window, and turns on memory decoding and bus mastering (command 0x0006). I/O BARs are
// left unassigned (nothing here uses port I/O). 64-bit BARs get a 32-bit address (upper half 0).
namespace rths::target {

struct PciBar {
  std::uint64_t address = 0;  // 0: not assigned
  std::uint64_t size = 0;
  bool io = false;
};

struct PciFunction {
  std::uint8_t bus = 0, device = 0, function = 0;
  std::uint16_t vendor_id = 0xFFFF, device_id = 0xFFFF;
  std::uint32_t class_revision = 0;
  std::uint8_t interrupt_pin = 0;  // 1..4 = INTA..INTD, 0: none
  PciBar bars[6];
};

class PciEcam {
 public:
  static constexpr int kMaxFunctions = 16;

  PciEcam(std::uintptr_t ecam_base, std::uintptr_t mmio_base, std::uintptr_t mmio_end)
      : ecam_(ecam_base), next_mmio_(mmio_base), mmio_end_(mmio_end) {}

  // Walks bus 0 and assigns the BARs. Returns the number of functions found (at most
  // kMaxFunctions are kept), or -1 when the MMIO window ran out (the message says which BAR).
  int enumerate();

  // The first function with this vendor and device ID, or nullptr.
  const PciFunction* find(std::uint16_t vendor_id, std::uint16_t device_id) const;

  int count() const { return count_; }
  const PciFunction& function(int index) const { return functions_[index]; }
  std::uint64_t mmio_used() const { return next_mmio_; }
  const char* problem() const { return problem_; }

  std::uint32_t read_config(int bus, int device, int function, int offset) const;
  void write_config(int bus, int device, int function, int offset, std::uint32_t value) const;

 private:
  bool assign_bars(PciFunction& found);

  std::uintptr_t ecam_;
  std::uint64_t next_mmio_;
  std::uint64_t mmio_end_;
  PciFunction functions_[kMaxFunctions];
  int count_ = 0;
  const char* problem_ = nullptr;
};

}  // namespace rths::target
