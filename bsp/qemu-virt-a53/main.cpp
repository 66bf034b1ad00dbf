// The bare-metal Cortex-A53 image on QEMU's `virt` machine: the same RTHS test as the Cortex-M
// images (bsp/mps2-an386/main.cpp), the tick in the generic timer's interrupt through the GIC,
// and an XCP node on the CTU CAN FD controller (a PCI device the image finds and places itself)
// that takes coefficient uploads into the running image.
//
// Why bare metal and not FreeRTOS's AArch64 port: the node has two activities, the tick (an
// interrupt) and the XCP node (the main loop, polling the controller), and the calibration
// pages already make their hand-over safe without a kernel; a port would add an EL1 kernel
// configuration (GIC, timer, stacks per task) for no behaviour the test can see. The FreeRTOS
// images of the Cortex-M boards (issue 15) cover the tasked arrangement.
//
//   IRQ, generic timer (PPI 30): control tick, replay rig, record, time stamps, switch window.
//   IRQ, CAN card (PCI INTA, a GIC SPI): frames wait in the RX FIFO; the handler only disarms
//     it and wakes the main loop.
//   Main loop: sleeps in WFI; after each wake-up the XCP node drains the controller, answers,
//     and re-arms the receive interrupt.
// After the test's ticks: the summary, then with `serve` on the semihosting command line the
// node goes on serving XCP (status reads, uploads) until QEMU is stopped; else exit.
#include <cstdint>
#include <cstring>

#include "bsp/mps2-an386/mps2_board.hpp"
#include "bsp/mps2-an386/run_report.hpp"
#include "bsp/mps2-an386/semihosting.hpp"
#include "bsp/mps2-an386/target_test_data.hpp"
#include "bsp/mps2-an386/text_line.hpp"
#include "bsp/qemu-virt-a53/cfi_flash_region.hpp"
#include "bsp/qemu-virt-a53/dual_format_xcp_node.hpp"
#include "bsp/qemu-virt-a53/generic_timer.hpp"
#include "bsp/qemu-virt-a53/gic.hpp"
#include "bsp/qemu-virt-a53/pci_ecam.hpp"
#include "bsp/qemu-virt-a53/switch_window.hpp"
#include "bsp/qemu-virt-a53/virt_memory_map.hpp"
#include "drivers/can/ctucanfd.hpp"
#include "firmware/calibration/calibration_pages.hpp"
#include "firmware/calibration/flash_coefficient_store.hpp"
#include "firmware/tick/control_tick.hpp"


