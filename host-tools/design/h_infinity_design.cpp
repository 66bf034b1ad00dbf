#include "host-tools/design/h_infinity_design.hpp"
#include "host-tools/design/fixed_point_scaling.hpp"

#include "firmware/core/status.hpp"

#include <cmath>
#include <stdexcept>

namespace rths::host {
namespace {

// A refusal that names its field; anything else that fails inside the design is reported with
// the inputs it comes from (design_h_infinity below).
struct FieldError : std::invalid_argument {
  using std::invalid_argument::invalid_argument;
};

[[noreturn]] void bad(const std::string& field, const std::string& problem) { throw FieldError(field + ": " + problem); }

constexpr const char* kDesignInputs =
    "plant/numerator, plant/denominator, target/numerator, target/denominator, precompensator/gain, "
    "precompensator/roll_off_hz and filter/cutoff_hz";

void check_polynomial(const Polynomial& p, const std::string& field) {
  if (p.empty()) bad(field, "is empty");
  for (double c : p)
    if (!std::isfinite(c)) bad(field, "has a non-finite coefficient");
  if (trim_leading_zeros(p)[0] == 0.0) bad(field, "is the zero polynomial");
}

void check_stable_minimum_phase(const Polynomial& numerator, const Polynomial& denominator, const std::string& name) {
  for (const auto& r : roots(denominator))
    if (!(r.real() < 0)) bad(name + ".denominator", "has an unstable pole at " + std::to_string(r.real()) + (r.imag() >= 0 ? "+" : "") + std::to_string(r.imag()) + "j: the design needs a stable plant");
  for (const auto& r : roots(numerator))
    if (!(r.real() < 0)) bad(name + ".numerator", "has a zero at " + std::to_string(r.real()) + (r.imag() >= 0 ? "+" : "") + std::to_string(r.imag()) + "j (not in the left half-plane): W = Gd/G would be unstable");
}

std::complex<double> at_hz(const StateSpace& s, double hz) { return siso_response(s, {0.0, 2 * M_PI * hz}); }
std::complex<double> at_hz_discrete(const StateSpace& s, double hz, double period) {
  return siso_response(s, std::polar(1.0, 2 * M_PI * hz * period));
}

}  // namespace

void transfer_function_of(const StateSpace& s, Polynomial& numerator, Polynomial& denominator) {
  // det(sI - (A - B C)) = det(sI - A) (1 + C (sI - A)^-1 B)
  std::vector<std::complex<double>> open, shifted;
  const Eigen::VectorXcd p = poles(s);
  for (int i = 0; i < p.size(); ++i) open.push_back(p(i));
  StateSpace t = s;
  t.a = s.a - s.b * s.c;
  const Eigen::VectorXcd q = poles(t);
  for (int i = 0; i < q.size(); ++i) shifted.push_back(q(i));
  denominator = from_roots(open);
  numerator = add(scale(denominator, s.d(0, 0)), add(from_roots(shifted), scale(denominator, -1.0)));
}

namespace {

HInfinityDesign design_steps(const HInfinityDesignParameters& parameters) {
  HInfinityDesign d;
  d.parameters = parameters;
  const HInfinityDesignParameters& p = parameters;
  check_polynomial(p.plant_numerator, "plant.numerator");
  check_polynomial(p.plant_denominator, "plant.denominator");
  check_polynomial(p.target_numerator, "target.numerator");
  check_polynomial(p.target_denominator, "target.denominator");
  if (!(p.sample_rate_hz > 0) || !std::isfinite(p.sample_rate_hz)) bad("sample_rate_hz", "must be positive");
  const int plant_relative = degree(p.plant_denominator) - degree(p.plant_numerator);
  const int target_relative = degree(p.target_denominator) - degree(p.target_numerator);
  if (plant_relative < 0) bad("plant", "is improper (numerator degree above denominator degree)");
  if (plant_relative == 0) bad("plant", "has a direct feed-through (relative degree 0); a sampled loop needs a strictly proper plant");
  if (target_relative < 1) bad("target", "must be strictly proper");
  check_stable_minimum_phase(p.plant_numerator, p.plant_denominator, "plant");
  // The actuator moves the way it is commanded: a negative DC gain is a sign error in the file.
  if (!(p.plant_numerator.back() / p.plant_denominator.back() > 0))
    bad("plant.numerator", "the plant's DC gain (numerator / denominator constant terms) must be positive");
  // Integral action: one pole of the target exactly at s = 0 (a zero constant coefficient).
  Polynomial target_rest = trim_leading_zeros(p.target_denominator);
  while (target_rest.size() > 1 && target_rest.back() == 0.0) {
    target_rest.pop_back();
    ++d.target_integrators;
  }
  if (d.target_integrators > 1) bad("target.denominator", "has more than one pole at s = 0 (one integrator is supported)");
  for (const auto& r : roots(target_rest))
    if (!(r.real() < 0)) bad("target.denominator", "has a pole right of the imaginary axis or on it away from s = 0");
  if (!(p.integrator_leak_s > 0) || !(p.integrator_leak_s <= 1800))
    bad("precompensator.integrator_leak_s", "must be in (0, 1800] s (the image check refuses slower controller poles)");
  if (!(p.damping_floor >= 0 && p.damping_floor < 1)) bad("precompensator.damping_floor", "must be in [0, 1)");
  // The target is the loop shape the actuator is to follow: a negative (or zero) DC gain (of s
  // times the target, when it integrates) asks for a loop that turns the command round, and the
  // synthesis returns a degenerate controller.
  if (!(p.target_numerator.back() / target_rest.back() > 0))
    bad("target.numerator", "the target's DC gain (numerator / denominator constant terms) must be positive");
  const int roll_off_poles = p.roll_off_poles < 0 ? std::max(0, plant_relative - target_relative) : p.roll_off_poles;
  if (roll_off_poles < plant_relative - target_relative)
    bad("precompensator.roll_off_poles", "must be at least " + std::to_string(plant_relative - target_relative) +
                                             " to make W = Gd / G proper (the plant's relative degree less the "
                                             "target's, from plant/denominator and target/denominator)");
  if (roll_off_poles > 0 && !(p.roll_off_hz > 0)) bad("precompensator.roll_off_hz", "must be positive");
  if (!(p.gamma_factor > 1.0) || !std::isfinite(p.gamma_factor)) bad("gamma_factor", "must be greater than 1");
  const double period = 1.0 / p.sample_rate_hz;
  try {
    d.filter = design_butterworth(p.filter_order, p.filter_cutoff_hz, p.sample_rate_hz);
  } catch (const std::invalid_argument& e) {
    bad("filter", e.what());
  }

  d.plant = realise(p.plant_numerator, p.plant_denominator);
  d.target = realise(p.target_numerator, p.target_denominator);
  const Polynomial roll = roll_off(2 * M_PI * p.roll_off_hz, roll_off_poles);
  if (!(p.shaping_gain > 0) || !std::isfinite(p.shaping_gain)) bad("precompensator.gain", "must be positive");
  // The plant's poles as W inverts them: those damped below the floor at the floor's damping.
  Polynomial inverted_plant = p.plant_denominator, light = {1.0}, floored = {1.0};
  if (p.damping_floor > 0) {
    std::vector<std::complex<double>> kept, light_roots, floored_roots;
    for (const auto& r : roots(p.plant_denominator)) {
      const double w = std::abs(r), zeta = -r.real() / w;
      if (r.imag() != 0 && zeta < p.damping_floor) {
        light_roots.push_back(r);
        const std::complex<double> moved(-p.damping_floor * w, std::copysign(w * std::sqrt(1 - p.damping_floor * p.damping_floor), r.imag()));
        floored_roots.push_back(moved);
        kept.push_back(moved);
        if (r.imag() > 0) d.floored_plant_modes.push_back({w / (2 * M_PI), zeta});
      } else {
        kept.push_back(r);
      }
    }
    if (!light_roots.empty()) {
      inverted_plant = scale(from_roots(kept), trim_leading_zeros(p.plant_denominator)[0]);
      light = from_roots(light_roots);
      floored = from_roots(floored_roots);
    }
  }
  const Polynomial target_in_w = d.target_integrators ? multiply(target_rest, {1.0, 1.0 / p.integrator_leak_s}) : p.target_denominator;
  d.precompensator = realise(scale(multiply(p.target_numerator, inverted_plant), p.shaping_gain),
                             multiply(multiply(p.plant_numerator, target_in_w), roll));
  d.shaped_plant = realise(scale(multiply(p.target_numerator, floored), p.shaping_gain),
                           multiply(multiply(p.target_denominator, roll), light));
  if (p.filter_in_design_plant) d.shaped_plant = balance_diagonally(series(d.shaped_plant, d.filter.continuous));

  d.ncf = ncf_synthesis(d.shaped_plant, p.gamma_factor);
  // The sign-function route is a cross-check of gamma_min, not the design: when its iteration
  // does not converge, the check is reported as not made (NaN, printed as such), never as a value.
  try {
    d.sign_route_gamma_min = ncf_gamma_min_sign_route(d.shaped_plant);
  } catch (const std::runtime_error&) {
    d.sign_route_gamma_min = NAN;
  }
  StateSpace controller = balance_diagonally(series(d.ncf.controller, d.precompensator));
  d.full_order = controller.states();
  if (p.reduced_order > 0 && p.reduced_order < d.full_order) {
    try {
      d.reduction = balanced_truncation(controller, p.reduced_order);
    } catch (const std::invalid_argument& e) {
      bad("reduced_order", e.what());
    }
    controller = d.reduction.system;
  }
  if (controller.states() > kMaxControllerOrder)
    bad("reduced_order", "the controller has order " + std::to_string(controller.states()) + ", the image holds at most " +
                              std::to_string(kMaxControllerOrder) + ": ask for a reduced order");
  d.controller_continuous = controller;

  const auto continuous_loop = [&](double hz) {
    return at_hz(d.plant, hz) * at_hz(controller, hz) * at_hz(d.filter.continuous, hz);
  };
  d.continuous_margins = loop_margins(continuous_loop, 0.01, 0.999 * p.sample_rate_hz / 2, 4000);
  d.prewarp_hz = p.prewarp_hz < 0 ? d.continuous_margins.gain_crossover_hz : p.prewarp_hz;
  if (!(d.prewarp_hz < p.sample_rate_hz / 2)) bad("prewarp_hz", "must be below the Nyquist frequency");
  try {
    d.controller_discrete = tustin(controller, period, 2 * M_PI * d.prewarp_hz);
  } catch (const std::invalid_argument& e) {
    bad("prewarp_hz", e.what());
  }
  const StateSpace plant_zoh = zero_order_hold(d.plant, period);
  const auto discrete_loop = [&](double hz) {
    return at_hz_discrete(plant_zoh, hz, period) * at_hz_discrete(d.controller_discrete, hz, period) *
           at_hz_discrete(d.filter.discrete, hz, period);
  };
  d.discrete_margins = loop_margins(discrete_loop, 0.01, 0.999 * p.sample_rate_hz / 2, 4000);
  // A loop whose gain never crosses 1 has no bandwidth to track with (an "infinite" phase
  // margin), and gamma_min = 1 means the shaped plant carries no gain: both are degenerate.
  if (!std::isfinite(d.discrete_margins.phase_margin_deg) || !std::isfinite(d.continuous_margins.phase_margin_deg))
    bad("target", "degenerate design: the loop gain never crosses 1 (no phase margin); check the target and the gain");
  if (!(d.ncf.gamma_min > 1.0 + 1e-9) || !std::isfinite(d.ncf.gamma_min))
    bad("target", "degenerate design: gamma_min is " + std::to_string(d.ncf.gamma_min) + " (the shaped plant carries no gain)");

  const StateSpace loop_c = close_tracking_loop(d.plant, error_feedback_form(controller), d.filter.continuous);
  d.closed_loop_poles_continuous = poles(loop_c);
  const StateSpace loop_d = close_tracking_loop(plant_zoh, error_feedback_form(d.controller_discrete), d.filter.discrete);
  d.closed_loop_poles_discrete = poles(loop_d);
  d.closed_loop_modes = modes_of_discrete(d.closed_loop_poles_discrete, period);
  double least_damping = INFINITY;
  for (const Mode& m : d.closed_loop_modes)
    if (m.frequency_hz > 10 && m.damping_ratio < least_damping && m.damping_ratio < 1) {
      least_damping = m.damping_ratio;
      d.second_mode = m;
    }

  // The image: x_c = C (x_d - F x_m).
  CoefficientImage image = make_inner_loop_only_image(static_cast<std::uint32_t>(std::llround(p.sample_rate_hz)));
  image.strategy = static_cast<std::uint16_t>(TrackingStrategy::h_infinity);
  image.controller_order = static_cast<std::uint16_t>(d.controller_discrete.states());
  const StateSpace& c = d.controller_discrete;
  for (int i = 0; i < c.states(); ++i) {
    for (int j = 0; j < c.states(); ++j) image.a[i][j] = c.a(i, j);
    image.b[i][0] = c.b(i, 0);
    image.b[i][1] = -c.b(i, 0);
    image.c[i] = c.c(0, i);
  }
  image.d[0] = c.d(0, 0);
  image.d[1] = -c.d(0, 0);
  image.filter_sections = static_cast<std::uint16_t>(d.filter.sections.size());
  for (std::size_t s = 0; s < d.filter.sections.size(); ++s) image.feedback_filter[s] = d.filter.sections[s];
  scale_for_fixed_point(image, p.fixed_point_displacement_range);
  seal_coefficient_image(image);
  const Status status = check_coefficient_image(image, image.sample_rate_hz);
  if (status != Status::ok) throw std::runtime_error(std::string("the designed controller fails the image check: ") + describe(status));
  if (p.reference_path.enabled) {
    // Two degrees of freedom: the feedback C F above is final (its margins do not change);
    // the reference path P is designed on the tick's tracking loop with this very image.
    d.reference_prefilter = design_reference_prefilter(d.plant, image, p.requirements.io_latency_ticks, p.reference_path);
    image = with_reference_prefilter(image, d.reference_prefilter.used);
    const Status merged = check_coefficient_image(image, image.sample_rate_hz);
    if (merged != Status::ok)
      throw std::runtime_error(std::string("the controller with its reference path fails the image check: ") + describe(merged));
  }
  if (p.adaptation.gain_exponent != 0) {
    // The stage corrects the reference only: the feedback and its margins are the linear
    // design's, and the image check refuses parameters out of their ranges.
    image.flags |= kFlagAdaptiveTracking;
    if (p.adaptation_mode_band) image.flags |= kFlagAdaptiveModeBand;
    image.adaptation = p.adaptation;
    seal_coefficient_image(image);
    const Status adaptive = check_coefficient_image(image, image.sample_rate_hz);
    if (adaptive != Status::ok)
      throw std::runtime_error(std::string("the controller with its adaptive stage fails the image check: ") + describe(adaptive));
  }
  d.image = image;
  d.real_loop = assess_real_loop(d.plant, d.image, p.requirements.io_latency_ticks);
  d.violations = real_loop_violations(d.real_loop, p.requirements, d.plant);
  return d;
}

}  // namespace

HInfinityDesign design_h_infinity(const HInfinityDesignParameters& parameters) {
  try {
    return design_steps(parameters);
  } catch (const FieldError&) {
    throw;
  } catch (const std::exception& error) {
    throw std::invalid_argument(std::string("(design): ") + error.what() + " (the design's inputs: " + kDesignInputs +
                                "; check their values and scale)");
  }
}

}  // namespace rths::host
