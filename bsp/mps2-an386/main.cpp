// The QEMU image: one RTHS test replayed against the simulated rig, driven by the tick timer.
//
// main() configures the tick from the test compiled into the image, starts the timer and then
// only sleeps (WFI); every tick runs in the SysTick interrupt: the control tick first, then the
// replay rig advances one period with the command just written, exactly as the host's lockstep
// loop does (bsp/host-emu/lockstep_emulation.cpp). After the test's ticks the interrupt stops
// the timer, and main prints the same summary as `rths run` plus the target's own counters.
#include <cmath>
#include <cstdint>
#include <cstring>

#include "bsp/mps2-an386/mps2_board.hpp"
#include "bsp/mps2-an386/semihosting.hpp"
#include "bsp/mps2-an386/stack_paint.hpp"
#include "bsp/mps2-an386/target_test_data.hpp"
#include "bsp/mps2-an386/text_line.hpp"
#include "bsp/mps2-an386/tick_timer.hpp"
#include "firmware/tick/control_tick.hpp"

namespace {

using rths::target::Mps2Board;

rths::EmulatedRig rig;
Mps2Board board(rig);
rths::ControlTick<Mps2Board> tick(board);  // holds the 512 KiB ground-motion buffer: in .bss
rths::target::TickTimer tick_timer;
rths::target::FreeRunningClock clock;

// Evidence that the timer drives the run, and what each tick costs. Virtual time in 25 MHz
// counts of the free-running clock; under `-icount shift=0` one count is 40 instructions.
struct RunCounters {
  std::uint32_t isr_entries = 0;
  std::uint32_t wakeups = 0;
  std::uint32_t first_stamp = 0;
  std::uint32_t last_stamp = 0;
  // Start of tick k against the ideal grid k * 25e6 / rate counts (from tick 0), in 1/1024 count.
  std::int64_t earliest_start = 0;
  std::int64_t latest_start = 0;
  std::uint32_t tick_counts_min = 0xFFFFFFFFu, tick_counts_max = 0;
  std::uint64_t tick_counts_sum = 0;
  std::uint32_t rig_counts_min = 0xFFFFFFFFu, rig_counts_max = 0;
  std::uint64_t rig_counts_sum = 0;
};

RunCounters counters;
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

void print(rths::target::TextLine& line) { rths::target::console_write(line.text("\n").c_str()); }

template <class T>
void copy_configuration(T& destination, const unsigned char (&bytes)[sizeof(T)]) {
  std::memcpy(&destination, bytes, sizeof(T));
}

void print_summary() {
  using rths::target::TextLine;
  for (int i = 0; i < rths::target::kSummaryHeaderLineCount; ++i) {
    TextLine line;
    print(line.text(rths::target::kSummaryHeaderLines[i]));
  }
  const rths::RunSummary& s = board.summary;
  // The same fields and formats as host-tools/export_target/target_summary_lines.cpp (the
  // target tests diff the two).
  { TextLine l; print(l.text("ticks: ").unsigned_decimal(s.ticks).text(" (").fixed(s.ticks / double(tick_rate_hz), 3).text(" s at ").unsigned_decimal(tick_rate_hz).text(" Hz)")); }
  { TextLine l; print(l.text("peak desired displacement: ").fixed(s.peak_desired_displacement, 6)); }
  { TextLine l; print(l.text("peak measured displacement: ").fixed(s.peak_measured_displacement, 6)); }
  { TextLine l; print(l.text("peak measured force: ").fixed(s.peak_measured_force, 3)); }
  { TextLine l; print(l.text("peak command: ").fixed(s.peak_command, 6)); }
  const double rms = s.ticks > 1 ? std::sqrt(s.tracking_error_sum_squares / (s.ticks - 1)) : 0.0;
  { TextLine l; print(l.text("rms tracking error: ").general(rms, 6)); }
  { TextLine l; print(l.text("peak tracking error: ").general(s.peak_tracking_error, 6)); }
  { TextLine l; print(l.text("safety: ").text(s.final_safety_state == rths::SafetyState::running ? "running" : "tripped")); }
  { TextLine l; print(l.text("history checksum: ").hex(s.checksum, 16)); }

  // The target's own lines, "target: name=value", for tests/target/.
  const RunCounters& c = counters;
  const std::uint32_t n = c.isr_entries ? c.isr_entries : 1;
  { TextLine l; print(l.text("target: isr_entries=").unsigned_decimal(c.isr_entries)); }
  { TextLine l; print(l.text("target: wfi_wakeups=").unsigned_decimal(c.wakeups)); }
  { TextLine l; print(l.text("target: clock_hz=").unsigned_decimal(rths::target::kBoardClockHz)); }
  { TextLine l; print(l.text("target: first_to_last_tick_counts=").unsigned_decimal(c.last_stamp - c.first_stamp)); }
  { TextLine l; print(l.text("target: tick_start_error_min_counts_x1024=").signed_decimal(c.earliest_start)); }
  { TextLine l; print(l.text("target: tick_start_error_max_counts_x1024=").signed_decimal(c.latest_start)); }
  { TextLine l; print(l.text("target: fpgaio_centiseconds=").unsigned_decimal(fpgaio_centiseconds)); }
  { TextLine l; print(l.text("target: calibration_instructions=").unsigned_decimal(2 * kCalibrationIterations)); }
  { TextLine l; print(l.text("target: calibration_counts=").unsigned_decimal(calibration_counts)); }
  { TextLine l; print(l.text("target: stack_size_bytes=").unsigned_decimal(rths::target::stack_size_bytes())); }
  { TextLine l; print(l.text("target: stack_used_configuration_bytes=").unsigned_decimal(configuration_stack_bytes)); }
  { TextLine l; print(l.text("target: stack_used_run_bytes=").unsigned_decimal(run_stack_bytes)); }
  { TextLine l; print(l.text("target: tick_counts_min=").unsigned_decimal(c.tick_counts_min)); }
  { TextLine l; print(l.text("target: tick_counts_max=").unsigned_decimal(c.tick_counts_max)); }
  { TextLine l; print(l.text("target: tick_counts_mean=").fixed(double(c.tick_counts_sum) / n, 2)); }
  { TextLine l; print(l.text("target: rig_counts_min=").unsigned_decimal(c.rig_counts_min)); }
  { TextLine l; print(l.text("target: rig_counts_max=").unsigned_decimal(c.rig_counts_max)); }
  { TextLine l; print(l.text("target: rig_counts_mean=").fixed(double(c.rig_counts_sum) / n, 2)); }
}

bool refuse(const char* what, rths::Status status) {
  if (status == rths::Status::ok) return false;
  rths::target::TextLine line;
  print(line.text("target: the firmware refused the ").text(what).text(": ").text(rths::describe(status)));
  return true;
}

// A test exported for another arithmetic than this image's is not run: its host comparison
// would be of a different computation. Not inlined, so that main's frame (which the run's
// stack depth includes) does not hold the message's line buffer.
[[gnu::noinline]] bool refuse_other_arithmetic() {
  if (rths::target::kControllerArithmetic == rths::BuildArithmetic::kind) return false;
  rths::target::TextLine line;
  print(line.text("target: the test was exported for ")
            .text(rths::arithmetic_name(rths::target::kControllerArithmetic))
            .text(" controller arithmetic, this image computes in ")
            .text(rths::arithmetic_name(rths::BuildArithmetic::kind))
            .text(": set controller_arithmetic in the test file"));
  return true;
}

}  // namespace