namespace {

using rths::target::Mps2Board;  // the board as the tick sees it: the replay rig's converters (board-independent)
using rths::target::TextLine;

constexpr std::uint16_t kCtuVendorId = 0x1760;  // the CTU CAN FD PCIe card
constexpr std::uint16_t kCtuDeviceId = 0xFF00;
constexpr std::uint32_t kCtuCore0Offset = 0x0000;  // in BAR1; core 1 at 0x4000
constexpr std::uint8_t kTickPriority = 0x80;
constexpr std::uint8_t kCanPriority = 0xA0;  // below the tick (no preemption: IRQs stay masked in handlers)

rths::EmulatedRig rig;
Mps2Board board(rig);
rths::GroundMotionBuffer ground_motion;  // the board's 512 KiB ground-motion record: in .bss
rths::ControlTick<Mps2Board> tick(board, ground_motion);
rths::target::Gic gic;
rths::target::GenericTickTimer tick_timer;
rths::target::TickTimingCounters counters;
rths::target::PciEcam pci(rths::target::virt::kPciEcamBase, rths::target::virt::kPciMmioBase, rths::target::virt::kPciMmioEnd);
rths::CalibrationPages pages;
rths::target::CfiFlashRegion flash_region;
rths::FlashCoefficientStore<rths::target::CfiFlashRegion> store(flash_region);
rths::target::SwitchWindow switch_window;

alignas(rths::ctucanfd::CtuCanFd) unsigned char can_storage[sizeof(rths::ctucanfd::CtuCanFd)];
alignas(rths::target::DualFormatXcpNode) unsigned char node_storage[sizeof(rths::target::DualFormatXcpNode)];
rths::ctucanfd::CtuCanFd* can = nullptr;
rths::target::DualFormatXcpNode* node = nullptr;

std::uint64_t clock_start = 0;  // counter at the clock's start: stamps are 32-bit counts from it
std::uint32_t clock_hz = 0;
std::uint32_t tick_rate_hz = 0;
volatile std::uint32_t ticks_to_run = 0;
volatile bool run_finished = false;
std::uint32_t wakeups = 0;
std::uint32_t unexpected_interrupts = 0;
std::uint32_t can_interrupt_id = 0;  // 0: no CAN card
volatile bool can_pending = false;   // set by the CAN interrupt, cleared by the main loop
std::uint32_t can_interrupts = 0;
bool serve_after_run = false;
bool spin = false;  // `spin`: the main loop polls instead of sleeping in WFI (see main())
std::uint32_t ticks_argument = 0xFFFFFFFFu;

std::uint32_t elapsed_counts() { return std::uint32_t(rths::target::counter_now() - clock_start); }
std::uint32_t now_ms() { return std::uint32_t((rths::target::counter_now() - clock_start) / (clock_hz / 1000u)); }

void print(TextLine& line) { rths::target::print_line(line.c_str()); }

template <class T>
void copy_configuration(T& destination, const unsigned char (&bytes)[sizeof(T)]) {
  std::memcpy(&destination, bytes, sizeof(T));
}

bool refuse(const char* what, rths::Status status) {
  if (status == rths::Status::ok) return false;
  TextLine line;
  print(line.text("target: the firmware refused the ").text(what).text(": ").text(rths::describe(status)));
  return true;
}

bool starts_with(const char* text, const char* prefix) {
  while (*prefix)
    if (*text++ != *prefix++) return false;
  return true;
}
bool has_dot(const char* text) {
  for (; *text; ++text)
    if (*text == '.') return true;
  return false;
}

// "ticks=N" (a shorter run) and "serve" (keep the XCP node after the run).
bool parse_arguments() {
  static char line[160];
  if (!rths::target::command_line(line, sizeof line)) return true;
  for (char* word = line; *word;) {
    char* end = word;
    while (*end && *end != ' ') ++end;
    const char saved = *end;
    *end = '\0';
    if (starts_with(word, "serve") && word[5] == '\0') {
      serve_after_run = true;
    } else if (starts_with(word, "spin") && word[4] == '\0') {
      spin = true;
    } else if (starts_with(word, "ticks=") && word[6] != '\0') {
      std::uint32_t value = 0;
      for (const char* digit = word + 6; *digit; ++digit) {
        if (*digit < '0' || *digit > '9') goto bad;
        value = value * 10 + std::uint32_t(*digit - '0');
      }
      ticks_argument = value;
    } else if (word[0] != '\0' && !has_dot(word)) {  // the image's own name has a dot
    bad:
      TextLine out;
      print(out.text("target: unknown or malformed argument '").text(word).text("' (ticks=N, serve, spin)"));
      return false;
    }
    *end = saved;
    word = saved ? end + 1 : end;
  }
  return true;
}

void print_pci() {
  for (int i = 0; i < pci.count(); ++i) {
    const rths::target::PciFunction& f = pci.function(i);
    TextLine line;
    line.text("target: pci 00:").hex(f.device, 2).text(".").unsigned_decimal(f.function).text(" ").hex(f.vendor_id, 4).text(":").hex(f.device_id, 4);
    for (int b = 0; b < 6; ++b) {
      if (f.bars[b].size == 0) continue;
      line.text(" bar").unsigned_decimal(b).text("=0x").hex(f.bars[b].address, 8).text("/").unsigned_decimal(f.bars[b].size);
    }
    print(line);
  }
}

// The CTU CAN FD controller: found on the PCI bus, started at 1 Mbit/s nominal, 2 Mbit/s data.
void start_can(const rths::xcp::XcpSlaveConfiguration& configuration) {
  const rths::target::PciFunction* card = pci.find(kCtuVendorId, kCtuDeviceId);
  if (card == nullptr) {
    rths::target::print_line("target: can: no CTU CAN FD card on the PCI bus (the run goes on without a node)");
    return;
  }
  const std::uintptr_t core = std::uintptr_t(card->bars[1].address) + kCtuCore0Offset;
  can = new (can_storage) rths::ctucanfd::CtuCanFd(core);
  const rths::ctucanfd::StartResult result = can->start(rths::ctucanfd::CtuCanFdConfiguration{});
  TextLine line;
  line.text("target: can: ctucanfd core 0 at 0x").hex(core, 8).text(": ").text(rths::ctucanfd::start_result_name(result));
  if (result != rths::ctucanfd::StartResult::ok) {
    print(line);
    can = nullptr;
    return;
  }
  line.text(", version ").unsigned_decimal(can->version() >> 8).text(".").unsigned_decimal(can->version() & 0xFF);
  line.text(", BTR 0x").hex(can->nominal_timing_register_value(), 8).text(" BTR_FD 0x").hex(can->data_timing_register_value(), 8);
  line.text(can->timing_retained() ? ", bit timing retained" : ", bit timing not retained (not emulated)");
  print(line);
  node = new (node_storage) rths::target::DualFormatXcpNode(*can, pages, configuration);
  if (card->interrupt_pin >= 1 && card->interrupt_pin <= 4)
    can_interrupt_id = rths::target::virt::pci_interrupt_id(card->device, card->interrupt_pin);
}

// After a wake-up: the node drains the controller and answers; the receive interrupt is armed
// again (it fires at once if a frame came in meanwhile).
void serve_can() {
  if (node == nullptr) return;
  if (can_pending) {
    can_pending = false;
    node->poll(now_ms());
    can->service();
    can->arm_receive_interrupt();
  }
  switch_window.print_completed();
}

void print_can_report() {
  if (can == nullptr) return;
  const rths::ctucanfd::CtuCanFdCounters& c = can->counters();
  const rths::ctucanfd::CtuCanFdHealth h = can->health();
  using rths::target::print_counter;
  print_counter("can_frames_sent", c.frames_sent);
  print_counter("can_frames_received", c.frames_received);
  print_counter("can_hardware_frames_sent", can->hardware_frames_sent());
  print_counter("can_hardware_frames_received", can->hardware_frames_received());
  print_counter("can_send_refused_full", c.send_refused_full);
  print_counter("can_send_refused_invalid", c.send_refused_invalid);
  print_counter("can_transmit_failures", c.transmit_failures);
  print_counter("can_data_overruns", c.data_overruns);
  print_counter("can_bus_off_entries", c.bus_off_entries);
  print_counter("can_error_passive_entries", c.error_passive_entries);
  print_counter("can_tec", h.transmit_errors);
  print_counter("can_rec", h.receive_errors);
  { TextLine l; print(l.text("target: can_fault_state=").text(rths::ctucanfd::fault_state_name(h.state))); }
  print_counter("can_interrupts", can_interrupts);
  print_counter("xcp_format_changes", node->format_changes());
  print_counter("xcp_responses_lost", node->responses_lost());
}

void print_tick_timing() {
  using namespace rths::target;
  const TickTimingCounters& c = counters;
  const std::uint32_t n = c.isr_entries ? c.isr_entries : 1;
  print_counter("isr_entries", c.isr_entries);
  print_counter("clock_hz", clock_hz);
  print_counter("tick_rate_hz", tick_rate_hz);
  print_counter("first_to_last_tick_counts", c.last_stamp - c.first_stamp);
  print_signed_counter("tick_start_error_min_counts_x1024", c.earliest_start);
  print_signed_counter("tick_start_error_max_counts_x1024", c.latest_start);
  print_signed_counter("tick_latency_min_counts", c.latency_min);
  print_signed_counter("tick_latency_max_counts", c.latency_max);
  print_fixed_counter("tick_latency_mean_counts", double(c.latency_sum) / n, 3);
  print_counter("tick_counts_min", c.tick_counts_min);
  print_counter("tick_counts_max", c.tick_counts_max);
  print_fixed_counter("tick_counts_mean", double(c.tick_counts_sum) / n, 2);
  print_counter("rig_counts_min", c.rig_counts_min);
  print_counter("rig_counts_max", c.rig_counts_max);
  print_counter("wfi_wakeups", wakeups);
  print_counter("unexpected_interrupts", unexpected_interrupts);
}

void print_report() {
  using namespace rths::target;
  print_run_summary(board.summary, tick_rate_hz);
  print_tick_timing();
  print_counter("activations_published", pages.activations());
  print_counter("switches_taken", switch_window.switches());
  print_counter("active_design_id", pages.active().design_id);
  print_can_report();
  print_watchdog(board.watchdog, tick.safety().cause(), board.trip);
}

}  // namespace

