// The FreeRTOS images: the same RTHS test as the bare-metal image (main.cpp), with the control
// tick in the SysTick interrupt above the kernel and the rest of the node in tasks.
//
//   SysTick, priority 0 (above configMAX_SYSCALL_INTERRUPT_PRIORITY: never masked by the
//     kernel, never calls it): the control tick, the replay rig's step, the tick's record into
//     the telemetry ring, the watchdog's time stamps. Exactly the bare-metal interrupt's work.
//   CMSDK timer 0, lowest priority: the kernel's own tick (1 kHz).
//   Tasks, highest first:
//     supervisor (4)     operator commands to the tick, the run's start and end, the report;
//     telemetry (3)      drains the ring into the run summary (the history checksum);
//     communication (2)  the XCP slave fed from the transport's command queue;
//     peer (1)           the scripted calibration master at the far end of the transport
//                        (bsp/rtos/scripted_xcp_master.hpp): status polls, or with `stress`
//                        repeated activations and malformed frames;
//     idle (0).
// The communication task and the peer hand frames back and forth without pause, so no task
// ever waits for work for long and the idle task gets only what is left: the tick's start
// jitter is measured with every task busy.
//
// Coefficient sets activated over XCP reach the tick only through the calibration pages'
// atomic publish (firmware/calibration/calibration_pages.hpp), taken at the tick's start. The
// interrupt checks the CRC of every set it is about to take (a torn set would fail it).
#include <cstdint>
#include <cstring>
#include <new>

#include "FreeRTOS.h"
#include "queue.h"
#include "task.h"
#include "bsp/mps2-an386/image_arguments.hpp"
#include "bsp/mps2-an386/mps2_board.hpp"
#include "bsp/mps2-an386/mps2_registers.hpp"
#include "bsp/mps2-an386/run_report.hpp"
#include "bsp/mps2-an386/semihosting.hpp"
#include "bsp/mps2-an386/stack_paint.hpp"
#include "bsp/mps2-an386/target_test_data.hpp"
#include "bsp/mps2-an386/text_line.hpp"
#include "bsp/mps2-an386/tick_timer.hpp"
#include "bsp/rtos/queue_can_transport.hpp"
#include "bsp/rtos/scripted_xcp_master.hpp"
#include "bsp/rtos/static_task.hpp"
#include "firmware/calibration/calibration_pages.hpp"
#include "firmware/calibration/flash_coefficient_store.hpp"
#include "firmware/core/crc32_table.hpp"
#include "firmware/core/spsc_ring.hpp"
#include "firmware/tick/control_tick.hpp"
#include "firmware/xcp/xcp_on_can.hpp"
#include "firmware/xcp/xcp_slave.hpp"

