#pragma once
#include <cstdint>

#include "firmware/calibration/bumpless_transfer.hpp"
#include "firmware/calibration/calibration_pages.hpp"
#include "firmware/coefficients/coefficient_image.hpp"
#include "firmware/io/adc_scaling.hpp"
#include "firmware/io/dac_noise_shaping.hpp"
#include "firmware/io/dac_scaling.hpp"
#include "firmware/safety/anti_windup.hpp"
#include "firmware/safety/safety_supervisor.hpp"
#include "firmware/signal/adaptive_tracking.hpp"
#include "firmware/signal/tracking_arithmetic.hpp"
#include "firmware/substructure/ground_motion_buffer.hpp"
#include "firmware/substructure/numerical_substructure.hpp"
#include "firmware/tick/board_contract.hpp"
#include "firmware/tick/rig_configuration.hpp"
#include "firmware/tick/tick_record.hpp"
// The control tick, in the order of the thesis's Figure 1:
//   1. read the ADC (measured displacement x_m and force f_m of the specimen),
//   2. filter x_m with the feedback filter F,
//   3. step the numerical substructure with f_m and the ground acceleration -> x_d(k+1),
//   4. correct the reference for the plant present (adaptive amplitude and lead, when the set
//      asks for it) and run the tracking controller -> actuator command x_c,
//   5. check interlocks and limits (the safety supervisor may replace the command),
//   6. write the DAC and the interlock outputs.
//
// `Board` is bound at compile time (no virtual calls on the tick) and must meet the board
// contract (firmware/tick/board_contract.hpp, checked below): read_adc, read_interlock_inputs,
// write_dac, write_interlock_outputs, record.
// `Arithmetic` is the filter's and controller's (firmware/signal/tracking_arithmetic.hpp): the
// build's on the target; the host emulation also runs the Q31 one.
namespace rths {

template <class Board, class Arithmetic = BuildArithmetic>
class ControlTick {
  static_assert(BoardContract<Board>::value, "board contract: see firmware/tick/board_contract.hpp");

 public:
  // The ground-motion record is the board's storage (512 KiB at the default size: static on a
  // target, where the board's linker map puts it), not the tick's: the tick keeps a reference,
  // so that a tick is small enough to live anywhere and a board sizes the record to its RAM.
  ControlTick(Board& board, GroundMotionBuffer& ground_motion) : board_(board), ground_motion_(ground_motion) {}

  // Configuration happens before the timer starts (or between tests); each part validates
  // its input first and nothing is taken when any part refuses. The tick rate is the rig's:
  // the coefficient image must be designed for it and the structure integrated at its period.
  Status configure(const RigConfiguration& rig, const StructureConfiguration& structure,
                   const CoefficientImage& coefficients) {
    if (rig.tick_rate_hz < kMinTickRateHz || rig.tick_rate_hz > kMaxTickRateHz) return Status::bad_tick_rate;
    // One tick period, to the last bits of its decimal spelling (a file's 1/4096 = 0.000244140625).
    const double period = 1.0 / double(rig.tick_rate_hz);
    const double step_error = structure.time_step - period;
    if (!(step_error <= 1e-9 * period && step_error >= -1e-9 * period)) return Status::bad_time_step;
    // A second actuator would get no force and no DAC output from this tick.
    if (structure.actuators != kTickChannels) return Status::bad_actuator_count;
    const Status image_status = check_coefficient_image(coefficients, rig.tick_rate_hz, image_check_scratch_);
    if (image_status != Status::ok) return image_status;
    if (!arithmetic_can_run(coefficients)) return Status::bad_fixed_point_scaling;
    if (SafetySupervisor::check(rig.limits) != Status::ok) return Status::bad_limit;
    if (rig.dac_bits != 16 && rig.dac_bits != 18) return Status::bad_dac_bits;
    if (!calibration_usable(rig.displacement_sensor) || !calibration_usable(rig.force_sensor) ||
        !calibration_usable(rig.command_output))
      return Status::bad_calibration;
    NumericalSubstructure candidate;
    const Status structure_status = candidate.configure(structure);
    if (structure_status != Status::ok) return structure_status;

    substructure_ = candidate;
    displacement_scaling_.configure(rig.displacement_sensor);
    force_scaling_.configure(rig.force_sensor);
    command_scaling_.configure(rig.command_output, rig.dac_bits);
    command_shaping_.configure(rig.dac_noise_shaping, command_scaling_.to_counts(real(-rig.limits.max_command)),
                               command_scaling_.to_counts(real(rig.limits.max_command)));
    filter_.configure(coefficients);
    controller_.configure(coefficients);
    safety_limits_max_displacement_ = rig.limits.max_displacement;
    // Computed once here, not at every activation: a set activates between two ticks.
    mode_weighting_ = mode_weighting(structure.reference_mode_frequency_hz, structure.time_step);
    mode_band_ = mode_weighting(structure.reference_mode_frequency_hz, structure.time_step, kModeBandDamping);
    configure_adaptation(coefficients);
    desired_feedthrough_ = real(coefficients.d[0]);
    displacement_feedback_ = feeds_back_displacement(coefficients);
    safety_.configure(rig.limits, rig.tick_rate_hz);
    command_altered_ = false;
    tick_ = 0;
    return Status::ok;
  }

