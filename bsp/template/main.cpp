// The template port's main: configure the tick for a small rig and structure, load a ground
// motion, run the ticks, and check what came out. A real port does the same three steps
// (configure, load, start the timer whose interrupt calls run_once); this one calls run_once
// in a loop and checks the data path instead of driving hardware. tests/architecture/ runs it
// (template_board_runs_the_tick): exit status 0 when every check holds, 1 otherwise.
#include <cmath>
#include <cstdint>
#include <cstdio>

#include "bsp/template/template_board.hpp"
#include "drivers/adc/adc_frame.hpp"
#include "firmware/coefficients/coefficient_image.hpp"
#include "firmware/core/status.hpp"
#include "firmware/tick/control_tick.hpp"
#include "firmware/tick/rig_configuration.hpp"

namespace {

using rths::board_template::TemplateBoard;

constexpr std::uint32_t kRateHz = 1024;
constexpr std::uint32_t kTicks = 4 * kRateHz;  // 4 s
constexpr double kPi = 3.14159265358979323846;

// The rig: one LVDT whose calibration equals the command's (so the loopback's DAC counts read
// back as the same displacement), an 18-bit DAC, and limits that the run stays inside.
rths::RigConfiguration template_rig() {
  rths::RigConfiguration rig{};
  rig.tick_rate_hz = kRateHz;
  rig.displacement_sensor = {0.2, 0.0};  // in/V: +-2 in over +-10 V
  rig.force_sensor = {220.0, 0.0};       // lb/V
  rig.command_output = {0.2, 0.0};
  rig.dac_bits = rths::kAdcBits;         // the loopback needs the ADC's resolution
  rig.limits.max_command = 1.5;
  rig.limits.max_command_step = 0.05;
  rig.limits.max_displacement = 1.8;
  rig.limits.max_force = 2000.0;
  return rig;
}

// One storey, 2 Hz, 5 % damping, in the thesis's units (in, lb, s).
rths::StructureConfiguration template_structure() {
  rths::StructureConfiguration structure{};
  const double mass = 1.0, omega = 2.0 * kPi * 2.0;
  structure.dofs = 1;
  structure.time_step = 1.0 / kRateHz;
  structure.integrator = rths::Integrator::chen_ricles;
  structure.mass[0][0] = mass;
  structure.stiffness[0][0] = mass * omega * omega;
  structure.damping[0][0] = 2.0 * 0.05 * omega * mass;
  structure.earthquake_mass[0] = mass;
  structure.actuators = 1;
  structure.actuator_dof[0] = 0;
  return structure;
}

// One cycle of a 2 Hz sine at 0.1 g (in/s^2): resonant, so the structure visibly moves.
double ground_motion[kRateHz];

// The board owns the ground-motion record's storage (statically allocated, as on a target).
rths::GroundMotionBuffer ground_motion_buffer;

rths::ControlTick<TemplateBoard>* tick_of(TemplateBoard& board) {
  static rths::ControlTick<TemplateBoard> tick(board, ground_motion_buffer);
  return &tick;
}

}  // namespace

int main() {
  static TemplateBoard board;
  rths::ControlTick<TemplateBoard>& tick = *tick_of(board);
  const rths::Status configured =
      tick.configure(template_rig(), template_structure(), rths::make_inner_loop_only_image(kRateHz));
  if (configured != rths::Status::ok) {
    std::printf("template: configure refused: %s\n", rths::describe(configured));
    return 1;
  }
  for (std::uint32_t i = 0; i < kRateHz / 2; ++i)
    ground_motion[i] = 0.1 * 386.09 * std::sin(2.0 * kPi * 2.0 * double(i) / kRateHz);
  if (tick.ground_motion().load(ground_motion, kRateHz / 2) != rths::Status::ok) {
    std::printf("template: ground motion refused\n");
    return 1;
  }

  int failures = 0;
  const auto check = [&failures](bool holds, const char* what, std::uint32_t at) {
    if (!holds && failures++ < 10) std::printf("template: FAILED at tick %u: %s\n", at, what);
  };
  const double lsb = 0.2 * rths::kAdcFullScaleVolts / double(1 << (rths::kAdcBits - 1));
  double previous_command = 0.0, largest_command = 0.0;
  for (std::uint32_t k = 0; k < kTicks; ++k) {
    tick.run_once();
    const rths::TickRecord& record = board.last_record;
    check(record.tick == k, "the record is this tick's", k);
    check(record.safety_state == rths::SafetyState::running, "the supervisor stays running", k);
    check(std::isfinite(double(record.command)), "the command is finite", k);
    // The loopback: what was written at k-1 is measured at k (one LSB of rounding).
    check(std::fabs(double(record.measured_displacement) - previous_command) <= lsb,
          "the LVDT reads the previous tick's DAC output", k);
    previous_command = double(record.command);
    if (std::fabs(previous_command) > largest_command) largest_command = std::fabs(previous_command);
  }
  check(board.dac_writes == kTicks && board.records == kTicks, "one DAC write and one record per tick", kTicks);
  check(largest_command > 0.01, "the ground motion moved the structure (|x_c| > 0.01 in)", kTicks);
  std::printf("template: %u ticks at %u Hz, largest |x_c| %.4f in, %u DAC writes, %d failed checks\n", kTicks,
              kRateHz, largest_command, board.dac_writes, failures);
  return failures == 0 ? 0 : 1;
}
