#pragma once
#include <vector>

#include "firmware/coefficients/coefficient_image.hpp"
#include "host-tools/config/thesis_table1.hpp"
#include "host-tools/control_math/linear_system.hpp"
// The normalised RMS RTHS error predicted without the emulation (issue 14): the tick-exact
// linear loop (rths_loop_model.hpp, which holds the tracking transfer function T P of the
// image with the plant's ZOH model) driven by the test's own ground-acceleration record, against
// the independent reference solution (run/reference_solution.hpp), with the emulation's metric
// (RMS of x - x_ref over the reference's peak, run/rths_metrics.hpp). The same record, the
// same ticks: the prediction and the emulation differ only by what the linear model leaves
// out (converter quantisation, sensor noise, the supervisor's rate limit, a nonlinear rig).
//
// The floor of the tick, for the same test: a perfect actuator that reaches x_d(k+1) exactly
// one tick later, so that the specimen moves exactly with the numerical model. The tick's
// Chen-Ricles step then sees the specimen's force Ke d + Ce v + Me a at the integrator's own
// displacement, velocity and acceleration: (Mn + Me) a(k) = -M ag(k) - C v(k) - K d(k), with the
// firmware's integration parameter alpha (from Mn, Cn + Ce, Kn + Ke). What is left is the
// integrator's own error: no tracking controller can do better in this tick.
namespace rths::host {

struct RthsErrorPrediction {
  bool stable = true;             // spectral radius of the loop below one
  double spectral_radius = 0;
  double normalised_rms_rths_error = 0;  // RMS(x - x_ref) / max|x_ref|
};

// x(k) of a discrete system's output `row` for input u(k), from rest (x(0) = C state(0) = 0).
std::vector<double> simulate_output(const StateSpace& discrete, const std::vector<double>& input, int row, std::size_t ticks);

// RMS(x - x_ref) / max|x_ref| over the first `ticks` samples.
double normalised_rms_error(const std::vector<double>& x, const std::vector<double>& reference, std::size_t ticks);

RthsErrorPrediction predict_rths_error(const PartitionedStructure& structure, const StateSpace& plant_continuous,
                                       const CoefficientImage& image, int io_latency_ticks,
                                       const std::vector<double>& ground_acceleration, std::size_t ticks);

// The one-tick floor's structural displacement x(k) and its normalised RMS error.
std::vector<double> one_tick_floor_displacement(const PartitionedStructure& structure,
                                                const std::vector<double>& ground_acceleration, double period,
                                                std::size_t ticks);
double one_tick_floor_error(const PartitionedStructure& structure, const std::vector<double>& ground_acceleration,
                            double period, std::size_t ticks);

}  // namespace rths::host