  GroundMotionBuffer& ground_motion() { return ground_motion_; }

  // One tick. Called from the timer interrupt on the target, from the lockstep loop on the host.
  void run_once() {
    if (calibration_ != nullptr) apply_pending_coefficients();
    const AdcFrame adc = board_.read_adc();
    const InterlockInputs interlocks = board_.read_interlock_inputs();
    const real measured_displacement = displacement_scaling_.to_units(adc.displacement_counts);
    const real measured_force = force_scaling_.to_units(adc.force_counts);

    const real filtered_displacement = filter_.step(measured_displacement);

    real forces[kMaxActuators] = {measured_force};
    real desired[kMaxActuators];
    const real ground_acceleration = ground_motion_.at(tick_);
    // Newmark's implicit step needs xg''(k+1) (the record is known ahead); Chen-Ricles ignores it.
    substructure_.step(forces, ground_acceleration, ground_motion_.at(tick_ + 1), desired);
    const real desired_displacement = desired[0];

    // The adaptive stage learns only from ticks whose command reached the DAC unaltered.
    const bool may_adapt = !command_altered_ && safety_.state() == SafetyState::running;
    const real reference = adaptation_.reference(desired_displacement, measured_displacement, may_adapt);
    const real requested_command = controller_.output(reference, filtered_displacement);
    bool saturated = false;
    const SafetyInputs safety_inputs{interlocks,           adc,
                                     measured_displacement, measured_force,
                                     desired_displacement,  requested_command};
    const real command = safety_.supervise(safety_inputs, saturated);
    // A feedback controller's state does not follow the rate limiter's clip (safety_supervisor.hpp,
    // anti_windup_command()); a feed-forward one's follows every command written, as before.
    const real anti_windup_command = displacement_feedback_ ? safety_.anti_windup_command() : command;
    commit_controller(reference, filtered_displacement, requested_command, anti_windup_command,
                      safety_.state() != SafetyState::running || anti_windup_command != requested_command);
    command_altered_ = saturated || command != requested_command;

    // The DAC's rounding error is carried on only while the loop's own command is written.
    const bool loop_command = safety_.state() == SafetyState::running && !command_altered_;
    const std::int32_t dac_counts = command_shaping_.to_counts(command_scaling_, command, loop_command);
    board_.write_interlock_outputs(safety_.outputs());
    board_.write_dac(dac_counts);

    TickRecord record;
    record.tick = tick_;
    record.ground_acceleration = ground_acceleration;
    record.desired_displacement = desired_displacement;
    record.measured_displacement = measured_displacement;
    record.filtered_displacement = filtered_displacement;
    record.measured_force = measured_force;
    record.command = command;
    record.dac_counts = dac_counts;
    record.safety_state = safety_.state();
    board_.record(record);
    // The raw x_d: a newly activated set's adaptive stage restarts at (1, 0), so that is its input.
    last_inputs_ = {command, desired_displacement, filtered_displacement, measured_displacement};
    ++tick_;
  }

  // Coefficient sets activated over CAN (firmware/calibration/calibration_pages.hpp) are taken
  // at the start of the next tick; nullptr detaches.
  void attach_calibration(CalibrationPages* pages) { calibration_ = pages; }