namespace {

using rths::target::Mps2Board;

rths::EmulatedRig rig;
Mps2Board board(rig);
rths::GroundMotionBuffer ground_motion;  // the board's 512 KiB ground-motion record: in .bss
rths::ControlTick<Mps2Board> tick(board, ground_motion);
rths::target::TickTimer tick_timer;
rths::target::FreeRunningClock clock;
rths::target::ImageArguments arguments;
rths::target::TickTimingCounters counters;

rths::CalibrationPages pages;
rths::RamFlashRegion<2 * rths::kFlashSlotSize> flash_region;
rths::FlashCoefficientStore<rths::RamFlashRegion<2 * rths::kFlashSlotSize>> store(flash_region);
rths::CoefficientImage set_a, set_b;  // the stress script's two sets
rths::rtos::ScriptedXcpMaster master(set_a, set_b);
rths::rtos::QueueCanTransport transport;


// The tick's records for the telemetry task: 64 ticks (62 ms) of slack.
rths::SpscRing<rths::TickRecord, 64> telemetry_ring;

// Operator commands (arm, start, hold, reset) for the supervisor task to hand to the tick.
constexpr UBaseType_t kOperatorQueueDepth = 4;
StaticQueue_t operator_queue_control;
std::uint8_t operator_queue_storage[kOperatorQueueDepth * sizeof(rths::SafetyCommand)];
QueueHandle_t operator_queue = nullptr;

rths::rtos::StaticTask<1024> supervisor_task;
rths::rtos::StaticTask<512> telemetry_task;
rths::rtos::StaticTask<2048> communication_task;
rths::rtos::StaticTask<512> peer_task;
StaticTask_t idle_task_control;
StackType_t idle_task_stack[configMINIMAL_STACK_SIZE];

enum Priority : UBaseType_t { kIdle = 0, kPeer = 1, kCommunication = 2, kTelemetry = 3, kSupervisor = 4 };

// Written by the tick interrupt only (each one word), read by the tasks.
volatile std::uint32_t ticks_to_run = 0;
std::uint32_t tick_rate_hz = 0;  // the exported rig configuration's
volatile bool run_finished = false;
volatile std::uint32_t sets_checked = 0;  // sets taken by the tick whose CRC held
volatile std::uint32_t torn_sets = 0;     // sets whose CRC did not (must stay 0)

// The tick interrupt's time by the task it interrupted, so that each task's load can be given
// without the interrupt's time (FreeRTOS's run-time counter includes it). Indexed like kTaskNames.
constexpr int kTaskCount = 5;
const char* const kTaskNames[kTaskCount] = {"supervisor", "telemetry", "communication", "peer", "idle"};
TaskHandle_t task_handles[kTaskCount] = {};
std::uint32_t isr_counts_in_task[kTaskCount] = {};
std::uint32_t isr_counts_elsewhere = 0;  // before the tasks ran, or in the kernel's switch

}  // namespace
// The kernel's current task (tasks.c); read, one word, by the tick interrupt for the split above.
extern "C" void* volatile pxCurrentTCB;
namespace {

void attribute_interrupt(std::uint32_t counts) {
  void* const current = pxCurrentTCB;
  for (int i = 0; i < kTaskCount; ++i) {
    if (task_handles[i] == current) {
      isr_counts_in_task[i] += counts;
      return;
    }
  }
  isr_counts_elsewhere += counts;
}

// Written by the tasks, read by the report.
volatile std::uint32_t telemetry_records = 0;
std::uint32_t configuration_stack_bytes = 0;

// The set the tick is about to take at this tick's start, checked whole.
void check_pending_set() {
  if (!pages.activation_pending()) return;
  const rths::CoefficientImage& next = pages.active();
  if (rths::crc32_by_table(&next, offsetof(rths::CoefficientImage, crc32)) == next.crc32)
    sets_checked = sets_checked + 1;
  else
    torn_sets = torn_sets + 1;
}

bool refuse(const char* what, rths::Status status) {
  if (status == rths::Status::ok) return false;
  rths::target::TextLine line;
  rths::target::print_line(line.text("target: the firmware refused the ").text(what).text(": ").text(rths::describe(status)).c_str());
  return true;
}

[[gnu::noinline]] bool refuse_arguments() {
  static char line[160];
  if (!rths::target::command_line(line, sizeof line)) return false;
  const char* problem = nullptr;
  if (rths::target::parse_image_arguments(line, arguments, problem)) return false;
  rths::target::TextLine out;
  rths::target::print_line(
      out.text("target: unknown or malformed argument '").text(problem).text("' (long-tick=K:P, stall=K:S, ticks=N, stress)").c_str());
  return true;
}

template <class T>
void copy_configuration(T& destination, const unsigned char (&bytes)[sizeof(T)]) {
  std::memcpy(&destination, bytes, sizeof(T));
}

void print_task(int index, std::uint32_t stack_bytes, std::uint32_t total_counts) {
  using rths::target::TextLine;
  TaskHandle_t task = task_handles[index];
  const std::uint32_t unused_bytes = uxTaskGetStackHighWaterMark(task) * sizeof(StackType_t);
  const std::uint32_t run = ulTaskGetRunTimeCounter(task);
  const std::uint32_t own = run - isr_counts_in_task[index];
  TextLine l;
  rths::target::print_line(l.text("target: task ").text(kTaskNames[index])
                               .text(" stack_used_bytes=").unsigned_decimal(stack_bytes - unused_bytes)
                               .text(" stack_bytes=").unsigned_decimal(stack_bytes)
                               .text(" run_counts=").unsigned_decimal(own)
                               .text(" load_percent=").fixed(total_counts ? 100.0 * own / total_counts : 0.0, 2)
                               .c_str());
}

void print_report(std::uint32_t run_counts, std::uint32_t isr_stack_bytes) {
  using namespace rths::target;
  print_run_summary(board.summary, tick_rate_hz);
  print_tick_timing(counters, tick_rate_hz);
  print_counter("rtos", 1);
  print_counter("run_time_counts", run_counts);
  print_counter("stack_size_bytes", stack_size_bytes());
  print_counter("stack_used_configuration_bytes", configuration_stack_bytes);
  print_counter("isr_stack_used_bytes", isr_stack_bytes);
  // Each task's run time without the tick interrupt's, then the interrupt's own.
  print_task(0, supervisor_task.stack_bytes(), run_counts);
  print_task(1, telemetry_task.stack_bytes(), run_counts);
  print_task(2, communication_task.stack_bytes(), run_counts);
  print_task(3, peer_task.stack_bytes(), run_counts);
  print_task(4, sizeof idle_task_stack, run_counts);
  std::uint32_t isr_counts = isr_counts_elsewhere;
  for (std::uint32_t counts : isr_counts_in_task) isr_counts += counts;
  print_counter("isr_counts", isr_counts);
  print_fixed_counter("isr_load_percent", run_counts ? 100.0 * isr_counts / run_counts : 0.0, 2);
  print_counter("telemetry_records", telemetry_records);
  print_counter("telemetry_overflows", telemetry_ring.overflows());
  print_counter("sets_checked_by_tick", sets_checked);
  print_counter("torn_sets", torn_sets);
  print_counter("activations_published", pages.activations());
  const rths::rtos::MasterCounters& m = master.counters();
  print_counter("master_frames_sent", m.frames_sent);
  print_counter("master_responses", m.responses);
  print_counter("master_activations_accepted", m.activations_accepted);
  print_counter("master_activations_busy", m.activations_busy);
  print_counter("master_corrupted_sets_refused", m.corrupted_sets_refused);
  print_counter("master_malformed_refused", m.malformed_refused);
  print_counter("master_oversized_sent", m.oversized_sent);
  print_counter("master_unexpected_responses", m.unexpected_responses);
  print_counter("transport_refused_oversized", transport.refused_oversized());
  print_counter("active_design_id", pages.active().design_id);
  { TextLine l; print_line(l.text("target: safety_state=").text(rths::state_name(tick.safety().state())).c_str()); }
  print_watchdog(board.watchdog, tick.safety().cause(), board.trip);
}

// --- tasks ----------------------------------------------------------------------------------

void telemetry_body(void*) {
  rths::TickRecord record;
  for (;;) {
    while (telemetry_ring.pop(record)) {
      board.publish(record);
      telemetry_records = telemetry_records + 1;
    }
    vTaskDelay(1);
  }
}

void communication_body(void*) {
  // Made here, once the rig's tick rate is known (the slave keeps a copy of its configuration);
  // in static storage (placement, no heap).
  rths::xcp::XcpSlaveConfiguration configuration;
  configuration.tick_rate_hz = tick_rate_hz;
  configuration.calibration_protected = false;  // the scripted bench master has no key
  configuration.store = &store;                 // persisted before the RES, as on every node
  alignas(rths::xcp::XcpSlave) static unsigned char slave_storage[sizeof(rths::xcp::XcpSlave)];
  rths::xcp::XcpSlave& slave = *new (slave_storage) rths::xcp::XcpSlave(pages, configuration);
  slave.set_test_running(true);
  rths::xcp::XcpOnCan<rths::rtos::QueueCanTransport> xcp(slave, transport, rths::xcp::XcpCanIdentifiers{});
  for (;;) {
    transport.wait_for_command();
    // The kernel's millisecond count: the slave ends idle sessions by it (off unless the
    // configuration sets session_timeout_ms).
    xcp.poll(std::uint32_t(xTaskGetTickCount() * portTICK_PERIOD_MS));
  }
}

// The operator's hold, asked for by the far end once the tick has passed `hold=K`.
void maybe_ask_for_hold() {
  static bool asked = false;
  if (asked || arguments.hold_tick == arguments.kNone || tick.tick() < arguments.hold_tick) return;
  const rths::SafetyCommand hold = rths::SafetyCommand::hold;
  asked = xQueueSend(operator_queue, &hold, 0) == pdTRUE;
}

void peer_body(void*) {
  rths::CanFrame frame;
  for (;;) {
    maybe_ask_for_hold();
    if (!master.next_frame(frame)) {
      if (master.done()) vTaskSuspend(nullptr);
      continue;
    }
    const std::uint32_t busy_before = master.counters().activations_busy;
    frame.id = rths::xcp::XcpCanIdentifiers{}.command_id;  // the node's default identifiers
    transport.deliver(frame);
    if (!master.expects_response()) continue;
    rths::CanFrame response;
    if (transport.collect(response, pdMS_TO_TICKS(100))) master.on_response(response);
    // The tick has not taken the previous set yet: give it a kernel tick before asking again.
    if (master.counters().activations_busy != busy_before) vTaskDelay(1);
  }
}

void supervisor_body(void*) {
  using namespace rths::target;
  // The main stack is the interrupts' only from here on (the scheduler reset MSP to its top):
  // paint all of it with interrupts off, for the tick interrupt's own depth.
  asm volatile("cpsid i" ::: "memory");
  for (volatile std::uint32_t* word = __stack_limit__; word < __stack_top__; ++word) *word = kStackPaint;
  asm volatile("cpsie i" ::: "memory");

  task_handles[4] = xTaskGetIdleTaskHandle();
  board.watchdog.configure(kBoardClockHz, tick_rate_hz);
  const std::uint32_t run_start = clock.elapsed();
  tick_timer.start(tick_rate_hz, false);
  rths::SafetyCommand command;
  while (!run_finished) {
    if (xQueueReceive(operator_queue, &command, 1) == pdTRUE) tick.request_safety(command);
  }
  const std::uint32_t run_counts = clock.elapsed() - run_start;
  master.finish();
  // The telemetry task drains what the last ticks wrote.
  while (telemetry_records + telemetry_ring.overflows() < counters.isr_entries) vTaskDelay(1);
  const std::uint32_t isr_stack_bytes = stack_used_bytes();
  vTaskSuspendAll();
  print_report(run_counts, isr_stack_bytes);
  semihosting_exit(true);
}

}  // namespace

