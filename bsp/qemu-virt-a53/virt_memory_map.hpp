#pragma once
#include <cstdint>
// The parts of QEMU's `virt` machine (7.2, hw/arm/virt.c, default gic-version=2, highmem on) that
// the image uses. Physical addresses; the image runs with the MMU off, so they are used as they are.
namespace rths::target::virt {

inline constexpr std::uintptr_t kFlash1Base = 0x04000000;      // pflash unit 1: 64 MiB CFI (the coefficient store)
inline constexpr std::uintptr_t kFlash1Size = 0x04000000;
inline constexpr std::uintptr_t kGicDistributorBase = 0x08000000;  // GICv2 distributor
inline constexpr std::uintptr_t kGicCpuInterfaceBase = 0x08010000;
inline constexpr std::uintptr_t kPciMmioBase = 0x10000000;     // 32-bit PCI memory window
inline constexpr std::uintptr_t kPciMmioEnd = 0x3EFF0000;      // one past its end
inline constexpr std::uintptr_t kRamBase = 0x40000000;
inline constexpr std::uintptr_t kPciEcamBase = 0x4010000000;   // high ECAM: 256 buses x 1 MiB

// Private peripheral interrupts of the generic timer (GIC interrupt IDs).
inline constexpr std::uint32_t kPhysicalTimerInterrupt = 30;  // EL1 physical timer (CNTP)
// PCI INTA..INTD of the root bus: GIC SPIs 3..6 (IDs 35..38), swizzled by slot:
// pin P (1 = INTA) of device slot S raises SPI 3 + (P - 1 + S) % 4.
inline constexpr std::uint32_t kPciInterruptBase = 32 + 3;
constexpr std::uint32_t pci_interrupt_id(std::uint32_t slot, std::uint32_t pin) { return kPciInterruptBase + (pin - 1 + slot) % 4; }

template <class T = std::uint32_t>
inline volatile T& mmio(std::uintptr_t address) {
  return *reinterpret_cast<volatile T*>(address);
}

}  // namespace rths::target::virt
