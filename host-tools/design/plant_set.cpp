#include "host-tools/design/plant_set.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <cstdio>
#include <random>

#include "host-tools/analysis/rths_loop_model.hpp"

namespace rths::host {
namespace {

constexpr long kMaxDraws = 100000;

enum class Kind { positive, non_negative, whole_ticks };

PlantParameter parse_parameter(const JsonFields& set, const std::string& key, Kind kind, bool needs_nominal,
                               double maximum = INFINITY) {
  PlantParameter p;
  if (!set.has(key)) return p;
  const JsonFields f = set.object(key);
  f.only({"nominal", "values", "min", "max"});
  p.given = true;
  if (needs_nominal) p.nominal = f.positive("nominal");
  const bool whole = kind == Kind::whole_ticks;
  const auto check = [&](double v, const std::string& field) {
    if (whole && (v < 0 || v > 64 || v != std::floor(v))) f.fail(field, "must be a whole number of ticks 0..64, found " + std::to_string(v));
    if (kind == Kind::positive && !(v > 0)) f.fail(field, "must be positive, found " + std::to_string(v));
    if (kind == Kind::non_negative && !(v >= 0)) f.fail(field, "must not be negative, found " + std::to_string(v));
    if (!(v <= maximum)) f.fail(field, "must be at most " + std::to_string(maximum) + ", found " + std::to_string(v));
  };
  if (f.has("values")) {
    if (f.has("min") || f.has("max")) f.fail(f.field_path("values"), "give either values or min and max, not both");
    p.values = f.numbers("values");
    if (p.values.empty()) f.fail(f.field_path("values"), "is empty");
    for (std::size_t i = 0; i < p.values.size(); ++i) check(p.values[i], f.element_path("values", i));
  } else {
    if (!f.has("min") || !f.has("max")) f.fail(f.field_path(f.has("min") ? "max" : "min"), "is missing (give values, or min and max)");
    p.minimum = f.number("min");
    p.maximum = f.number("max");
    check(p.minimum, f.field_path("min"));
    check(p.maximum, f.field_path("max"));
    if (p.minimum > p.maximum)
      f.fail(f.field_path("min"), "exceeds max (" + std::to_string(p.minimum) + " > " + std::to_string(p.maximum) + ")");
  }
  return p;
}

void check_plant(const JsonFields& f, const Polynomial& numerator, const Polynomial& denominator) {
  if (numerator.empty()) f.fail(f.field_path("numerator"), "is empty");
  if (denominator.empty() || trim_leading_zeros(denominator)[0] == 0.0) f.fail(f.field_path("denominator"), "is empty or zero");
  if (degree(denominator) - degree(numerator) < 3)
    f.fail(f.field_path("numerator"), "the relative degree must be at least 3 (as the design's plant: the specimen force uses x_m'')");
  for (const auto& r : roots(denominator))
    if (!(r.real() < 0)) f.fail(f.field_path("denominator"), "has an unstable pole (real part " + std::to_string(r.real()) + ")");
}

std::string number_text(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", v);
  return text;
}

// G = N / D at P -> at r P with a valve lag 1/(tau s + 1) in the open loop:
// r N / ((D - N)(tau s + 1) + r N); tau = 0 gives r N / (D - N + r N).
void at_inner_loop_gain(const Polynomial& numerator, const Polynomial& denominator, double ratio, double valve_tau,
                        Polynomial& n, Polynomial& d) {
  n = scale(numerator, ratio);
  if (valve_tau == 0) {
    d = add(denominator, scale(numerator, ratio - 1));
  } else {
    d = add(multiply(add(denominator, scale(numerator, -1.0)), {valve_tau, 1.0}), scale(numerator, ratio));
  }
}

// A delay of `seconds`: whole ticks returned, the rest in series with N / D as the (2,2) Pade
// approximant of e^{-s t}.
int apply_delay(double seconds, double period, Polynomial& n, Polynomial& d) {
  const double ticks = std::floor(seconds / period + 1e-9);
  const double t = std::max(0.0, seconds - ticks * period);
  if (t > 0) {
    n = multiply(n, {t * t / 12, -t / 2, 1.0});
    d = multiply(d, {t * t / 12, t / 2, 1.0});
  }
  return static_cast<int>(ticks);
}

}  // namespace

PlantSetSpecification parse_plant_set(const JsonFields& set) {
  set.only({"plants", "inner_loop_gain", "extra_latency_ticks", "extra_delay_s", "valve_flow_gain", "valve_time_constant_s",
            "specimen_stiffness", "draws", "seed", "structure", "comment"});
  PlantSetSpecification s;
  s.given = true;
  if (set.has("plants")) {
    const nlohmann::json& list = set.raw("plants");
    if (!list.is_array()) set.fail(set.field_path("plants"), "must be an array of plants");
    if (list.empty()) set.fail(set.field_path("plants"), "is empty: a plant set needs at least one plant");
    for (std::size_t i = 0; i < list.size(); ++i) {
      const JsonFields f(list[i], set.file(), set.element_path("plants", i));
      f.only({"name", "numerator", "denominator"});
      PlantSetSpecification::Extra e;
      e.name = f.text_or("name", "plant " + std::to_string(i + 1));
      e.numerator = f.numbers("numerator");
      e.denominator = f.numbers("denominator");
      check_plant(f, e.numerator, e.denominator);
      s.plants.push_back(e);
    }
  }
  s.inner_loop_gain = parse_parameter(set, "inner_loop_gain", Kind::positive, true);
  s.extra_latency_ticks = parse_parameter(set, "extra_latency_ticks", Kind::whole_ticks, false);
  s.extra_delay_s = parse_parameter(set, "extra_delay_s", Kind::non_negative, false, 1.0);
  s.valve_flow_gain = parse_parameter(set, "valve_flow_gain", Kind::positive, false, 100.0);
  s.valve_time_constant_s = parse_parameter(set, "valve_time_constant_s", Kind::non_negative, false, 1.0);
  s.specimen_stiffness = parse_parameter(set, "specimen_stiffness", Kind::positive, false);
  if (set.has("draws")) {
    const nlohmann::json& raw = set.raw("draws");
    if (!raw.is_number()) set.fail(set.field_path("draws"), "must be a whole number, found " + raw.dump());
    const double draws = raw.get<double>();
    if (!(draws >= 1 && draws <= kMaxDraws) || draws != std::floor(draws))
      set.fail(set.field_path("draws"), "must be a whole number 1.." + std::to_string(kMaxDraws) + ", found " + raw.dump());
    s.draws = static_cast<long>(draws);
  }
  if (set.has("seed")) {
    const long seed = set.integer("seed");
    if (seed < 0) set.fail(set.field_path("seed"), "must not be negative");
    s.seed = static_cast<std::uint64_t>(seed);
  }
  bool ranged = false, varied = false;
  for (const PlantParameter* q : s.parameters()) {
    ranged = ranged || (q->given && q->values.empty());
    varied = varied || q->given;
  }
  if (ranged && s.draws == 0) set.fail(set.field_path("draws"), "is missing: a min..max range is sampled by seeded draws");
  if (s.plants.empty() && !varied)
    set.fail(set.field_path("plants"), "the plant set has no plants (give plants, inner_loop_gain, extra_latency_ticks, "
                                       "extra_delay_s, valve_flow_gain, valve_time_constant_s or specimen_stiffness)");
  if (set.has("structure")) {
    const JsonFields st = set.object("structure");
    st.only({"physical_damping", "sweep_hz"});
    s.structure = true;
    s.physical_damping = st.number_or("physical_damping", kThesisPhysicalDamping);
    const JsonFields sweep = st.object("sweep_hz");
    sweep.only({"from", "to", "points"});
    const double from = sweep.positive("from"), to = sweep.positive("to");
    const long points = sweep.integer("points");
    if (!(to > from)) sweep.fail(sweep.field_path("to"), "must exceed from");
    if (points < 2 || points > 2000) sweep.fail(sweep.field_path("points"), "must be 2..2000");
    if (!(thesis_table1(to, s.physical_damping).numerical_mass > 0))
      sweep.fail(sweep.field_path("to"), "at " + number_text(to) + " Hz the numerical mass K/w^2 - Me is not positive");
    for (long i = 0; i < points; ++i) s.sweep_hz.push_back(from + (to - from) * double(i) / double(points - 1));
  }
  return s;
}

std::vector<PlantCase> expand_plant_set(const PlantSetSpecification& set, const Polynomial& numerator, const Polynomial& denominator,
                                        double period) {
  std::vector<PlantCase> cases;
  cases.push_back({"nominal", numerator, denominator, 0, 0});
  for (const auto& e : set.plants) cases.push_back({e.name, e.numerator, e.denominator, 0, 0});
  const std::vector<const PlantParameter*> parameters = set.parameters();
  const char* const labels[] = {"P ", "valve gain x", "valve tau ", "+", "delay ", "Ke "};
  const char* const units[] = {"", "", " s", " ticks", " s", ""};
  // values[i]: the value of parameters[i] (unused when not given).
  const auto make = [&](const std::vector<double>& values, const std::string& prefix) {
    PlantCase c;
    c.name = prefix;
    const PlantSetSpecification& s = set;
    const double gain_ratio = s.inner_loop_gain.given ? values[0] / s.inner_loop_gain.nominal : 1.0;
    const double flow = s.valve_flow_gain.given ? values[1] : 1.0;
    const double tau = s.valve_time_constant_s.given ? values[2] : 0.0;
    if (s.inner_loop_gain.given || s.valve_flow_gain.given || s.valve_time_constant_s.given) {
      at_inner_loop_gain(numerator, denominator, gain_ratio * flow, tau, c.numerator, c.denominator);
    } else {
      c.numerator = numerator;
      c.denominator = denominator;
    }
    c.extra_latency_ticks = s.extra_latency_ticks.given ? static_cast<int>(values[3]) : 0;
    if (s.extra_delay_s.given) c.extra_latency_ticks += apply_delay(values[4], period, c.numerator, c.denominator);
    if (s.specimen_stiffness.given) c.specimen_stiffness = values[5];
    bool first = true;
    for (std::size_t i = 0; i < parameters.size(); ++i) {
      if (!parameters[i]->given) continue;
      c.name += std::string(first ? "" : ", ") + labels[i] + number_text(values[i]) + units[i];
      first = false;
    }
    return c;
  };
  // The grid of the value lists, the last parameter varying fastest; a ranged parameter stays
  // neutral here (the inner-loop gain at its nominal, a flow-gain factor 1, no lag or delay,
  // the partition's own specimen).
  const double neutral[] = {set.inner_loop_gain.nominal, 1.0, 0.0, 0.0, 0.0, 0.0};
  std::vector<std::vector<double>> axes;
  bool any_list = false;
  for (std::size_t i = 0; i < parameters.size(); ++i) {
    any_list = any_list || !parameters[i]->values.empty();
    axes.push_back(!parameters[i]->values.empty() ? parameters[i]->values : std::vector<double>{neutral[i]});
  }
  if (any_list) {
    std::vector<std::size_t> index(axes.size(), 0);
    for (bool more = true; more;) {
      std::vector<double> values;
      for (std::size_t i = 0; i < axes.size(); ++i) values.push_back(axes[i][index[i]]);
      cases.push_back(make(values, ""));
      more = false;
      for (std::size_t i = axes.size(); i-- > 0;) {
        if (++index[i] < axes[i].size()) {
          more = true;
          break;
        }
        index[i] = 0;
      }
    }
  }
  std::mt19937_64 random(set.seed);
  for (long d = 0; d < set.draws; ++d) {
    const auto pick = [&](const PlantParameter& q, bool whole) {
      if (!q.given) return 0.0;
      if (!q.values.empty()) return q.values[std::uniform_int_distribution<std::size_t>(0, q.values.size() - 1)(random)];
      if (whole) return double(std::uniform_int_distribution<long>(std::lround(q.minimum), std::lround(q.maximum))(random));
      return std::uniform_real_distribution<double>(q.minimum, q.maximum)(random);
    };
    std::vector<double> values;
    for (const PlantParameter* q : parameters) values.push_back(pick(*q, q == &set.extra_latency_ticks));
    cases.push_back(make(values, "draw " + std::to_string(d + 1) + ": "));
  }
  return cases;
}

Robustness assess_robustness(const HInfinityDesign& d, const PlantSetSpecification& set) {
  Robustness r;
  const double period = 1.0 / d.parameters.sample_rate_hz;
  const int base_latency = d.parameters.requirements.io_latency_ticks;
  for (const PlantCase& c : expand_plant_set(set, d.parameters.plant_numerator, d.parameters.plant_denominator, period)) {
    PlantCaseResult result;
    result.plant = c;
    const StateSpace plant = realise(c.numerator, c.denominator);
    const int latency = base_latency + c.extra_latency_ticks;
    result.loop = assess_real_loop(plant, d.image, latency);
    result.violations = real_loop_violations(result.loop, d.parameters.requirements, plant);
    if (set.structure) {
      const auto stable_at = [&](double hz) {
        PartitionedStructure partition = thesis_table1(hz, set.physical_damping);
        if (c.specimen_stiffness > 0) partition.physical_stiffness = c.specimen_stiffness;  // the numerical part as designed
        return spectral_radius(discrete_rths_loop(partition, plant, d.image, period, latency).a) < 1;
      };
      std::vector<bool> stable;
      for (double hz : set.sweep_hz) stable.push_back(stable_at(hz));
      result.limit = stability_limit(set.sweep_hz, stable, stable_at);
    }
    r.cases.push_back(result);
  }
  // An unstable loop ranks below every stable one on each margin.
  const auto key = [](const PlantCaseResult& c, double value) { return c.loop.stable() ? value : -INFINITY; };
  const auto limit_of = [](const PlantCaseResult& c) { return c.limit.unstable_at_first ? 0.0 : c.limit.refined_hz; };
  for (std::size_t i = 0; i < r.cases.size(); ++i) {
    const PlantCaseResult& c = r.cases[i];
    const auto worse = [&](std::size_t& worst, const std::function<double(const PlantCaseResult&)>& figure) {
      if (figure(c) < figure(r.cases[worst])) worst = i;
    };
    worse(r.worst_gain_margin, [&](const PlantCaseResult& x) { return key(x, x.loop.margins.gain_margin_db); });
    worse(r.worst_phase_margin, [&](const PlantCaseResult& x) { return key(x, x.loop.margins.phase_margin_deg); });
    worse(r.worst_delay_margin, [&](const PlantCaseResult& x) { return key(x, x.loop.margins.delay_margin_s); });
    worse(r.worst_damping, [&](const PlantCaseResult& x) { return key(x, x.loop.lightest_mode.damping_ratio); });
    worse(r.worst_spectral_radius, [](const PlantCaseResult& x) { return -x.loop.spectral_radius; });
    if (set.structure) worse(r.worst_limit, limit_of);
    if (!c.loop.stable()) ++r.unstable;
    if (!c.violations.empty()) ++r.failing;
  }
  return r;
}

}  // namespace rths::host
