#pragma once
#include <cstdint>

#include "bsp/qemu-virt-a53/virt_memory_map.hpp"
// The GICv2 of QEMU's virt machine, as much as a single-core image needs: the distributor and CPU
// interface on, the generic timer's private interrupt and the CAN card's shared one enabled,
// and the acknowledge / end-of-interrupt pair around each handler. Register offsets: Arm GIC
// Architecture Specification v2 (IHI 0048B), 4.3 and 4.4.
namespace rths::target {

class Gic {
 public:
  static constexpr std::uint32_t kSpurious = 1023;

  void start() {
    distributor(kDistributorControl) = 0;
    cpu_interface(kCpuPriorityMask) = 0xFF;  // every priority passes
    cpu_interface(kCpuBinaryPoint) = 0;
    cpu_interface(kCpuControl) = 1;
    distributor(kDistributorControl) = 1;
  }

  // Private (banked) interrupt `id` < 32 at `priority` (lower is more urgent).
  void enable_private(std::uint32_t id, std::uint8_t priority) {
    virt::mmio<std::uint8_t>(virt::kGicDistributorBase + kDistributorPriority + id) = priority;
    distributor(kDistributorSetEnable) = 1u << id;
  }

  // Shared peripheral interrupt `id` (32..1019), level-sensitive, routed to CPU 0.
  void enable_shared(std::uint32_t id, std::uint8_t priority) {
    virt::mmio<std::uint8_t>(virt::kGicDistributorBase + kDistributorPriority + id) = priority;
    virt::mmio<std::uint8_t>(virt::kGicDistributorBase + kDistributorTargets + id) = 0x01;
    distributor(kDistributorSetEnable + 4 * (id / 32)) = 1u << (id % 32);
  }

  void disable_private(std::uint32_t id) { distributor(kDistributorClearEnable) = 1u << id; }

  // Acknowledge: the interrupt now being handled (kSpurious when none).
  std::uint32_t acknowledge() { return cpu_interface(kCpuAcknowledge) & 0x3FF; }
  void end_of_interrupt(std::uint32_t id) { cpu_interface(kCpuEndOfInterrupt) = id; }

 private:
  static volatile std::uint32_t& distributor(std::uintptr_t offset) { return virt::mmio(virt::kGicDistributorBase + offset); }
  static volatile std::uint32_t& cpu_interface(std::uintptr_t offset) { return virt::mmio(virt::kGicCpuInterfaceBase + offset); }

  static constexpr std::uintptr_t kDistributorControl = 0x000;
  static constexpr std::uintptr_t kDistributorSetEnable = 0x100;
  static constexpr std::uintptr_t kDistributorClearEnable = 0x180;
  static constexpr std::uintptr_t kDistributorPriority = 0x400;
  static constexpr std::uintptr_t kDistributorTargets = 0x800;
  static constexpr std::uintptr_t kCpuControl = 0x00;
  static constexpr std::uintptr_t kCpuPriorityMask = 0x04;
  static constexpr std::uintptr_t kCpuBinaryPoint = 0x08;
  static constexpr std::uintptr_t kCpuAcknowledge = 0x0C;
  static constexpr std::uintptr_t kCpuEndOfInterrupt = 0x10;
};

}  // namespace rths::target
