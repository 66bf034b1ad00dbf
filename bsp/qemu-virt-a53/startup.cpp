// Start-up of the Cortex-A53 image after start.S: .bss zeroed, static constructors, main(), and
// the reports of exceptions that end the run. QEMU loads the ELF's segments into RAM where they
// were linked (linker/qemu-virt-a53.ld), so .data needs no copy.
#include <cstdint>

#include "bsp/mps2-an386/semihosting.hpp"
#include "bsp/mps2-an386/text_line.hpp"

extern "C" {
extern std::uint64_t __bss_start__[], __bss_end__[];
using Constructor = void (*)();
extern Constructor __init_array_start[], __init_array_end[];
}

int main();

extern "C" {

[[noreturn]] void start_run_time() {
  for (volatile std::uint64_t* word = __bss_start__; word < __bss_end__; ++word) *word = 0;
  for (Constructor* constructor = __init_array_start; constructor < __init_array_end; ++constructor) (*constructor)();
  const int status = main();
  rths::target::semihosting_exit(status == 0);
}

// A synchronous exception (abort, undefined instruction, alignment fault) ends the run: the
// syndrome (ESR_EL1: exception class in bits 31:26), where (ELR_EL1) and the faulting address.
[[noreturn]] void synchronous_exception_report(std::uint64_t syndrome, std::uint64_t link, std::uint64_t fault_address) {
  rths::target::TextLine line;
  line.text("target: fault: synchronous exception esr=0x").hex(syndrome, 8).text(" class=0x").hex(syndrome >> 26, 2)
      .text(" elr=0x").hex(link, 16).text(" far=0x").hex(fault_address, 16).text("\n");
  rths::target::console_write(line.c_str());
  rths::target::semihosting_exit(false);
}

[[noreturn]] void unexpected_exception_report(std::uint64_t syndrome, std::uint64_t link) {
  rths::target::TextLine line;
  line.text("target: unexpected exception esr=0x").hex(syndrome, 8).text(" elr=0x").hex(link, 16).text("\n");
  rths::target::console_write(line.c_str());
  rths::target::semihosting_exit(false);
}

}  // extern "C"
