#include "host-tools/design/design_file.hpp"

#include <cmath>

#include "host-tools/design/fixed_point_scaling.hpp"
#include "host-tools/design/plant_set.hpp"

namespace rths::host {
namespace {

// A plant or target given as a transfer function or (plant only) as state space "a", "b", "c", "d".
void parse_plant_or_transfer_function(const JsonFields& f, Polynomial& numerator, Polynomial& denominator) {
  if (f.has("a")) {
    f.only({"a", "b", "c", "d"});
    StateSpace s;
    const auto to_matrix = [&](const std::string& key) {
      const auto rows = f.matrix(key);
      Eigen::MatrixXd m(rows.size(), rows[0].size());
      for (std::size_t i = 0; i < rows.size(); ++i)
        for (std::size_t j = 0; j < rows[i].size(); ++j) m(i, j) = rows[i][j];
      return m;
    };
    s.a = to_matrix("a");
    s.b = to_matrix("b");
    s.c = to_matrix("c");
    s.d = f.has("d") ? to_matrix("d") : Eigen::MatrixXd::Zero(1, 1);
    const long n = s.a.rows();
    if (s.a.cols() != n) f.fail(f.field_path("a"), "must be square, found " + std::to_string(n) + "x" + std::to_string(s.a.cols()));
    if (s.b.rows() != n || s.b.cols() != 1) f.fail(f.field_path("b"), "must be " + std::to_string(n) + "x1 (one input)");
    if (s.c.rows() != 1 || s.c.cols() != n) f.fail(f.field_path("c"), "must be 1x" + std::to_string(n) + " (one output)");
    if (s.d.rows() != 1 || s.d.cols() != 1) f.fail(f.field_path("d"), "must be 1x1");
    transfer_function_of(s, numerator, denominator);
    // Drop the round-off left in the leading numerator terms by the difference of two
    // characteristic polynomials (relative to the largest denominator coefficient).
    double largest = 0;
    for (double c : denominator) largest = std::max(largest, std::abs(c));
    while (numerator.size() > 1 && std::abs(numerator[0]) < 1e-10 * largest) numerator.erase(numerator.begin());
    return;
  }
  f.only({"numerator", "denominator"});
  numerator = f.numbers("numerator");
  denominator = f.numbers("denominator");
  if (numerator.empty()) f.fail(f.field_path("numerator"), "is empty");
  if (denominator.empty()) f.fail(f.field_path("denominator"), "is empty");
  if (trim_leading_zeros(denominator)[0] == 0.0) f.fail(f.field_path("denominator"), "is zero");
  if (degree(numerator) > degree(denominator))
    f.fail(f.field_path("numerator"), "degree " + std::to_string(degree(numerator)) + " exceeds the denominator's " +
                                          std::to_string(degree(denominator)) + ": improper transfer function");
}

nlohmann::json matrix_json(const Eigen::MatrixXd& m) {
  nlohmann::json rows = nlohmann::json::array();
  for (int i = 0; i < m.rows(); ++i) {
    nlohmann::json row = nlohmann::json::array();
    for (int j = 0; j < m.cols(); ++j) row.push_back(m(i, j));
    rows.push_back(row);
  }
  return rows;
}

nlohmann::json system_json(const StateSpace& s) {
  return {{"a", matrix_json(s.a)}, {"b", matrix_json(s.b)}, {"c", matrix_json(s.c)}, {"d", matrix_json(s.d)}};
}

nlohmann::json complex_list(const Eigen::VectorXcd& v) {
  nlohmann::json list = nlohmann::json::array();
  for (int i = 0; i < v.size(); ++i) list.push_back({v(i).real(), v(i).imag()});
  return list;
}

nlohmann::json finite_or_null(double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr); }

nlohmann::json real_loop_json(const HInfinityDesign& d) {
  const RealLoop& r = d.real_loop;
  const RealLoopMargins& m = r.margins;
  const RealLoopRequirements& q = d.parameters.requirements;
  nlohmann::json modes = nlohmann::json::array();
  for (const Mode& mode : r.modes) modes.push_back({{"frequency_hz", mode.frequency_hz}, {"damping_ratio", mode.damping_ratio}});
  return {{"io_latency_ticks", q.io_latency_ticks},
          {"requirements", {{"minimum_gain_margin_db", q.minimum_gain_margin_db},
                            {"minimum_phase_margin_deg", q.minimum_phase_margin_deg},
                            {"minimum_closed_loop_damping", q.minimum_closed_loop_damping}}},
          {"acceptable", d.violations.empty()},
          {"violations", d.violations},
          {"gain_margin_db", finite_or_null(m.gain_margin_db)},
          {"phase_crossover_hz", finite_or_null(m.phase_crossover_hz)},
          {"lower_gain_margin_db", finite_or_null(m.lower_gain_margin_db)},
          {"phase_margin_deg", finite_or_null(m.phase_margin_deg)},
          {"gain_crossover_hz", finite_or_null(m.gain_crossover_hz)},
          {"gain_crossovers", m.gain_crossovers},
          {"delay_margin_s", finite_or_null(m.delay_margin_s)},
          {"delay_margin_at_hz", finite_or_null(m.delay_margin_hz)},
          {"peak_sensitivity", m.peak_sensitivity},
          {"peak_sensitivity_hz", finite_or_null(m.peak_sensitivity_hz)},
          {"spectral_radius", r.spectral_radius},
          {"unstable_poles", r.unstable_poles},
          {"unstable_poles_nyquist", r.unstable_poles_nyquist},
          {"closed_loop_poles", complex_list(r.closed_loop_poles)},
          {"closed_loop_modes", modes},
          {"lightest_mode", {{"frequency_hz", finite_or_null(r.lightest_mode.frequency_hz)},
                             {"damping_ratio", finite_or_null(r.lightest_mode.damping_ratio)}}}};
}

nlohmann::json margins_json(const Margins& m) {
  return {{"gain_margin_db", finite_or_null(m.gain_margin_db)},
          {"phase_crossover_hz", m.phase_crossover_hz},
          {"phase_margin_deg", finite_or_null(m.phase_margin_deg)},
          {"gain_crossover_hz", m.gain_crossover_hz},
          {"peak_sensitivity", m.peak_sensitivity},
          {"peak_sensitivity_hz", m.peak_sensitivity_hz},
          {"peak_complementary_sensitivity", m.peak_complementary}};
}

nlohmann::json complex_vector(const std::vector<std::complex<double>>& v) {
  nlohmann::json list = nlohmann::json::array();
  for (const auto& x : v) list.push_back({x.real(), x.imag()});
  return list;
}

// P's design and the tracking it gives, T P against the one-tick target z^-d.
nlohmann::json reference_path_json(const HInfinityDesign& d) {
  const ReferencePrefilter& r = d.reference_prefilter;
  const ReferencePathParameters& q = d.parameters.reference_path;
  const double period = 1.0 / d.parameters.sample_rate_hz;
  nlohmann::json tracking = nlohmann::json::array();
  for (double hz : {1.0, 2.0, 5.0, 10.0, 20.0, 30.0, 50.0, 70.0, 100.0, 200.0}) {
    const std::complex<double> z = std::polar(1.0, 2 * M_PI * hz * period);
    const auto t = siso_response(r.tracking, z);
    const auto shift = std::pow(z, r.delay_ticks);
    const auto with_p = t * siso_response(r.used, z);
    tracking.push_back({{"frequency_hz", hz},
                        {"without_prefilter_magnitude", std::abs(t)},
                        {"without_prefilter_delay_beyond_target_s", -std::arg(t * shift) / (2 * M_PI * hz)},
                        {"magnitude", std::abs(with_p)},
                        {"delay_beyond_target_s", -std::arg(with_p * shift) / (2 * M_PI * hz)}});
  }
  return {{"type", "one_tick_inverse"},
          {"fir_taps", q.fir_taps},
          {"band_hz", q.band_hz},
          {"above_band_weight", q.above_band_weight},
          {"invertible_radius", q.invertible_radius},
          {"minimum_damping", q.minimum_damping},
          {"target_delay_ticks", r.delay_ticks},
          {"tracking_order", r.tracking.states()},
          {"not_inverted_zeros", complex_vector(r.not_inverted)},
          {"fir", r.fir},
          {"exact_order", r.exact.states()},
          {"order", r.used.states()},
          {"hankel_singular_values", r.hankel_singular_values},
          {"reduction_error_bound", r.reduction_error_bound},
          {"tracking", tracking}};
}

// The adaptive stage's parameters, each in the range the firmware's image check accepts
// (firmware/coefficients/coefficient_image.hpp), so a file the design takes is a set the node takes.
TrackingAdaptation parse_adaptation(const JsonFields& fields) {
  fields.only({"comment", "gain_exponent", "memory_exponent", "amplitude_bound", "lead_bound_ticks", "mode_band"});
  auto integer_in = [&](const char* name, long low, long high, long fallback) {
    const long value = fields.integer_or(name, fallback);
    if (value < low || value > high)
      fields.fail(fields.field_path(name), "must be " + std::to_string(low) + ".." + std::to_string(high) + ", found " +
                                               std::to_string(value));
    return static_cast<std::uint8_t>(value);
  };
  TrackingAdaptation a{};
  a.gain_exponent = integer_in("gain_exponent", kMinAdaptationGainExponent, kMaxAdaptationGainExponent, 8);
  a.memory_exponent = integer_in("memory_exponent", kMinAdaptationMemoryExponent, kMaxAdaptationMemoryExponent, 8);
  const double amplitude = fields.number_or("amplitude_bound", 0.2);
  const double percent = amplitude * 100;
  if (!(percent >= 1 && percent <= kMaxAdaptationAmplitudePercent) || std::fabs(percent - std::round(percent)) > 1e-9)
    fields.fail(fields.field_path("amplitude_bound"), "must be 0.01..0.5 in steps of 0.01 (a fraction of the amplitude), found " +
                                                          std::to_string(amplitude));
  a.amplitude_bound_percent = static_cast<std::uint8_t>(std::lround(percent));
  const double lead = fields.number_or("lead_bound_ticks", 2.0);
  const double sixteenths = lead * 16;
  if (!(sixteenths >= 1 && sixteenths <= kMaxAdaptationLeadSixteenths) || std::fabs(sixteenths - std::round(sixteenths)) > 1e-9)
    fields.fail(fields.field_path("lead_bound_ticks"), "must be 1/16..4 ticks in steps of 1/16, found " + std::to_string(lead));
  a.lead_bound_sixteenths = static_cast<std::uint8_t>(std::lround(sixteenths));
  return a;
}

}  // namespace

