// The QEMU image: one RTHS test replayed against the simulated rig, driven by the tick timer.
//
// main() configures the tick from the test compiled into the image, starts the timer and then
// only sleeps (WFI); every tick runs in the SysTick interrupt: the control tick first, then the
// replay rig advances one period with the command just written, exactly as the host's lockstep
// loop does (bsp/host-emu/lockstep_emulation.cpp). After the test's ticks the interrupt stops
// the timer, and main prints the same summary as `rths run` plus the target's own counters.
#include <cstdint>
#include <cstring>

#include "bsp/mps2-an386/mps2_board.hpp"
#include "bsp/mps2-an386/run_report.hpp"
#include "bsp/mps2-an386/semihosting.hpp"
#include "bsp/mps2-an386/stack_paint.hpp"
#include "bsp/mps2-an386/target_test_data.hpp"
#include "bsp/mps2-an386/text_line.hpp"
#include "bsp/mps2-an386/tick_timer.hpp"
#include "bsp/mps2-an386/image_arguments.hpp"
#include "firmware/tick/control_tick.hpp"

namespace {

using rths::target::Mps2Board;

rths::EmulatedRig rig;
Mps2Board board(rig);
rths::GroundMotionBuffer ground_motion;  // the board's 512 KiB ground-motion record: in .bss
rths::ControlTick<Mps2Board> tick(board, ground_motion);
rths::target::TickTimer tick_timer;
rths::target::FreeRunningClock clock;
rths::target::ImageArguments injection;  // from the semihosting command line; none normally

rths::target::TickTimingCounters counters;
std::uint32_t wakeups = 0;  // WFI wake-ups of the main loop
std::uint32_t ticks_to_run = 0;
std::uint32_t tick_rate_hz = 0;  // the exported rig configuration's
volatile bool run_finished = false;
std::uint32_t fpgaio_centiseconds = 0;
// A loop of a known instruction count timed on the 25 MHz clock: checks, in every run, that
// one count is 40 instructions (what -icount shift=0 promises and the per-tick numbers assume).
constexpr std::uint32_t kCalibrationIterations = 100000;  // two instructions each
std::uint32_t calibration_counts = 0;
std::uint32_t configuration_stack_bytes = 0;  // start-up and configuration, deepest
std::uint32_t run_stack_bytes = 0;            // main loop plus the tick interrupt, deepest

template <class T>
void copy_configuration(T& destination, const unsigned char (&bytes)[sizeof(T)]) {
  std::memcpy(&destination, bytes, sizeof(T));
}

void print_summary() {
  using namespace rths::target;
  print_run_summary(board.summary, tick_rate_hz);
  // The target's own lines, "target: name=value", for tests/target/.
  print_tick_timing(counters, tick_rate_hz);
  print_counter("wfi_wakeups", wakeups);
  print_counter("fpgaio_centiseconds", fpgaio_centiseconds);
  print_counter("calibration_instructions", 2 * kCalibrationIterations);
  print_counter("calibration_counts", calibration_counts);
  print_counter("stack_size_bytes", stack_size_bytes());
  print_counter("stack_used_configuration_bytes", configuration_stack_bytes);
  print_counter("stack_used_run_bytes", run_stack_bytes);
  print_watchdog(board.watchdog, tick.safety().cause(), board.trip);
}

bool refuse(const char* what, rths::Status status) {
  if (status == rths::Status::ok) return false;
  rths::target::TextLine line;
  rths::target::print_line(line.text("target: the firmware refused the ").text(what).text(": ").text(rths::describe(status)).c_str());
  return true;
}

// A test exported for another arithmetic than this image's is not run: its host comparison
// would be of a different computation. Not inlined, so that main's frame (which the run's
// stack depth includes) does not hold the message's line buffer.
[[gnu::noinline]] bool refuse_other_arithmetic() {
  if (rths::target::kControllerArithmetic == rths::BuildArithmetic::kind) return false;
  rths::target::TextLine line;
  rths::target::print_line(line.text("target: the test was exported for ")
            .text(rths::arithmetic_name(rths::target::kControllerArithmetic))
            .text(" controller arithmetic, this image computes in ")
            .text(rths::arithmetic_name(rths::BuildArithmetic::kind))
            .text(": set controller_arithmetic in the test file")
                               .c_str());
  return true;
}

// Timing faults asked for on the semihosting command line (image_arguments.hpp).
[[gnu::noinline]] bool refuse_command_line() {
  static char line[160];
  if (!rths::target::command_line(line, sizeof line)) return false;  // none: nothing injected
  const char* problem = nullptr;
  const bool parsed = rths::target::parse_image_arguments(line, injection, problem);
  const bool rtos_only = injection.stress || injection.hold_tick != injection.kNone;
  if (parsed && !rtos_only) return false;
  if (parsed) problem = "stress or hold (the FreeRTOS images' arguments; this image has no tasks)";
  rths::target::TextLine out;
  rths::target::print_line(
      out.text("target: unknown or malformed argument '").text(problem).text("' (long-tick=K:P, stall=K:S, ticks=N)").c_str());
  return true;
}

}  // namespace