extern "C" void systick_handler() {
  const std::uint32_t start = clock.elapsed();
  RunCounters& c = counters;
  const std::uint32_t index = c.isr_entries++;
  if (index == 0) c.first_stamp = start;
  c.last_stamp = start;
  // In 1/rate of a count, then 1/1024 of a count (exact at 1024 Hz; the bound, one count, is
  // the same at every rate).
  const std::int64_t error = (std::int64_t(start - c.first_stamp) * tick_rate_hz -
                              std::int64_t(index) * rths::target::kBoardClockHz) * 1024 / std::int64_t(tick_rate_hz);
  if (error < c.earliest_start) c.earliest_start = error;
  if (error > c.latest_start) c.latest_start = error;

  tick_timer.program_next_period();
  tick.run_once();
  const std::uint32_t after_tick = clock.elapsed();
  // Not the firmware (mps2_board.hpp): the replay rig holds the new command for one period,
  // its converters are sampled for the next tick, and the tick's record goes to the summary.
  rig.advance();
  board.sample_sensors();
  board.publish_record();
  const std::uint32_t after_rig = clock.elapsed();

  const std::uint32_t tick_counts = after_tick - start;
  const std::uint32_t rig_counts = after_rig - after_tick;
  if (tick_counts < c.tick_counts_min) c.tick_counts_min = tick_counts;
  if (tick_counts > c.tick_counts_max) c.tick_counts_max = tick_counts;
  c.tick_counts_sum += tick_counts;
  if (rig_counts < c.rig_counts_min) c.rig_counts_min = rig_counts;
  if (rig_counts > c.rig_counts_max) c.rig_counts_max = rig_counts;
  c.rig_counts_sum += rig_counts;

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
  if (refuse("rig", rig.configure(emulated_rig_configuration))) return 1;
  if (refuse("configuration", tick.configure(rig_configuration, structure, coefficients))) return 1;
  if (refuse("ground motion", tick.ground_motion().load(kGroundAcceleration, kGroundAccelerationSamples))) return 1;
  ticks_to_run = kTestTicks;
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
  tick_timer.start(tick_rate_hz);
  // Sleep until the run is over. Interrupts are masked around the check so that the last
  // tick cannot slip in between the test and the WFI (which would then sleep forever); WFI
  // still wakes on the pending interrupt, which is taken when they are unmasked again.
  for (;;) {
    asm volatile("cpsid i" ::: "memory");
    if (run_finished) break;
    asm volatile("wfi" ::: "memory");
    ++counters.wakeups;
    asm volatile("cpsie i" ::: "memory");
  }
  asm volatile("cpsie i" ::: "memory");
  fpgaio_centiseconds = register_at(kFpgaioCentiseconds) - centiseconds_at_start;
  run_stack_bytes = stack_used_bytes();
  print_summary();
  return 0;
}