HInfinityDesignParameters parse_design(const JsonFields& fields) {
  fields.only({"name", "comment", "sample_rate_hz", "plant", "target", "filter", "precompensator", "gamma_factor",
               "discretisation", "reduced_order", "real_loop", "plant_set", "units", "reference_path",
               "adaptation", "fixed_point_displacement_range"});
  HInfinityDesignParameters p;
  // A whole number of hertz (the coefficient image stores it as one: 1024.5 is not rounded).
  p.sample_rate_hz = double(fields.integer_in_or("sample_rate_hz", 1024, 1, 1000000, "Hz"));
  parse_plant_or_transfer_function(fields.object("plant"), p.plant_numerator, p.plant_denominator);
  const JsonFields target = fields.object("target");
  target.only({"numerator", "denominator"});
  parse_plant_or_transfer_function(target, p.target_numerator, p.target_denominator);
  if (fields.has("filter")) {
    const JsonFields filter = fields.object("filter");
    filter.only({"type", "order", "cutoff_hz", "in_design_plant"});
    const std::string type = filter.text_or("type", "butterworth");
    if (type != "butterworth") filter.fail(filter.field_path("type"), "unknown filter type '" + type + "' (known: butterworth)");
    p.filter_order = static_cast<int>(filter.integer_in_or("order", 2, 0, 2 * kMaxFilterSections));
    p.filter_cutoff_hz = filter.number_in_or("cutoff_hz", 50.0, {0, 1e6, "Hz", true});
    if (p.filter_order > 0 && !(p.filter_cutoff_hz < p.sample_rate_hz / 2))
      filter.fail(filter.field_path("cutoff_hz"), "must be below the Nyquist frequency (" + std::to_string(p.sample_rate_hz / 2) +
                                                      " Hz), found " + std::to_string(p.filter_cutoff_hz));
    p.filter_in_design_plant = filter.boolean_or("in_design_plant", true);
  }
  if (fields.has("precompensator")) {
    const JsonFields w = fields.object("precompensator");
    w.only({"roll_off_hz", "roll_off_poles", "gain", "damping_floor", "integrator_leak_s"});
    p.damping_floor = w.number_in_or("damping_floor", 0.0, {0, 1, "(a damping ratio)", false, true});
    // The image check refuses controller poles slower than this.
    p.integrator_leak_s = w.number_in_or("integrator_leak_s", p.integrator_leak_s, {0, 1800, "s", true});
    p.shaping_gain = w.number_in_or("gain", p.shaping_gain, {0, 1e6, "", true});
    p.roll_off_hz = w.number_in_or("roll_off_hz", p.roll_off_hz, {0, 1e6, "Hz", true});
    // Each pole adds a state to the shaped plant and so to the controller, which the image
    // holds at most kMaxControllerOrder of; -1 (left out): as many as make W proper.
    p.roll_off_poles = static_cast<int>(w.integer_in_or("roll_off_poles", -1, 0, kMaxControllerOrder));
  }
  if (fields.has("gamma_factor")) {
    // gamma > gamma_min; beyond 100 x gamma_min the design is no longer robust in any useful sense.
    p.gamma_factor = fields.number_in("gamma_factor", {1, 100, "(gamma / gamma_min)", true});
  }
  if (fields.has("discretisation")) {
    const JsonFields disc = fields.object("discretisation");
    disc.only({"method", "prewarp_hz"});
    const std::string method = disc.text_or("method", "tustin");
    if (method != "tustin") disc.fail(disc.field_path("method"), "unknown method '" + method + "' (known: tustin)");
    if (disc.has("prewarp_hz")) {
      if (disc.raw("prewarp_hz").is_string()) {
        if (disc.text("prewarp_hz") != "crossover")
          disc.fail(disc.field_path("prewarp_hz"), "must be a frequency in Hz, 0 (none) or \"crossover\"");
        p.prewarp_hz = -1;
      } else {
        p.prewarp_hz = disc.number_in("prewarp_hz", {0, p.sample_rate_hz / 2, "Hz (0: none; below Nyquist)", false, true});
      }
    }
  }
  if (fields.has("reduced_order")) {
    p.reduced_order = static_cast<int>(fields.integer_in("reduced_order", 0, kMaxControllerOrder, "(0: no reduction)"));
  }
  if (fields.has("real_loop")) {
    const JsonFields loop = fields.object("real_loop");
    loop.only({"io_latency_ticks", "minimum_gain_margin_db", "minimum_phase_margin_deg", "minimum_closed_loop_damping"});
    RealLoopRequirements& q = p.requirements;
    const long latency = loop.integer_or("io_latency_ticks", 0);
    if (latency < 0 || latency > 64) loop.fail(loop.field_path("io_latency_ticks"), "must be 0..64 whole ticks");
    q.io_latency_ticks = static_cast<int>(latency);
    q.minimum_gain_margin_db = loop.number_or("minimum_gain_margin_db", q.minimum_gain_margin_db);
    if (!(q.minimum_gain_margin_db >= 0)) loop.fail(loop.field_path("minimum_gain_margin_db"), "must be a number >= 0 dB");
    q.minimum_phase_margin_deg = loop.number_or("minimum_phase_margin_deg", q.minimum_phase_margin_deg);
    if (!(q.minimum_phase_margin_deg >= 0 && q.minimum_phase_margin_deg < 180))
      loop.fail(loop.field_path("minimum_phase_margin_deg"), "must be 0..180 deg");
    q.minimum_closed_loop_damping = loop.number_or("minimum_closed_loop_damping", q.minimum_closed_loop_damping);
    if (!(q.minimum_closed_loop_damping >= 0 && q.minimum_closed_loop_damping < 1))
      loop.fail(loop.field_path("minimum_closed_loop_damping"), "must be 0..1 (a damping ratio)");
  }
  if (fields.has("units")) {
    const JsonFields units = fields.object("units");
    units.only({"displacement"});
    p.displacement_unit = units.text("displacement");
    if (p.displacement_unit.empty()) units.fail(units.field_path("displacement"), "is empty");
  }
  if (fields.has("reference_path")) {
    const JsonFields path = fields.object("reference_path");
    path.only({"comment", "type", "fir_taps", "band_hz", "above_band_weight", "invertible_radius", "minimum_damping", "order"});
    const std::string type = path.text_or("type", "one_tick_inverse");
    if (type != "one_tick_inverse") path.fail(path.field_path("type"), "unknown type '" + type + "' (known: one_tick_inverse)");
    ReferencePathParameters& r = p.reference_path;
    r.enabled = true;
    const long taps = path.integer_or("fir_taps", r.fir_taps);
    if (taps < 1 || taps > 16) path.fail(path.field_path("fir_taps"), "must be 1..16, found " + std::to_string(taps));
    r.fir_taps = static_cast<int>(taps);
    r.band_hz = path.has("band_hz") ? path.positive("band_hz") : r.band_hz;
    if (!(r.band_hz < p.sample_rate_hz / 2)) path.fail(path.field_path("band_hz"), "must be below the Nyquist frequency");
    r.above_band_weight = path.has("above_band_weight") ? path.non_negative("above_band_weight") : r.above_band_weight;
    r.invertible_radius = path.number_or("invertible_radius", r.invertible_radius);
    if (!(r.invertible_radius > 0 && r.invertible_radius <= 1))
      path.fail(path.field_path("invertible_radius"), "must be in (0, 1] (a radius in the z-plane)");
    r.minimum_damping = path.number_or("minimum_damping", r.minimum_damping);
    if (!(r.minimum_damping >= 0 && r.minimum_damping < 1))
      path.fail(path.field_path("minimum_damping"), "must be in [0, 1) (a damping ratio)");
    const long order = path.integer_or("order", 0);
    if (order < 0 || order > kMaxControllerOrder)
      path.fail(path.field_path("order"), "must be 0.." + std::to_string(kMaxControllerOrder) + " (0: all the image has room for)");
    r.order = static_cast<int>(order);
  }
  if (fields.has("adaptation")) {
    p.adaptation = parse_adaptation(fields.object("adaptation"));
    p.adaptation_mode_band = fields.object("adaptation").boolean_or("mode_band", false);
  }
  if (fields.has("fixed_point_displacement_range")) {
    const double range = fields.positive("fixed_point_displacement_range");
    if (range > std::ldexp(1.0, 30))
      fields.fail(fields.field_path("fixed_point_displacement_range"), "must be at most 2^30, found " + std::to_string(range));
    p.fixed_point_displacement_range = range;
  }
  if (fields.has("plant_set")) parse_plant_set(fields.object("plant_set"));  // checked here, used by read_plant_set
  return p;
}

