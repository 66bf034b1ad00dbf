#pragma once
#include <cstdint>
// The few memory-mapped registers of the MPS2+ AN386 that the image uses (addresses from the
// Cortex-M4 architecture and the AN386 application note, as QEMU's mps2 model implements them).
namespace rths::target {

inline constexpr std::uint32_t kBoardClockHz = 25000000;  // SYSCLK: core, SysTick, APB timers

inline volatile std::uint32_t& register_at(std::uintptr_t address) {
  return *reinterpret_cast<volatile std::uint32_t*>(address);
}

// System control block.
inline constexpr std::uintptr_t kCpacr = 0xE000ED88;  // coprocessor access (FPU: CP10, CP11)
inline constexpr std::uintptr_t kCfsr = 0xE000ED28;   // configurable fault status
inline constexpr std::uintptr_t kHfsr = 0xE000ED2C;   // hard fault status
inline constexpr std::uintptr_t kShpr3 = 0xE000ED20;  // priorities of PendSV and SysTick

// SysTick: a 24-bit down counter that reloads from RVR when it reaches zero.
inline constexpr std::uintptr_t kSysTickControl = 0xE000E010;  // CSR
inline constexpr std::uintptr_t kSysTickReload = 0xE000E014;   // RVR
inline constexpr std::uintptr_t kSysTickCurrent = 0xE000E018;  // CVR
inline constexpr std::uint32_t kSysTickEnable = 1u << 0;
inline constexpr std::uint32_t kSysTickInterrupt = 1u << 1;
inline constexpr std::uint32_t kSysTickProcessorClock = 1u << 2;

// CMSDK APB timer 0: the companion of the tick timer under QEMU (see tick_timer.hpp); the
// kernel's tick on the FreeRTOS images (IRQ 8).
inline constexpr std::uintptr_t kTimer0Control = 0x40000000;
inline constexpr std::uintptr_t kTimer0Value = 0x40000004;
inline constexpr std::uintptr_t kTimer0Reload = 0x40000008;
inline constexpr std::uintptr_t kTimer0InterruptClear = 0x4000000C;
inline constexpr std::uint32_t kTimer0Irq = 8;
inline constexpr std::uint32_t kTimerInterruptEnable = 1u << 3;

// NVIC: interrupt set-enable (IRQ 0-31) and the priority bytes (one per IRQ).
inline constexpr std::uintptr_t kNvicEnable0 = 0xE000E100;
inline constexpr std::uintptr_t kNvicPriority0 = 0xE000E400;

// CMSDK APB timer 1: a 32-bit down counter on the 25 MHz APB clock, used free-running as an
// independent clock to time-stamp the ticks.
inline constexpr std::uintptr_t kTimer1Control = 0x40001000;
inline constexpr std::uintptr_t kTimer1Value = 0x40001004;
inline constexpr std::uintptr_t kTimer1Reload = 0x40001008;
inline constexpr std::uint32_t kTimerEnable = 1u << 0;

// FPGA I/O block: a counter of QEMU's virtual time in hundredths of a second, independent of
// every board clock (a coarse cross-check of the 25 MHz timers).
inline constexpr std::uintptr_t kFpgaioCentiseconds = 0x40028014;

}  // namespace rths::target