  // Operator / host safety commands (arm, start, hold, reset); they act at the next tick.
  void request_safety(SafetyCommand command) { safety_.request(command); }

  std::uint32_t tick() const { return tick_; }
  const NumericalSubstructure& substructure() const { return substructure_; }
  const SafetySupervisor& safety() const { return safety_; }
  const AdaptiveTracking& adaptation() const { return adaptation_; }

 private:
  // The adaptive stage for a set, at configuration and at every activation: the structure's mode
  // band-passes computed once in configure(), the rig's displacement limit for its excitation
  // floor, and one DAC count in displacement units for the split stage's gate.
  void configure_adaptation(const CoefficientImage& image) {
    adaptation_.configure(image, real(safety_limits_max_displacement_), mode_weighting_, mode_band_,
                          command_scaling_.to_units(1) - command_scaling_.to_units(0));
  }

  // A set published by the calibration pages replaces the filter and controller coefficients
  // at a tick boundary. A bumpless set (kFlagBumpless, the only kind accepted while a test
  // runs) starts from the filter's steady state at the last measurement and the controller
  // state that reproduces the last command (firmware/calibration/bumpless_transfer.hpp).
  void apply_pending_coefficients() {
    const CoefficientImage* image = calibration_->take_pending();
    if (image == nullptr) return;
    // The pages checked the set for the build's arithmetic; a host tick in Q31 also needs
    // the scaling (a set without it keeps the running one).
    if (!arithmetic_can_run(*image)) return;
    filter_.configure(*image);
    controller_.configure(*image);
    configure_adaptation(*image);
    desired_feedthrough_ = real(image->d[0]);
    displacement_feedback_ = feeds_back_displacement(*image);
    if (image->flags & kFlagBumpless) {
      filter_.preset_steady_state(last_inputs_.measured_displacement);
      real state[kMaxControllerOrder];
      bumpless_controller_state(*image, last_inputs_.command, last_inputs_.desired_displacement,
                                last_inputs_.filtered_displacement, state);
      controller_.preset_state(state);
    }
  }

  static bool arithmetic_can_run(const CoefficientImage& image) {
    return Arithmetic::kind != ControllerArithmetic::q31 || (image.flags & kFlagFixedPointScaled) != 0;
  }

  // Anti-windup and bumpless transfer: firmware/safety/anti_windup.hpp.
  void commit_controller(real desired, real filtered, real requested, real written, bool altered) {
    commit_with_anti_windup(controller_, desired_feedthrough_, desired, filtered, requested, written, altered);
  }

  Board& board_;
  AdcChannelScaling displacement_scaling_;
  AdcChannelScaling force_scaling_;
  DacChannelScaling command_scaling_;
  DacNoiseShaping command_shaping_;
  typename Arithmetic::FeedbackFilter filter_;
  NumericalSubstructure substructure_;
  typename Arithmetic::TrackingController controller_;
  SafetySupervisor safety_;
  AdaptiveTracking adaptation_;
  bool command_altered_ = false;  // the last tick's command was limited, held or replaced
  double safety_limits_max_displacement_ = 0;  // the rig's, for the adaptive stage's floor
  ModeWeighting mode_weighting_;  // the adaptive stage's band-pass at the structure's first mode
  ModeWeighting mode_band_;       // the split stage's wider one there (kFlagAdaptiveModeBand)
  real desired_feedthrough_ = 0;  // d[0] of the controller: x_c per unit x_d this tick
  bool displacement_feedback_ = false;  // the controller's command depends on x_m (anti_windup.hpp)
  GroundMotionBuffer& ground_motion_;
  std::uint32_t tick_ = 0;
  CalibrationPages* calibration_ = nullptr;
  // The configuration check's working storage: the tick's own (fixed storage on the target,
  // one per run on the host, where sweeps configure ticks on several threads at once).
  ImageCheckScratch image_check_scratch_;
  struct LastInputs {
    real command, desired_displacement, filtered_displacement, measured_displacement;
  };
  LastInputs last_inputs_{0, 0, 0, 0};  // of the last tick, for a bumpless switch
};

}  // namespace rths