// ---- the tick ----------------------------------------------------------------------------

extern "C" void irq_handler() {
  const std::uint32_t id = gic.acknowledge();
  if (id == can_interrupt_id && can != nullptr) {
    can->disarm_receive_interrupt();
    can_pending = true;
    ++can_interrupts;
    gic.end_of_interrupt(id);
    return;
  }
  if (id != rths::target::virt::kPhysicalTimerInterrupt) {
    if (id != rths::target::Gic::kSpurious) {
      ++unexpected_interrupts;
      gic.end_of_interrupt(id);
    }
    return;
  }
  const std::uint32_t start = elapsed_counts();
  counters.tick_started(start, clock_hz, tick_rate_hz);
  const std::uint32_t window_start = elapsed_counts();
  board.watchdog.tick_started(start);
  tick_timer.program_next_period();
  const bool switching = pages.activation_pending();  // the tick takes a published set at its start
  tick.run_once();
  const std::uint32_t after_tick = elapsed_counts();
  rig.advance();
  board.sample_sensors();
  board.publish_record();
  switch_window.add(board.last_record(), switching, pages.active().design_id);
  const std::uint32_t after_rig = elapsed_counts();
  counters.add_durations(after_tick - window_start, after_rig - after_tick);
  board.watchdog.tick_finished(elapsed_counts());
  if (tick.tick() >= ticks_to_run) {
    tick_timer.stop();
    run_finished = true;
  }
  gic.end_of_interrupt(id);
}

