#pragma once
#include "bsp/specimen/emulated_rig.hpp"
#include "firmware/coefficients/coefficient_image.hpp"
#include "host-tools/config/thesis_table1.hpp"
#include "host-tools/control_math/linear_system.hpp"
// What the converters' rounding and the sensors' noise put into the RTHS result (issue 14),
// predicted through the tick-exact linear loop.
//
// Rounding: with the sensor noise off the emulation still rounds three signals to whole counts,
// as the rig's converters do: the command the DAC writes (16 bits on the thesis rig: 6.1e-5 in a
// count), x_m as the displacement ADC reads it (18 bits: 1.5e-5 in) and the specimen's force as
// the force ADC reads it (18 bits: 0.017 lb). At a high w under the test matrix's scale cap the
// reference peak is a few tens of DAC counts (0.00076 in at 30 Hz: 12 counts), and these
// roundings are a visible part of the "noise-free" error.
// Sensor noise: the rig file's LVDT and load-cell noise, white and Gaussian per tick, enters at
// the same two places as the ADCs' rounding.
//
// The model: each source white (rounding: uniform over one count, variance step^2 / 12; noise:
// the rig's RMS squared), independent of the signal and of the others, fed through the loop
// with those sources as its inputs (analysis/rths_loop_model.hpp,
// discrete_rths_loop_converter_inputs). The variance of the structure's displacement x is the
// source's variance times the energy of the impulse response (the controllability Gramian's
// quadratic form). The parts add in quadrature to the loop's own error (the record through the
// same loop, run/rths_error_prediction.hpp). What it leaves out: rounding that is not white (a
// signal slower than a count per tick rounds in runs), the controller's own Q31 rounding, a
// nonlinear rig (linearised here at the centred piston), and an adaptive stage's motion (frozen
// here; the supervisor's gate holds it under noise).
namespace rths::host {

// One count of each converter, in the firmware's engineering units.
struct ConverterSteps {
  double command = 0;       // DAC: command_input units per volt * full scale / 2^(bits - 1)
  double displacement = 0;  // displacement ADC
  double force = 0;         // force ADC
};
ConverterSteps converter_steps(const SensorModel& sensors);

// Variance of output `row` of a stable discrete system whose input `input` is unit-variance
// white noise: c W c^T, W = sum_k A^k b b^T A^T^k (by doubling: W += A_j W A_j^T, A_j <- A_j^2).
// Throws std::invalid_argument for a system that is not stable.
double white_noise_output_variance(const StateSpace& system, int input, int row);

// The same with the white noise passed through 1 - z^-1 first: the DAC's rounding under
// first-order noise shaping (firmware/io/dac_noise_shaping.hpp). The cascade's own state holds
// the last tick's noise; its variance is computed as above.
double differenced_white_noise_output_variance(const StateSpace& system, int input, int row);

struct LoopNoisePrediction {
  // RMS of the structure's displacement x that each source alone causes.
  double command_rounding_rms = 0, displacement_rounding_rms = 0, force_rounding_rms = 0;
  double displacement_noise_rms = 0, force_noise_rms = 0;
  // Normalised as the RTHS error is (over the reference's peak).
  double rounding_normalised_rms_rths_error = 0;      // the three converters together
  double sensor_noise_normalised_rms_rths_error = 0;  // the two sensors' noise together
  double linear_normalised_rms_rths_error = 0;        // the loop's own error for the test's record
  double without_noise_normalised_rms_rths_error = 0;  // loop and rounding in quadrature
  double with_noise_normalised_rms_rths_error = 0;     // loop, rounding and noise in quadrature
};

// For a 1-DOF test: the loop of `image` (linear: a stage frozen first, with_frozen_adaptation)
// on the linear plant, driven by the test's record (ticks of it) and by the sources above; the
// parts normalised by `reference_peak`, the reference's peak over those ticks (the run's
// RthsMetrics::reference_peak). Throws std::invalid_argument when that loop is unstable or the
// peak is not positive. `dac_noise_shaping`: the firmware shapes the DAC's rounding
// (RigConfiguration::dac_noise_shaping), so the DAC's part is differenced white rounding.
LoopNoisePrediction predict_loop_noise(const PartitionedStructure& structure, const StateSpace& plant_continuous,
                                       const CoefficientImage& image, int io_latency_ticks, const SensorModel& sensors,
                                       const std::vector<double>& ground_acceleration, std::size_t ticks,
                                       double reference_peak, bool dac_noise_shaping = false);

}  // namespace rths::host
