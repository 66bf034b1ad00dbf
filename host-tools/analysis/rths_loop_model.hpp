#pragma once
#include <string>

#include "firmware/coefficients/coefficient_image.hpp"
#include "host-tools/config/mdof_partition.hpp"
#include "host-tools/config/thesis_table1.hpp"
#include "host-tools/control_math/linear_system.hpp"
// The whole RTHS loop as one linear system, ground acceleration in, displacements out, in the
// two forms the analysis compares.
//
// Discrete (what the firmware and the lockstep emulation do, tick by tick, at period T):
//   x_m(k) = Cp xp(k), f_m(k) = Me x_m'' + Ce x_m' + Ke x_m (the specimen's force, read from the
//   plant state: Cp Ap^2, Cp Ap, Cp, exact for relative degree >= 3 as in the emulated rig);
//   y_f(k) = F(z) x_m (the image's biquads, DF-II transposed);
//   Chen-Ricles: a(k) = (-M ag(k) - Cn v(k) - Kn d(k) - f_m(k)) / Mn,
//                d(k+1) = d + T v + T^2 alpha a,  v(k+1) = v + T alpha a,
//                alpha = 4 Mn / (4 Mn + 2 T (Cn + Ce) + T^2 (Kn + Ke));
//   x_c(k) = controller(x_d = d(k+1), y_f(k)) (the image's A, B, C, D, with the output taken
//   before the state advances, as StateSpaceController::output then commit);
//   the command waits `io_latency_ticks` whole ticks, then ZOH over one period into G:
//   xp(k+1) = Phi xp(k) + Gamma x_c(k - latency).
// Continuous (the idealised loop of the thesis's chapter 2 analysis): the same equations in
// continuous time, x_d = x (no integrator, no sampling, no latency), with the strategy's
// continuous controller and filter.
//
// Outputs of both: row 0 the numerical substructure's displacement x (the RTHS result), row 1
// the measured displacement x_m.
namespace rths::host {

struct StrategyModel {
  std::string name;
  CoefficientImage image;          // discrete controller and filter, as the firmware runs them
  StateSpace continuous_controller;  // two inputs [x_d, F x_m]
  StateSpace continuous_filter;
};

StateSpace discrete_rths_loop(const PartitionedStructure& structure, const StateSpace& plant_continuous,
                              const CoefficientImage& image, double period, int io_latency_ticks);
// The same 1-DOF loop with the converters' rounding and the sensors' noise as its inputs instead
// of the ground acceleration (run/loop_noise_prediction.hpp): input 0 what the DAC adds to the
// command it writes, 1 what the LVDT and displacement ADC add to x_m as the controller reads it
// (the output row 1 stays the true x_m), 2 what the load cell and force ADC add to f_m as the
// integrator reads it.
StateSpace discrete_rths_loop_converter_inputs(const PartitionedStructure& structure, const StateSpace& plant_continuous,
                                               const CoefficientImage& image, double period, int io_latency_ticks);
// The same tick-exact loop for an MDOF partition: the numerical part's Chen-Ricles step in
// matrix form (alpha = (4 Mn + 2 T (Cn + Ce) + T^2 (Kn + Ke))^-1 4 Mn, Ce and Ke at the actuated
// DOF, Kn with P-Delta and the springs' initial stiffness: a linearisation for hysteretic
// springs), the specimen's force on the actuated DOF. Row 0: the actuated DOF's displacement.
StateSpace discrete_rths_loop(const MdofPartition& partition, const StateSpace& plant_continuous,
                              const CoefficientImage& image, double period, int io_latency_ticks);
StateSpace continuous_rths_loop(const PartitionedStructure& structure, const StateSpace& plant_continuous,
                                const StateSpace& controller, const StateSpace& filter);

// The image's controller (two inputs) and filter as discrete state space.
StateSpace image_controller(const CoefficientImage& image);
StateSpace image_filter(const CoefficientImage& image);

// Continuous equivalent of an image by inverse Tustin (no pre-warp): for strategies that are
// defined in discrete time (inverse compensation, backward-difference feed-forward).
StrategyModel strategy_from_image(const std::string& name, const CoefficientImage& image);

}  // namespace rths::host