extern "C" void systick_handler() {
  const std::uint32_t start = clock.elapsed();
  const std::uint32_t index = counters.tick_started(start, rths::target::kBoardClockHz, tick_rate_hz);
  // The firmware's window starts here: the counters above are the test's instrumentation.
  const std::uint32_t window_start = clock.elapsed();
  board.watchdog.tick_started(start);
  tick_timer.program_next_period(injection.extra_periods_programmed_at(index));
  tick.run_once();
  const std::uint32_t after_tick = clock.elapsed();
  // Not the firmware (mps2_board.hpp): the replay rig holds the new command for one period,
  // its converters are sampled for the next tick, and the tick's record goes to the summary.
  rig.advance();
  board.sample_sensors();
  board.publish_record();
  const std::uint32_t after_rig = clock.elapsed();
  counters.add_durations(after_tick - window_start, after_rig - after_tick);

  if (index == injection.long_tick) {  // test hook: a tick that outlasts its period
    const std::uint32_t until = std::uint32_t(std::uint64_t(tick_timer.period_counts()) * injection.long_tick_percent / 100);
    while (clock.elapsed() - start < until) {
    }
  }
  board.watchdog.tick_finished(clock.elapsed());

  if (tick.tick() >= ticks_to_run) {
    tick_timer.stop();
    run_finished = true;
  }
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

  if (refuse_other_arithmetic()) return 1;
  if (refuse_command_line()) return 1;
  if (refuse("rig", rig.configure(emulated_rig_configuration))) return 1;
  if (refuse("configuration", tick.configure(rig_configuration, structure, coefficients))) return 1;
  if (refuse("ground motion", tick.ground_motion().load(kGroundAcceleration, kGroundAccelerationSamples))) return 1;
  ticks_to_run = injection.ticks < kTestTicks ? injection.ticks : kTestTicks;
  tick_rate_hz = rig_configuration.tick_rate_hz;
  if (ticks_to_run == 0) {
    print_summary();
    return 0;
  }

  board.sample_sensors();  // the first tick's converter readings, at rest

  // The configuration's depth, then a fresh paint for the run's own.
  configuration_stack_bytes = stack_used_bytes();
  paint_stack();
  clock.start();
  {
    std::uint32_t iterations = kCalibrationIterations;
    const std::uint32_t before = clock.elapsed();
    asm volatile("1: subs %0, %0, #1\n\tbne 1b" : "+r"(iterations) : : "cc");
    calibration_counts = clock.elapsed() - before;
  }
  const std::uint32_t centiseconds_at_start = register_at(kFpgaioCentiseconds);
  board.watchdog.configure(kBoardClockHz, tick_rate_hz);
  tick_timer.start(tick_rate_hz);
  // Sleep until the run is over. Interrupts are masked around the check so that the last
  // tick cannot slip in between the test and the WFI (which would then sleep forever); WFI
  // still wakes on the pending interrupt, which is taken when they are unmasked again.
  for (;;) {
    asm volatile("cpsid i" ::: "memory");
    if (run_finished) break;
    asm volatile("wfi" ::: "memory");
    ++wakeups;
    asm volatile("cpsie i" ::: "memory");
  }
  asm volatile("cpsie i" ::: "memory");
  fpgaio_centiseconds = register_at(kFpgaioCentiseconds) - centiseconds_at_start;
  run_stack_bytes = stack_used_bytes();
  print_summary();
  return 0;
}