HInfinityDesignParameters read_design_file(const std::string& path) {
  nlohmann::json json;
  try {
    json = read_json_file(path);
  } catch (const nlohmann::json::exception& e) {  // e.g. a number that overflows to infinity
    throw ConfigError(path, "(file)", e.what());
  }
  return parse_design(JsonFields(json, path, ""));
}

PlantSetSpecification read_plant_set(const std::string& path) {
  const nlohmann::json json = read_json_file(path);
  const JsonFields fields(json, path, "");
  return fields.has("plant_set") ? parse_plant_set(fields.object("plant_set")) : PlantSetSpecification{};
}

HInfinityDesign design_h_infinity_from_file(const std::string& path) {
  const HInfinityDesignParameters p = read_design_file(path);
  try {
    return design_h_infinity(p);
  } catch (const std::invalid_argument& e) {
    const std::string message = e.what();
    const auto colon = message.find(": ");
    if (colon == std::string::npos) throw ConfigError(path, "(design)", message);
    throw ConfigError(path, message.substr(0, colon), message.substr(colon + 2));
  } catch (const std::runtime_error& e) {
    throw ConfigError(path, "(design)", e.what());
  }
}

CoefficientImage design_from_file(const std::string& path) { return design_h_infinity_from_file(path).image; }

nlohmann::json design_report(const HInfinityDesign& d) {
  const HInfinityDesignParameters& p = d.parameters;
  nlohmann::json r;
  r["parameters"] = {{"sample_rate_hz", p.sample_rate_hz},
                     {"plant", {{"numerator", p.plant_numerator}, {"denominator", p.plant_denominator}}},
                     {"target", {{"numerator", p.target_numerator}, {"denominator", p.target_denominator}}},
                     {"filter", {{"type", "butterworth"}, {"order", p.filter_order}, {"cutoff_hz", p.filter_cutoff_hz},
                                 {"in_design_plant", p.filter_in_design_plant}}},
                     {"precompensator", {{"roll_off_hz", p.roll_off_hz}, {"roll_off_poles", p.roll_off_poles}, {"gain", p.shaping_gain},
                                         {"damping_floor", p.damping_floor}, {"integrator_leak_s", p.integrator_leak_s}}},
                     {"target_integrators", d.target_integrators},
                     {"gamma_factor", p.gamma_factor},
                     {"discretisation", {{"method", "tustin"}, {"prewarp_hz_used", d.prewarp_hz}}},
                     {"reduced_order", p.reduced_order}};
  r["plant_poles"] = complex_list(poles(d.plant));
  r["ncf"] = {{"gamma_min", d.ncf.gamma_min},
              {"gamma_min_sign_route", d.sign_route_gamma_min},
              {"gamma", d.ncf.gamma},
              {"epsilon", 1.0 / d.ncf.gamma},
              {"epsilon_max", 1.0 / d.ncf.gamma_min},
              {"control_riccati", {{"residual", d.ncf.control.residual}, {"relative_residual", d.ncf.control.relative_residual},
                                   {"closed_loop_max_real", d.ncf.control.closed_loop_max_real}}},
              {"filter_riccati", {{"residual", d.ncf.filter.residual}, {"relative_residual", d.ncf.filter.relative_residual},
                                  {"closed_loop_max_real", d.ncf.filter.closed_loop_max_real}}}};
  r["orders"] = {{"plant", d.plant.states()},     {"precompensator", d.precompensator.states()},
                 {"shaped_plant", d.shaped_plant.states()}, {"k_infinity", d.ncf.controller.states()},
                 {"controller_full", d.full_order}, {"controller", d.controller_continuous.states()}};
  if (!d.reduction.hankel_singular_values.empty())
    r["reduction"] = {{"hankel_singular_values", d.reduction.hankel_singular_values}, {"error_bound", d.reduction.error_bound}};
  nlohmann::json sections = nlohmann::json::array();
  for (const auto& s : d.filter.sections) sections.push_back({{"b0", s.b0}, {"b1", s.b1}, {"b2", s.b2}, {"a1", s.a1}, {"a2", s.a2}});
  r["filter_sections"] = sections;
  r["precompensator_realisation"] = system_json(d.precompensator);
  r["controller_continuous"] = system_json(d.controller_continuous);
  r["controller_discrete"] = system_json(d.controller_discrete);
  r["margins_continuous"] = margins_json(d.continuous_margins);
  r["margins_discrete"] = margins_json(d.discrete_margins);
  r["closed_loop_poles_continuous"] = complex_list(d.closed_loop_poles_continuous);
  r["closed_loop_poles_discrete"] = complex_list(d.closed_loop_poles_discrete);
  nlohmann::json modes = nlohmann::json::array();
  for (const Mode& m : d.closed_loop_modes) modes.push_back({{"frequency_hz", m.frequency_hz}, {"damping_ratio", m.damping_ratio}});
  r["closed_loop_modes_discrete"] = modes;
  r["second_mode"] = {{"frequency_hz", d.second_mode.frequency_hz}, {"damping_ratio", d.second_mode.damping_ratio}};
  r["real_loop"] = real_loop_json(d);
  if (p.reference_path.enabled) r["reference_path"] = reference_path_json(d);
  if (p.adaptation.gain_exponent != 0)
    r["adaptation"] = {{"gain", std::ldexp(1.0, -p.adaptation.gain_exponent)},
                       {"memory_ticks", std::ldexp(1.0, p.adaptation.memory_exponent)},
                       {"amplitude_bound", p.adaptation.amplitude_bound_percent / 100.0},
                       {"lead_bound_ticks", p.adaptation.lead_bound_sixteenths / 16.0},
                       {"mode_band", p.adaptation_mode_band}};
  // Loop, S and T, continuous and discrete, on a log grid.
  const double period = 1.0 / p.sample_rate_hz;
  const StateSpace plant_zoh = zero_order_hold(d.plant, period);
  nlohmann::json responses = nlohmann::json::array();
  for (double hz : log_grid(0.1, 0.99 * p.sample_rate_hz / 2, 80)) {
    const std::complex<double> s(0, 2 * M_PI * hz);
    const std::complex<double> z = std::polar(1.0, 2 * M_PI * hz * period);
    const auto lc = siso_response(d.plant, s) * siso_response(d.controller_continuous, s) * siso_response(d.filter.continuous, s);
    const auto ld = siso_response(plant_zoh, z) * siso_response(d.controller_discrete, z) * siso_response(d.filter.discrete, z);
    const auto target = siso_response(d.target, s);
    responses.push_back({{"frequency_hz", hz},
                         {"target_magnitude", std::abs(target)},
                         {"loop_magnitude", std::abs(lc)},
                         {"loop_phase_deg", std::arg(lc) * 180 / M_PI},
                         {"sensitivity_magnitude", std::abs(1.0 / (1.0 + lc))},
                         {"complementary_magnitude", std::abs(lc / (1.0 + lc))},
                         {"loop_magnitude_discrete", std::abs(ld)},
                         {"loop_phase_deg_discrete", std::arg(ld) * 180 / M_PI},
                         {"sensitivity_magnitude_discrete", std::abs(1.0 / (1.0 + ld))},
                         {"complementary_magnitude_discrete", std::abs(ld / (1.0 + ld))}});
  }
  r["frequency_responses"] = responses;
  // The Q31 scaling the image carries (docs/target.md, "Fixed-point build"): each exponent and
  // the worst-case bound it holds, for inputs inside the design's displacement range.
  const CoefficientImage& image = d.image;
  const FixedPointBounds bounds = fixed_point_bounds(image, p.fixed_point_displacement_range);
  r["fixed_point"] = {
      {"displacement_range", p.fixed_point_displacement_range},
      {"input_exponents", {image.input_exponent[0], image.input_exponent[1]}},
      {"filter_exponent", image.filter_exponent},
      {"filter_l1_gain", bounds.filter_l1_gain},
      {"filter_signal_bound", bounds.filter_signal_bound},
      {"state_exponents", std::vector<int>(image.state_exponent, image.state_exponent + image.controller_order)},
      {"state_bounds", bounds.state_bounds},
      {"output_exponent", image.output_exponent},
      {"output_bound", bounds.output_bound}};
  return r;
}

}  // namespace rths::host