// --- the control tick ------------------------------------------------------------------------

extern "C" void systick_handler() {
  const std::uint32_t start = clock.elapsed();
  const std::uint32_t index = counters.tick_started(start, rths::target::kBoardClockHz, tick_rate_hz);
  // The firmware's window starts here: the counters above are the test's instrumentation.
  const std::uint32_t window_start = clock.elapsed();
  board.watchdog.tick_started(start);
  tick_timer.program_next_period(arguments.extra_periods_programmed_at(index));
  check_pending_set();
  tick.run_once();
  const std::uint32_t after_tick = clock.elapsed();
  // Not the firmware (mps2_board.hpp): the replay rig's step and its converters' sampling;
  // then the record into the ring (never waits: a full ring drops and counts).
  rig.advance();
  board.sample_sensors();
  telemetry_ring.push(board.last_record());
  const std::uint32_t after_rig = clock.elapsed();
  counters.add_durations(after_tick - window_start, after_rig - after_tick);
  if (index == arguments.long_tick) {  // test hook: a tick that outlasts its period
    const std::uint32_t until = std::uint32_t(std::uint64_t(tick_timer.period_counts()) * arguments.long_tick_percent / 100);
    while (clock.elapsed() - start < until) {
    }
  }
  const std::uint32_t end = clock.elapsed();
  board.watchdog.tick_finished(end);
  attribute_interrupt(end - start);
  if (tick.tick() >= ticks_to_run) {
    tick_timer.stop();
    run_finished = true;
  }
}

