#include "bsp/mps2-an386/semihosting.hpp"

#include <cstdint>

namespace rths::target {
namespace {

constexpr std::uint32_t kSysWrite0 = 0x04;
constexpr std::uint32_t kSysExit = 0x18;
constexpr std::uint32_t kSysGetCmdline = 0x15;
// Reasons for SYS_EXIT (Arm semihosting specification, "ADP_Stopped_*").
constexpr std::uint32_t kApplicationExit = 0x20026;
constexpr std::uint32_t kRunTimeErrorUnknown = 0x20023;

std::uint32_t semihosting_call(std::uint32_t operation, const void* argument) {
  register std::uint32_t r0 asm("r0") = operation;
  register const void* r1 asm("r1") = argument;
  // The host reads the argument block through memory: the clobber keeps earlier stores in it.
  asm volatile("bkpt 0xAB" : "+r"(r0) : "r"(r1) : "memory");
  return r0;
}

}  // namespace

void console_write(const char* text) { semihosting_call(kSysWrite0, text); }

bool command_line(char* buffer, unsigned size) {
  if (size == 0) return false;
  struct {
    char* buffer;
    std::uint32_t length;
  } block = {buffer, size};
  buffer[0] = '\0';
  // 0 on success, with the length updated to the string's (without its NUL).
  if (semihosting_call(kSysGetCmdline, &block) != 0 || block.length >= size) return false;
  buffer[block.length] = '\0';
  return true;
}

void semihosting_exit(bool success) {
  // On AArch32 the reason is passed in r1 itself, not through a parameter block.
  semihosting_call(kSysExit, reinterpret_cast<const void*>(success ? kApplicationExit : kRunTimeErrorUnknown));
  for (;;) {
  }
}

}  // namespace rths::target
