#include "host-tools/run/loop_noise_prediction.hpp"

#include <cmath>
#include <stdexcept>

#include "drivers/adc/adc_frame.hpp"
#include "drivers/dac/dac_converter.hpp"
#include "host-tools/analysis/rths_loop_model.hpp"
#include "host-tools/run/rths_error_prediction.hpp"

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

double differenced_white_noise_output_variance(const StateSpace& system, int input, int row) {
  // x(k+1) = A x + b (e(k) - s(k)), s(k+1) = e(k), y = c x + d (e(k) - s(k)).
  const Eigen::Index n = system.a.rows();
  StateSpace cascade;
  cascade.a = Eigen::MatrixXd::Zero(n + 1, n + 1);
  cascade.a.topLeftCorner(n, n) = system.a;
  cascade.a.topRightCorner(n, 1) = -system.b.col(input);
  cascade.b = Eigen::MatrixXd::Zero(n + 1, 1);
  cascade.b.topRows(n) = system.b.col(input);
  cascade.b(n, 0) = 1;
  cascade.c = Eigen::MatrixXd::Zero(1, n + 1);
  cascade.c.leftCols(n) = system.c.row(row);
  cascade.c(0, n) = -system.d(row, input);
  cascade.d = Eigen::MatrixXd::Constant(1, 1, system.d(row, input));
  return white_noise_output_variance(cascade, 0, 0);
}

LoopNoisePrediction predict_loop_noise(const PartitionedStructure& structure, const StateSpace& plant,
                                       const CoefficientImage& image, int latency, const SensorModel& sensors,
                                       const std::vector<double>& ground, std::size_t ticks, double peak,
                                       bool dac_noise_shaping) {
  if (!(peak > 0)) throw std::invalid_argument("the reference never moves");
  const double period = 1.0 / image.sample_rate_hz;
  const StateSpace loop = discrete_rths_loop_converter_inputs(structure, plant, image, period, latency);
  if (!(spectral_radius(loop.a) < 1)) throw std::invalid_argument("the linear RTHS loop is unstable");
  // Energy of the impulse response from each source to x: inputs 0 command, 1 x_m, 2 force.
  const double to_command = dac_noise_shaping ? differenced_white_noise_output_variance(loop, 0, 0)
                                             : white_noise_output_variance(loop, 0, 0),
               to_displacement = white_noise_output_variance(loop, 1, 0),
               to_force = white_noise_output_variance(loop, 2, 0);
  const ConverterSteps steps = converter_steps(sensors);
  LoopNoisePrediction p;
  p.command_rounding_rms = steps.command * std::sqrt(to_command / 12);
  p.displacement_rounding_rms = steps.displacement * std::sqrt(to_displacement / 12);
  p.force_rounding_rms = steps.force * std::sqrt(to_force / 12);
  p.displacement_noise_rms = sensors.displacement_noise_rms * std::sqrt(to_displacement);
  p.force_noise_rms = sensors.force_noise_rms * std::sqrt(to_force);

  const auto normalised = [&](std::initializer_list<double> parts) {
    double sum = 0;
    for (double v : parts) sum += v * v;
    return std::sqrt(sum) / peak;
  };
  p.rounding_normalised_rms_rths_error = normalised({p.command_rounding_rms, p.displacement_rounding_rms, p.force_rounding_rms});
  p.sensor_noise_normalised_rms_rths_error = normalised({p.displacement_noise_rms, p.force_noise_rms});
  p.linear_normalised_rms_rths_error = predict_rths_error(structure, plant, image, latency, ground, ticks).normalised_rms_rths_error;
  p.without_noise_normalised_rms_rths_error = std::hypot(p.linear_normalised_rms_rths_error, p.rounding_normalised_rms_rths_error);
  p.with_noise_normalised_rms_rths_error =
      std::hypot(p.without_noise_normalised_rms_rths_error, p.sensor_noise_normalised_rms_rths_error);
  return p;
}

}  // namespace rths::host
