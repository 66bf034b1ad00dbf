// Reset and exception entry of the image: the vector table, the reset handler that prepares
// the C++ run-time (FPU, .data, .bss, static constructors) and the fault handlers.
#include <cstdint>

#include "bsp/mps2-an386/image_header.hpp"
#include "bsp/mps2-an386/mps2_registers.hpp"
#include "bsp/mps2-an386/semihosting.hpp"
#include "bsp/mps2-an386/stack_paint.hpp"
#include "bsp/mps2-an386/text_line.hpp"

// From linker/mps2-an386.ld.
extern "C" {
extern std::uint32_t __data_start__[], __data_end__[], __data_load__[];
extern std::uint32_t __bss_start__[], __bss_end__[];
extern const unsigned char __image_start__[], __image_end__[];
using Constructor = void (*)();
extern Constructor __init_array_start[], __init_array_end[];

[[noreturn]] void reset_handler();
void fault_handler();
void unexpected_interrupt_handler();
void systick_handler();  // the tick (main.cpp)

// The FreeRTOS image's kernel entries (bsp/mps2-an386/rtos/): the kernel's SVC and PendSV
// handlers and the kernel tick's timer interrupt. Weak aliases of the unexpected-interrupt
// handler, so that the bare-metal images (no kernel) report them as unexpected, and the
// vector table holds the kernel's own handlers directly when it is linked (its port checks
// that they are installed so: configCHECK_HANDLER_INSTALLATION).
void vPortSVCHandler() __attribute__((weak, alias("unexpected_interrupt_handler")));
void xPortPendSVHandler() __attribute__((weak, alias("unexpected_interrupt_handler")));
void kernel_timer_handler() __attribute__((weak, alias("unexpected_interrupt_handler")));
}

int main();

namespace {

using Handler = void (*)();

// Why the image in flash must not run, or nullptr when its header is sealed and matches.
const char* image_problem(std::uint32_t& stored_crc, std::uint32_t& computed_crc) {
  using namespace rths::target;
  // Read through volatile: the compiler must see flash as it is, not the placeholder that was
  // linked (length and CRC zero).
  const volatile ImageHeader& header = *reinterpret_cast<const volatile ImageHeader*>(__image_start__ + kImageHeaderOffset);
  if (header.magic != kImageHeaderMagic) return "no image header";
  if (header.version != kImageHeaderVersion || header.header_size != sizeof(ImageHeader)) return "unknown image header version";
  const std::uint32_t linked_length = static_cast<std::uint32_t>(__image_end__ - __image_start__);
  if (header.length == 0) return "the image was never sealed (length 0)";
  if (header.length != linked_length) return "the header's length differs from the linked image";
  stored_crc = header.crc32;
  computed_crc = image_crc(__image_start__, header.length);
  if (computed_crc != stored_crc) return "CRC mismatch: the image in flash is corrupted or incomplete";
  return nullptr;
}

// A refused image never starts the tick: the timer is not started and the DAC and interlock
// outputs are never written, so they stay at their reset state (0 V command; on a rig the
// SC6000's own interlock holds the actuator).
[[noreturn]] void refuse_image(const char* problem, std::uint32_t stored_crc, std::uint32_t computed_crc) {
  using namespace rths::target;
  TextLine line;
  line.text("target: image check failed: ").text(problem);
  if (stored_crc != computed_crc) line.text(" (header CRC 0x").hex(stored_crc, 8).text(", computed 0x").hex(computed_crc, 8).text(")");
  line.text("; not starting, outputs held safe\n");
  console_write(line.c_str());
  semihosting_exit(false);
}

[[noreturn]] __attribute__((noinline)) void start_run_time() {
  rths::target::paint_stack();  // for the depth that main() reports
  for (std::uint32_t *from = __data_load__, *to = __data_start__; to < __data_end__;) *to++ = *from++;
  for (std::uint32_t* to = __bss_start__; to < __bss_end__;) *to++ = 0;
  std::uint32_t stored_crc = 0, computed_crc = 0;
  if (const char* problem = image_problem(stored_crc, computed_crc)) refuse_image(problem, stored_crc, computed_crc);
  for (Constructor* constructor = __init_array_start; constructor < __init_array_end; ++constructor) (*constructor)();
  const int status = main();
  rths::target::semihosting_exit(status == 0);
}

std::uint32_t active_exception() {
  std::uint32_t ipsr;
  asm volatile("mrs %0, ipsr" : "=r"(ipsr));
  return ipsr & 0x1ff;
}

const char* exception_name(std::uint32_t number) {
  switch (number) {
    case 2: return "NMI";
    case 3: return "HardFault";
    case 4: return "MemManage";
    case 5: return "BusFault";
    case 6: return "UsageFault";
    default: return "exception";
  }
}

}  // namespace

