#pragma once
#include <cstdint>

#include "bsp/specimen/csi_actuator.hpp"
#include "bsp/specimen/seeded_noise.hpp"
#include "bsp/specimen/servo_hydraulic_actuator.hpp"
#include "bsp/specimen/specimen_properties.hpp"
#include "bsp/specimen/transfer_function_actuator.hpp"
#include "drivers/adc/adc_frame.hpp"
#include "drivers/interlock/sc6000_interlock.hpp"
#include "firmware/core/status.hpp"
#include "firmware/io/channel_calibration.hpp"
// The simulated test rig behind the emulated converters: DAC -> servo-actuator with its inner
// loop -> specimen -> LVDT and load cell -> ADC, plus the interlock lines a test drives.
//
// Timing, per tick: the board samples the ADC (read_adc) at the tick's start, the tick computes
// and writes the DAC; advance() then holds that command for one period (after the configured
// I/O latency in whole ticks) and integrates the plant exactly to the next tick.
namespace rths {

struct SensorModel {
  ChannelCalibration displacement_sensor;  // true LVDT calibration (units per volt)
  ChannelCalibration force_sensor;         // true load-cell calibration
  ChannelCalibration command_input;        // how the servo controller reads the DAC's volts
  int dac_bits;
  double displacement_noise_rms;  // LVDT noise, displacement units
  double force_noise_rms;         // load-cell noise, force units
  std::uint64_t noise_seed;
  int io_latency_ticks;           // extra whole ticks between the DAC write and the valve
};

inline constexpr int kMaxIoLatencyTicks = 8;

// Which form of the servo-actuator the rig simulates (the rig file's "actuator"."model").
enum class ActuatorModel : unsigned char {
  transfer_function,  // the identified G(s): `actuator` below
  servo_hydraulic,    // the physical model: `servo_hydraulic` below, carrying `specimen`
  csi,                // the linear model with control-structure interaction: `csi` below, carrying `specimen`
};

struct EmulatedRigConfiguration {
  TransferFunction actuator;  // command -> displacement, inner loop included
  SpecimenProperties specimen;
  SensorModel sensors;
  double period;  // s
  ActuatorModel actuator_model;                // zero-initialised: transfer_function
  ServoHydraulicParameters servo_hydraulic;   // used when actuator_model is servo_hydraulic
  CsiActuatorParameters csi;                   // used when actuator_model is csi
};

class EmulatedRig {
 public:
  Status configure(const EmulatedRigConfiguration& configuration);
  void reset();

  AdcFrame read_adc();
  void write_dac(std::int32_t counts) { dac_counts_ = counts; }
  void advance();

  // The specimen's true state (not what the sensors say).
  double displacement() const;
  double force() const;
  double command() const { return last_command_; }
  // False once the simulated plant's state is no longer finite (a model driven out of its
  // range, e.g. a rig file in the wrong units): the sensors then read as broken (an end code,
  // which the supervisor sees), and the run must say the plant diverged.
  bool state_finite() const;

  InterlockInputs interlock_inputs{};      // driven by tests
  InterlockOutputs interlock_outputs{};    // written by the tick

 private:
  EmulatedRigConfiguration configuration_{};
  TransferFunctionActuator actuator_;
  ServoHydraulicActuator servo_hydraulic_;
  CsiActuator csi_;
  SeededNoise noise_;
  std::int32_t dac_counts_ = 0;
  double latency_line_[kMaxIoLatencyTicks + 1]{};
  int latency_head_ = 0;
  double last_command_ = 0;
};

}  // namespace rths