namespace rths::host {

nlohmann::json robustness_report(const Robustness& r, const PlantSetSpecification& set) {
  nlohmann::json cases = nlohmann::json::array();
  for (const PlantCaseResult& c : r.cases) {
    const RealLoopMargins& m = c.loop.margins;
    nlohmann::json entry = {{"name", c.plant.name},
                            {"numerator", c.plant.numerator},
                            {"denominator", c.plant.denominator},
                            {"extra_latency_ticks", c.plant.extra_latency_ticks},
                            {"stable", c.loop.stable()},
                            {"spectral_radius", c.loop.spectral_radius},
                            {"gain_margin_db", finite_or_null(m.gain_margin_db)},
                            {"phase_margin_deg", finite_or_null(m.phase_margin_deg)},
                            {"delay_margin_s", finite_or_null(m.delay_margin_s)},
                            {"peak_sensitivity", m.peak_sensitivity},
                            {"lightest_mode_hz", finite_or_null(c.loop.lightest_mode.frequency_hz)},
                            {"lightest_mode_damping", finite_or_null(c.loop.lightest_mode.damping_ratio)},
                            {"violations", c.violations}};
    if (set.structure) entry["rths_stable_to_hz"] = c.limit.unstable_at_first ? nlohmann::json(0.0) : finite_or_null(c.limit.refined_hz);
    cases.push_back(entry);
  }
  const auto worst = [&](std::size_t i, double value) { return nlohmann::json{{"plant", r.cases[i].plant.name}, {"value", finite_or_null(value)}}; };
  nlohmann::json w = {
      {"gain_margin_db", worst(r.worst_gain_margin, r.cases[r.worst_gain_margin].loop.margins.gain_margin_db)},
      {"phase_margin_deg", worst(r.worst_phase_margin, r.cases[r.worst_phase_margin].loop.margins.phase_margin_deg)},
      {"delay_margin_s", worst(r.worst_delay_margin, r.cases[r.worst_delay_margin].loop.margins.delay_margin_s)},
      {"closed_loop_damping", worst(r.worst_damping, r.cases[r.worst_damping].loop.lightest_mode.damping_ratio)},
      {"spectral_radius", worst(r.worst_spectral_radius, r.cases[r.worst_spectral_radius].loop.spectral_radius)}};
  if (set.structure) {
    const StabilityLimit& l = r.cases[r.worst_limit].limit;
    w["rths_stable_to_hz"] = worst(r.worst_limit, l.unstable_at_first ? 0.0 : l.refined_hz);
  }
  return {{"plants", r.cases.size()}, {"draws", set.draws}, {"seed", set.seed}, {"unstable", r.unstable},
          {"below_requirements", r.failing}, {"worst", w}, {"cases", cases}};
}

}  // namespace rths::host