extern "C" {

// The first thing after reset: the FPU must be on before any code that might touch it (the
// compiler may use FPU registers for plain copies with -mfpu), so the rest of start-up is a
// separate function called after the barriers.
[[noreturn]] void reset_handler() {
  rths::target::register_at(rths::target::kCpacr) |= 0xFu << 20;  // CP10, CP11: full access
  asm volatile("dsb\n\tisb" ::: "memory");
  start_run_time();
}

// A fault ends the run: say which and where, then exit with failure. (On a rig the outputs
// would be driven to their safe state first; the replay image has no real outputs.)
void fault_report(const std::uint32_t* stacked_frame) {
  using namespace rths::target;
  TextLine line;
  line.text("target: fault: ").text(exception_name(active_exception()));
  line.text(" pc=0x").hex(stacked_frame[6], 8).text(" lr=0x").hex(stacked_frame[5], 8);
  line.text(" cfsr=0x").hex(register_at(kCfsr), 8).text(" hfsr=0x").hex(register_at(kHfsr), 8).text("\n");
  console_write(line.c_str());
  semihosting_exit(false);
}

// Finds the exception frame on the stack that was in use (main or process) and reports it.
__attribute__((naked)) void fault_handler() {
  asm volatile(
      "tst lr, #4\n\t"
      "ite eq\n\t"
      "mrseq r0, msp\n\t"
      "mrsne r0, psp\n\t"
      "b fault_report\n\t");
}

void unexpected_interrupt_handler() {
  using namespace rths::target;
  TextLine line;
  line.text("target: unexpected exception ").unsigned_decimal(active_exception()).text("\n");
  console_write(line.c_str());
  semihosting_exit(false);
}

}  // extern "C"

// The header placeholder (kImageHeader) is generated into every image: image_header.cpp.in.

// The Cortex-M4 vector table: initial stack pointer, then the handlers by exception number,
// then the board's external interrupts (none used; 32 covers those the AN386 wires up).
__attribute__((section(".isr_vector"), used)) const Handler kVectorTable[16 + 32] = {
    reinterpret_cast<Handler>(__stack_top__),
    reset_handler,
    fault_handler,  // NMI
    fault_handler,  // HardFault
    fault_handler,  // MemManage
    fault_handler,  // BusFault
    fault_handler,  // UsageFault
    nullptr, nullptr, nullptr, nullptr,
    vPortSVCHandler,               // SVCall
    unexpected_interrupt_handler,  // DebugMonitor
    nullptr,
    xPortPendSVHandler,            // PendSV
    systick_handler,
    unexpected_interrupt_handler, unexpected_interrupt_handler, unexpected_interrupt_handler,
    unexpected_interrupt_handler, unexpected_interrupt_handler, unexpected_interrupt_handler,
    unexpected_interrupt_handler, unexpected_interrupt_handler,
    kernel_timer_handler,  // IRQ 8: CMSDK timer 0
    unexpected_interrupt_handler, unexpected_interrupt_handler, unexpected_interrupt_handler,
    unexpected_interrupt_handler, unexpected_interrupt_handler, unexpected_interrupt_handler,
    unexpected_interrupt_handler, unexpected_interrupt_handler, unexpected_interrupt_handler,
    unexpected_interrupt_handler, unexpected_interrupt_handler, unexpected_interrupt_handler,
    unexpected_interrupt_handler, unexpected_interrupt_handler, unexpected_interrupt_handler,
    unexpected_interrupt_handler, unexpected_interrupt_handler, unexpected_interrupt_handler,
    unexpected_interrupt_handler, unexpected_interrupt_handler, unexpected_interrupt_handler,
    unexpected_interrupt_handler, unexpected_interrupt_handler,
};
