// The image's console and exit through Arm semihosting on AArch64 (`hlt #0xf000`, operation in
// w0, parameter in x1): the same three calls as the Cortex-M images (bsp/mps2-an386/semihosting.hpp),
// so the run report and the target tests' scripts are shared. Under QEMU:
// -semihosting-config enable=on,target=native.
#include <cstdint>

#include "bsp/mps2-an386/semihosting.hpp"

namespace rths::target {
namespace {

constexpr std::uint64_t kSysWrite0 = 0x04;
constexpr std::uint64_t kSysGetCmdline = 0x15;
constexpr std::uint64_t kSysExit = 0x18;
constexpr std::uint64_t kApplicationExit = 0x20026;  // ADP_Stopped_ApplicationExit

std::uint64_t semihosting_call(std::uint64_t operation, const void* argument) {
  register std::uint64_t x0 asm("x0") = operation;
  register const void* x1 asm("x1") = argument;
  // The host reads and writes the parameter block in memory: the clobber keeps it current.
  asm volatile("hlt #0xf000" : "+r"(x0) : "r"(x1) : "memory");
  return x0;
}

}  // namespace

void console_write(const char* text) { semihosting_call(kSysWrite0, text); }

bool command_line(char* buffer, unsigned size) {
  if (size == 0) return false;
  struct {
    char* buffer;
    std::uint64_t length;
  } block = {buffer, size};
  buffer[0] = '\0';
  if (semihosting_call(kSysGetCmdline, &block) != 0 || block.length >= size) return false;
  buffer[block.length] = '\0';
  return true;
}

void semihosting_exit(bool success) {
  // On AArch64 SYS_EXIT takes a block: the reason and the exit code QEMU returns.
  const std::uint64_t block[2] = {kApplicationExit, success ? 0u : 1u};
  semihosting_call(kSysExit, block);
  for (;;) {
  }
}

}  // namespace rths::target
