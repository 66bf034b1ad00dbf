#pragma once
#include <string>
#include <vector>

#include "firmware/coefficients/coefficient_image.hpp"
#include "host-tools/control_math/balanced_truncation.hpp"
#include "host-tools/design/butterworth_filter.hpp"
#include "host-tools/design/fixed_point_scaling.hpp"
#include "host-tools/design/loop_analysis.hpp"
#include "host-tools/design/ncf_loop_shaping.hpp"
#include "host-tools/design/real_loop.hpp"
#include "host-tools/design/reference_prefilter.hpp"
// The thesis's H-infinity loop-shaping design (chapter 4), from plant and target to image:
//  1. pre-compensator W = Gd / G * 1/R(s), R(s) = (s/wr + 1)^r: the exact plant inverse times the
//     target, made proper by r extra roll-off poles at wr (r = rel. degree of G minus that of
//     Gd). Then G W = Gd / R exactly, so the shaped plant is known in closed form; G must be
//     stable and minimum-phase (otherwise W would cancel unstable dynamics: refused).
//     Two options (issue 13): a damping floor, so that a plant pole pair damped below it is
//     inverted at the floor's damping (same natural frequency) instead of exactly: the mode is
//     then not cancelled but stays in the shaped plant, G W = Gd/R * D_floor/D_light, and the
//     synthesis sees it; and integral action, a target with one pole at s = 0: the shaped plant
//     keeps the exact integrator (the synthesis handles it: the NCF Riccati equations need
//     only stabilisability and detectability), W realises it as 1/(s + 1/leak), because the
//     firmware refuses a controller that is not strictly stable (its image check treats a
//     pole slower than 2^24 ticks as unstable). With the default leak of 600 s the static
//     tracking error is below 1e-4 over a test.
//  2. shaped plant Gs = Gd / R (times F(s) if the filter is part of the design plant, so that the
//     robustness guarantee covers the loop that actually runs: L = G C F).
//  3. K = Glover-McFarlane central controller for Gs at gamma = factor * gamma_min.
//  4. C = W K (continuous), optionally balanced-truncated, discretised by Tustin pre-warped at
//     a stated frequency; image: B = [b, -b], D = [d, -d], F(z) as biquads.
namespace rths::host {

struct HInfinityDesignParameters {
  Polynomial plant_numerator, plant_denominator;    // G(s), x_c -> x_m, inner loop included
  Polynomial target_numerator, target_denominator;  // Gd(s)
  double sample_rate_hz = 1024;
  int filter_order = 2;
  double filter_cutoff_hz = 50;
  double roll_off_hz = 150;       // W's extra poles
  double shaping_gain = 1.0;      // W = gain * Gd/G/R: the loop-shaping procedure's choice of crossover
  int roll_off_poles = -1;        // -1: the minimum that makes W proper
  bool filter_in_design_plant = true;
  double gamma_factor = 1.1;
  double prewarp_hz = -1;         // -1: the loop's gain crossover; 0: plain Tustin
  int reduced_order = 0;          // 0: keep the full order
  double damping_floor = 0;       // plant poles damped below it are inverted at this damping (0: exact inverse)
  double integrator_leak_s = 600; // a target integrator is realised in W as 1/(s + 1/leak)
  RealLoopRequirements requirements;  // what the loop that runs must meet (real_loop.hpp)
  ReferencePathParameters reference_path;  // the tracking prefilter P (issue 14; off by default)
  // The adaptive amplitude and lead stage (firmware/signal/adaptive_tracking.hpp; issue 14):
  // off unless the design file has "adaptation"; all zero when off (the image check requires it).
  TrackingAdaptation adaptation{};
  // "adaptation": {"mode_band": true}: the split stage, a pair of its own for the band at the
  // structure's mode (kFlagAdaptiveModeBand).
  bool adaptation_mode_band = false;
  std::string displacement_unit = "the plant's displacement unit";  // for exports ("units" field)
  // The Q31 inputs' displacement range ("fixed_point_displacement_range", in the plant's
  // displacement unit); a test run scales the set again for its own rig's range.
  double fixed_point_displacement_range = kDefaultFixedPointDisplacementRange;
};

struct HInfinityDesign {
  HInfinityDesignParameters parameters;
  StateSpace plant;               // G(s)
  StateSpace target;              // Gd(s)
  StateSpace precompensator;      // W(s)
  StateSpace shaped_plant;        // Gs(s)
  int target_integrators = 0;     // poles of Gd at s = 0 (0 or 1)
  std::vector<Mode> floored_plant_modes;  // plant modes W inverts at the damping floor instead
  NcfResult ncf;
  double sign_route_gamma_min = 0;
  ButterworthFilter filter;
  StateSpace controller_continuous;   // C(s), one input (the error)
  StateSpace controller_discrete;     // C(z)
  ReducedModel reduction;             // empty hankel list when not reduced
  int full_order = 0;
  double prewarp_hz = 0;              // used
  Margins continuous_margins;         // L = G C F
  Margins discrete_margins;           // L = G_zoh(z) C(z) F(z)
  Eigen::VectorXcd closed_loop_poles_continuous;
  Eigen::VectorXcd closed_loop_poles_discrete;
  std::vector<Mode> closed_loop_modes;  // discrete loop, as s-plane modes
  Mode second_mode{0, 0};               // least-damped closed-loop mode above 10 Hz
  ReferencePrefilter reference_prefilter;  // when parameters.reference_path.enabled: P, merged into the image
  CoefficientImage image;
  RealLoop real_loop;                   // the image with the plant as the tick runs it
  std::vector<std::string> violations;  // of parameters.requirements by real_loop; empty: acceptable
};

// Throws std::invalid_argument with the name of the offending parameter ("plant.denominator:
// ...") for bad input; nothing is written by this function.
HInfinityDesign design_h_infinity(const HInfinityDesignParameters& parameters);

// Numerator of C (sI - A)^-1 B + D over det(sI - A), for SISO state space given as plant data.
void transfer_function_of(const StateSpace& system, Polynomial& numerator, Polynomial& denominator);

}  // namespace rths::host
