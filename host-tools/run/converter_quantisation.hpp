#pragma once
#include "bsp/specimen/emulated_rig.hpp"
#include "firmware/coefficients/coefficient_image.hpp"
#include "host-tools/config/thesis_table1.hpp"
#include "host-tools/control_math/linear_system.hpp"
// What the converters' quantisation alone puts into the RTHS result (issue 14). With the sensor
// noise off the emulation still rounds three signals to whole counts: the command the DAC writes
// (16 bits on the thesis rig: 6.1e-5 in a count), x_m as the displacement ADC reads it (18 bits:
// 1.5e-5 in) and the specimen's force as the force ADC reads it (18 bits: 0.017 lb). At a high w
// under the test matrix's scale cap the reference peak is a few tens of DAC counts (0.00076 in
// at 30 Hz: 12 counts), and these roundings are a visible part of the "noise-free" error.
//
// The prediction models each rounding as white noise, uniform over one count (variance
// step^2 / 12), independent of the signal and of the other two, fed through the tick-exact linear
// loop (analysis/rths_loop_model.hpp, discrete_rths_loop_converter_inputs): the variance of the
// structure's displacement x is step^2 / 12 times the sum of the squared impulse response, the
// controllability Gramian's quadratic form. It adds to the loop's own error in quadrature:
// (noise-free error)^2 ~ (linear loop's error)^2 + (this)^2. What it leaves out: rounding that is
// not white (a signal slower than a count per tick rounds in runs), the controller's own Q31
// rounding, and a nonlinear rig (linearised here at the centred piston).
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

struct QuantisationPrediction {
  // The loop's own error without any rounding (run/rths_error_prediction.hpp) for the same
  // test, and the two in quadrature: what the noise-free emulation should come to.
  double linear_normalised_rms_rths_error = 0;
  double with_linear_normalised_rms_rths_error = 0;
  // RMS of the structure's displacement x that each converter's rounding alone causes.
  double command_rms = 0, displacement_rms = 0, force_rms = 0;
  double total_rms = 0;                   // the three together (independent)
  double normalised_rms_rths_error = 0;   // total_rms over the reference's peak, as the metric is
};

// For a 1-DOF test: the loop of `image` (linear: a stage frozen first, with_frozen_adaptation)
// on the linear plant. Throws std::invalid_argument when that loop is unstable.
QuantisationPrediction predict_quantisation_error(const PartitionedStructure& structure, const StateSpace& plant_continuous,
                                                  const CoefficientImage& image, int io_latency_ticks,
                                                  const ConverterSteps& steps, double reference_peak);

}  // namespace rths::host