int main() {
  using namespace rths::target;
  static rths::RigConfiguration rig_configuration;
  static rths::EmulatedRigConfiguration emulated_rig_configuration;
  static rths::StructureConfiguration structure;
  static rths::CoefficientImage coefficients;
  copy_configuration(rig_configuration, kRigConfigurationBytes);
  copy_configuration(emulated_rig_configuration, kEmulatedRigConfigurationBytes);
  copy_configuration(structure, kStructureConfigurationBytes);
  copy_configuration(coefficients, kCoefficientImageBytes);

  if (kControllerArithmetic != rths::BuildArithmetic::kind) {
    print_line("target: the test was exported for another controller arithmetic than this image's");
    return 1;
  }
  if (!parse_arguments()) return 1;
  if (refuse("rig", rig.configure(emulated_rig_configuration))) return 1;
  if (refuse("configuration", tick.configure(rig_configuration, structure, coefficients))) return 1;
  if (refuse("ground motion", tick.ground_motion().load(kGroundAcceleration, kGroundAccelerationSamples))) return 1;
  tick_rate_hz = rig_configuration.tick_rate_hz;
  ticks_to_run = ticks_argument < kTestTicks ? ticks_argument : kTestTicks;

  // The persisted set (pflash unit 1) if it passes the activation check, else the test's own.
  const rths::Status boot = pages.boot(&store, coefficients, tick_rate_hz);
  {
    TextLine line;
    line.text("target: boot: ");
    if (boot == rths::Status::ok)
      line.text("stored set from flash (slot ").unsigned_decimal(std::uint32_t(store.newest_valid_slot())).text(")");
    else if (store.newest_valid_slot() < 0)
      line.text("no stored set in flash, the test's set");
    else
      line.text("stored set refused (").text(rths::describe(boot)).text("), the test's set");
    line.text(": design_id 0x").hex(pages.active().design_id, 8).text(" crc 0x").hex(pages.active().crc32, 8);
    print(line);
  }
  tick.attach_calibration(&pages);

  if (pci.enumerate() < 0) {
    TextLine line;
    print(line.text("target: pci: ").text(pci.problem()));
    return 1;
  }
  print_pci();
  rths::xcp::XcpSlaveConfiguration configuration;
  configuration.tick_rate_hz = tick_rate_hz;
  configuration.store = &store;
  configuration.boot_source = boot == rths::Status::ok ? 1 : 0;
  configuration.seed_entropy = std::uint32_t(counter_now());
  start_can(configuration);

  board.sample_sensors();
  clock_hz = counter_frequency_hz();
  clock_start = counter_now();
  board.watchdog.configure(clock_hz, tick_rate_hz);
  gic.start();
  gic.enable_private(virt::kPhysicalTimerInterrupt, kTickPriority);
  if (node) node->set_test_running(ticks_to_run > 0);
  if (node) print_line("target: xcp: serving on CAN id 0x7F0 (responses 0x7F1), classic and CAN FD");
  if (can_interrupt_id != 0) {
    gic.enable_shared(can_interrupt_id, kCanPriority);
    can->arm_receive_interrupt();
  }
  if (ticks_to_run > 0) {
    tick_timer.start(tick_rate_hz);
    asm volatile("msr daifclr, #2" ::: "memory");  // IRQs on (the WFI path masks them around its check)
    // `spin` is for QEMU's -icount without sleeping: the core never idles, so virtual time
    // advances only with instructions and a stalled host never makes it jump (with WFI QEMU
    // would let it follow the host's clock while idle, and a host stall of 20 ms would show as
    // 20 missed ticks and trip the watchdog). The interrupts are the same either way.
    for (;;) {
      if (spin) {
        while (!can_pending && !run_finished) {
        }
        if (run_finished) break;
      } else {
        // Masked around the check so that an interrupt cannot slip in between it and the WFI
        // (which would then sleep through it); WFI still wakes on the pending interrupt.
        asm volatile("msr daifset, #2" ::: "memory");
        if (run_finished) break;
        if (!can_pending) asm volatile("wfi" ::: "memory");
        asm volatile("msr daifclr, #2" ::: "memory");
        ++wakeups;
      }
      serve_can();
    }
    asm volatile("msr daifclr, #2" ::: "memory");
  }
  switch_window.print_completed();
  print_report();
  if (node && serve_after_run) {
    node->set_test_running(false);
    print_line("target: run over; serving XCP until stopped");
    for (;;) {
      if (spin) {
        while (!can_pending) {
        }
      } else {
        asm volatile("msr daifset, #2" ::: "memory");
        if (!can_pending) asm volatile("wfi" ::: "memory");
        asm volatile("msr daifclr, #2" ::: "memory");
      }
      serve_can();
      // No tick runs any more to take an activated set: the node takes it itself (the tick's
      // side of the hand-over has no other user now), so the next activation is not busy.
      if (pages.take_pending() != nullptr) {
        TextLine line;
        print(line.text("target: taken after the run: design_id 0x").hex(pages.active().design_id, 8).text(" crc 0x").hex(pages.active().crc32, 8));
      }
    }
  }
  return 0;
}