// --- the kernel's hooks and its tick timer ---------------------------------------------------

extern "C" {

// The kernel's tick on CMSDK timer 0 (IRQ 8) at the kernel's priority, and SysTick (the
// control tick) at priority 0. Called by the kernel when the scheduler starts, after it has
// set SysTick's priority to its own (the port assumes SysTick is its tick): set it back here.
void vPortSetupTimerInterrupt() {
  using namespace rths::target;
  register_at(kShpr3) = (register_at(kShpr3) & 0x00FFFFFFu) | (std::uint32_t(RTHS_CONTROL_TICK_PRIORITY) << 24);
  register_at(kTimer0Control) = 0;
  register_at(kTimer0Reload) = kBoardClockHz / configTICK_RATE_HZ - 1;
  register_at(kTimer0Value) = kBoardClockHz / configTICK_RATE_HZ - 1;
  register_at(kTimer0InterruptClear) = 1;
  *reinterpret_cast<volatile std::uint8_t*>(kNvicPriority0 + kTimer0Irq) = configKERNEL_INTERRUPT_PRIORITY;
  register_at(kNvicEnable0) = 1u << kTimer0Irq;
  register_at(kTimer0Control) = kTimerEnable | kTimerInterruptEnable;
}

void xPortSysTickHandler();
void kernel_timer_handler() {
  rths::target::register_at(rths::target::kTimer0InterruptClear) = 1;
  xPortSysTickHandler();
}

void vApplicationGetIdleTaskMemory(StaticTask_t** control, StackType_t** stack, configSTACK_DEPTH_TYPE* words) {
  *control = &idle_task_control;
  *stack = idle_task_stack;
  *words = configMINIMAL_STACK_SIZE;
}

void vApplicationStackOverflowHook(TaskHandle_t, char* name) {
  rths::target::TextLine line;
  rths::target::print_line(line.text("target: stack overflow in task ").text(name).c_str());
  rths::target::semihosting_exit(false);
}

void rths_rtos_assert_failed(const char* file, int line_number) {
  rths::target::TextLine line;
  rths::target::print_line(line.text("target: FreeRTOS assertion failed: ").text(file).text(":").unsigned_decimal(line_number).c_str());
  rths::target::semihosting_exit(false);
}

void rths_rtos_start_run_time_clock() { clock.start(); }
std::uint32_t rths_rtos_run_time_counter() { return clock.elapsed(); }

}  // extern "C"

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
  if (refuse_arguments()) return 1;
  if (refuse("rig", rig.configure(emulated_rig_configuration))) return 1;
  if (refuse("configuration", tick.configure(rig_configuration, structure, coefficients))) return 1;
  if (refuse("ground motion", tick.ground_motion().load(kGroundAcceleration, kGroundAccelerationSamples))) return 1;
  tick_rate_hz = rig_configuration.tick_rate_hz;
  pages.boot(nullptr, coefficients, tick_rate_hz);  // no store yet: the test's set is the active one
  tick.attach_calibration(&pages);
  rths::rtos::make_alternating_sets(coefficients, set_a, set_b);
  ticks_to_run = arguments.ticks < kTestTicks ? arguments.ticks : kTestTicks;
  board.sample_sensors();  // the first tick's converter readings, at rest
  configuration_stack_bytes = stack_used_bytes();

  transport.create();
  operator_queue = xQueueCreateStatic(kOperatorQueueDepth, sizeof(rths::SafetyCommand), operator_queue_storage,
                                      &operator_queue_control);
  master.start(arguments.stress ? rths::rtos::MasterScript::stress : rths::rtos::MasterScript::poll);
  supervisor_task.create(supervisor_body, "supervisor", kSupervisor);
  telemetry_task.create(telemetry_body, "telemetry", kTelemetry);
  communication_task.create(communication_body, "comm", kCommunication);
  peer_task.create(peer_body, "peer", kPeer);
  task_handles[0] = supervisor_task.handle();
  task_handles[1] = telemetry_task.handle();
  task_handles[2] = communication_task.handle();
  task_handles[3] = peer_task.handle();
  vTaskStartScheduler();  // does not return
  print_line("target: the scheduler did not start");
  return 1;
}
