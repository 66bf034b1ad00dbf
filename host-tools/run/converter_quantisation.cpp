#include "host-tools/run/converter_quantisation.hpp"

#include <cmath>
#include <stdexcept>

#include "drivers/adc/adc_frame.hpp"
#include "drivers/dac/dac_converter.hpp"
#include "host-tools/analysis/rths_loop_model.hpp"

namespace rths::host {

ConverterSteps converter_steps(const SensorModel& sensors) {
  ConverterSteps s;
  s.command = sensors.command_input.units_per_volt * kDacFullScaleVolts / double(1 << (sensors.dac_bits - 1));
  const double adc_volts_per_count = kAdcFullScaleVolts / double(1 << (kAdcBits - 1));
  s.displacement = sensors.displacement_sensor.units_per_volt * adc_volts_per_count;
  s.force = sensors.force_sensor.units_per_volt * adc_volts_per_count;
  return s;
}

double white_noise_output_variance(const StateSpace& system, int input, int row) {
  if (!(spectral_radius(system.a) < 1)) throw std::invalid_argument("white_noise_output_variance: the system is not stable");
  Eigen::MatrixXd power = system.a;
  Eigen::MatrixXd gramian = system.b.col(input) * system.b.col(input).transpose();
  // After j doublings the sum holds the first 2^j terms; 60 cover any loop with a spectral
  // radius up to 1 - 1e-15 (the loop at 1 Hz decays by 3e-4 a tick).
  for (int j = 0; j < 60; ++j) {
    const Eigen::MatrixXd added = power * gramian * power.transpose();
    gramian += added;
    if (added.norm() <= 1e-16 * gramian.norm()) break;
    power = power * power;
  }
  const double d = system.d(row, input);
  return (system.c.row(row) * gramian * system.c.row(row).transpose())(0, 0) + d * d;
}

QuantisationPrediction predict_quantisation_error(const PartitionedStructure& structure, const StateSpace& plant,
                                                  const CoefficientImage& image, int latency, const ConverterSteps& steps,
                                                  double reference_peak) {
  const StateSpace loop = discrete_rths_loop_converter_inputs(structure, plant, image, 1.0 / image.sample_rate_hz, latency);
  if (!(spectral_radius(loop.a) < 1)) throw std::invalid_argument("the linear RTHS loop is unstable");
  const auto rms = [&](int input, double step) { return step * std::sqrt(white_noise_output_variance(loop, input, 0) / 12.0); };
  QuantisationPrediction p;
  p.command_rms = rms(0, steps.command);
  p.displacement_rms = rms(1, steps.displacement);
  p.force_rms = rms(2, steps.force);
  p.total_rms = std::sqrt(p.command_rms * p.command_rms + p.displacement_rms * p.displacement_rms + p.force_rms * p.force_rms);
  p.normalised_rms_rths_error = reference_peak > 0 ? p.total_rms / reference_peak : 0.0;
  return p;
}

}  // namespace rths::host
