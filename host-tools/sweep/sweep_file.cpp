#include "host-tools/sweep/sweep_file.hpp"

#include <cmath>
#include <filesystem>
#include <random>

#include "host-tools/config/json_fields.hpp"
#include "host-tools/config/relative_path.hpp"
#include "host-tools/design/design_file.hpp"
#include "host-tools/design/plant_set.hpp"
#include "firmware/tick/rig_configuration.hpp"

namespace rths::host {
namespace {

// Absolute, because a sweep's cases are parsed as if written in the base test's folder.
std::string absolute_from(const std::string& base_file, const std::string& path) {
  return std::filesystem::absolute(relative_to(base_file, path)).lexically_normal().string();
}

// Makes every file reference in a test (or in a value that replaces part of one) absolute,
// relative to the file it was written in.
void absolutise_paths(nlohmann::json& json, const std::string& written_in) {
  if (json.is_object()) {
    for (auto it = json.begin(); it != json.end(); ++it) {
      const std::string& key = it.key();
      if ((key == "file" || key == "image" || key == "design" || key == "store") && it->is_string()) {
        *it = absolute_from(written_in, it->get<std::string>());
      } else {
        absolutise_paths(*it, written_in);
      }
    }
  } else if (json.is_array()) {
    for (auto& item : json) absolutise_paths(item, written_in);
  }
}

void set_at_path(nlohmann::json& json, const std::string& path, const nlohmann::json& value) {
  nlohmann::json* node = &json;
  std::size_t begin = 0;
  while (true) {
    const std::size_t dot = path.find('.', begin);
    const std::string key = path.substr(begin, dot == std::string::npos ? std::string::npos : dot - begin);
    if (dot == std::string::npos) {
      (*node)[key] = value;
      return;
    }
    node = &(*node)[key];
    begin = dot + 1;
  }
}

std::string label_of(const nlohmann::json& value) {
  if (value.is_string()) return value.get<std::string>();
  return value.dump();
}

constexpr long kMaxDraws = 100000;

MonteCarloPlan read_monte_carlo(const JsonFields& f) {
  f.only({"draws", "seed", "parameters", "comment"});
  MonteCarloPlan plan;
  const nlohmann::json& draws = f.raw("draws");
  if (!draws.is_number() || !(draws.get<double>() >= 1 && draws.get<double>() <= kMaxDraws) ||
      draws.get<double>() != std::floor(draws.get<double>()))
    f.fail(f.field_path("draws"), "must be a whole number 1.." + std::to_string(kMaxDraws) + ", found " + draws.dump());
  plan.draws = static_cast<long>(draws.get<double>());
  if (f.has("seed")) {
    const long seed = f.integer("seed");
    if (seed < 0) f.fail(f.field_path("seed"), "must not be negative");
    plan.seed = static_cast<std::uint64_t>(seed);
  }
  const nlohmann::json& list = f.raw("parameters");
  if (!list.is_array() || list.empty()) f.fail(f.field_path("parameters"), "must be a non-empty array of parameters to draw");
  for (std::size_t i = 0; i < list.size(); ++i) {
    const JsonFields p(list[i], f.file(), f.element_path("parameters", i));
    p.only({"path", "name", "min", "max", "mean", "std", "values", "integer"});
    MonteCarloParameter q;
    q.path = p.text("path");
    if (q.path.empty()) p.fail(p.field_path("path"), "is empty");
    q.name = p.text_or("name", q.path);
    const bool range = p.has("min") || p.has("max"), normal = p.has("mean") || p.has("std"), values = p.has("values");
    if (int(range) + int(normal) + int(values) != 1)
      p.fail(p.field_path("min"), "give exactly one of min and max (uniform), mean and std (normal), or values");
    if (range) {
      q.kind = MonteCarloParameter::Kind::uniform;
      q.minimum = p.number("min");
      q.maximum = p.number("max");
      if (q.minimum > q.maximum) p.fail(p.field_path("min"), "exceeds max (" + std::to_string(q.minimum) + " > " + std::to_string(q.maximum) + ")");
    } else if (normal) {
      q.kind = MonteCarloParameter::Kind::normal;
      q.mean = p.number("mean");
      q.deviation = p.non_negative("std");
    } else {
      q.kind = MonteCarloParameter::Kind::values;
      const nlohmann::json& v = p.raw("values");
      if (!v.is_array() || v.empty()) p.fail(p.field_path("values"), "must be a non-empty array");
      for (const auto& value : v) q.values.push_back(value);
    }
    q.integer = p.boolean_or("integer", false);
    plan.parameters.push_back(q);
  }
  std::mt19937_64 random(plan.seed);
  for (long d = 0; d < plan.draws; ++d) {
    std::vector<nlohmann::json> row;
    for (std::size_t i = 0; i < plan.parameters.size(); ++i) {
      const MonteCarloParameter& q = plan.parameters[i];
      double value = 0;
      if (q.kind == MonteCarloParameter::Kind::values) {
        row.push_back(q.values[std::uniform_int_distribution<std::size_t>(0, q.values.size() - 1)(random)]);
        continue;
      }
      value = q.kind == MonteCarloParameter::Kind::uniform ? std::uniform_real_distribution<double>(q.minimum, q.maximum)(random)
                                                          : std::normal_distribution<double>(q.mean, q.deviation)(random);
      row.push_back(q.integer ? nlohmann::json(std::lround(value)) : nlohmann::json(value));
    }
    plan.drawn.push_back(row);
  }
  return plan;
}

// The plant-set axis: one case per plant of the set, each the base rig with that plant.
SweepAxis plant_set_axis(const JsonFields& fields, const SweepPlan& plan, const std::string& path) {
  PlantSetSpecification set;
  std::string origin = "/plant_set";
  if (fields.raw("plant_set").is_string()) {
    const std::string design = absolute_from(path, fields.text("plant_set"));
    set = read_plant_set(design);
    if (!set.given) fields.fail(fields.field_path("plant_set"), "'" + design + "' has no plant_set");
  } else {
    set = parse_plant_set(fields.object("plant_set"));
  }
  const nlohmann::json& rig = plan.base_test.contains("rig") ? plan.base_test["rig"] : nlohmann::json();
  const bool transfer_function = rig.is_object() && rig.contains("actuator") && rig["actuator"].is_object() &&
                                 rig["actuator"].value("model", "") == "transfer_function";
  if (!transfer_function)
    fields.fail(fields.field_path("plant_set"), "needs the base test's rig actuator as a transfer function "
                                                "(\"model\": \"transfer_function\"): it is the set's nominal plant");
  const JsonFields actuator(rig["actuator"], plan.base_test_file, "/rig/actuator");
  const Polynomial numerator = actuator.numbers("numerator"), denominator = actuator.numbers("denominator");
  const double rate = rig.contains("sample_rate_hz") && rig["sample_rate_hz"].is_number() ? rig["sample_rate_hz"].get<double>()
                                                                                           : double(kThesisTickRateHz);
  const long base_latency = rig.contains("sensors") && rig["sensors"].is_object() ? rig["sensors"].value("io_latency_ticks", 0L) : 0L;
  SweepAxis axis;
  axis.name = "plant (case)";
  axis.path = "rig";
  axis.origin = origin;
  std::size_t number = 0;
  for (const PlantCase& c : expand_plant_set(set, numerator, denominator, 1.0 / rate)) {
    nlohmann::json rig_case = rig;
    rig_case["actuator"]["numerator"] = c.numerator;
    rig_case["actuator"]["denominator"] = c.denominator;
    rig_case["sensors"]["io_latency_ticks"] = base_latency + c.extra_latency_ticks;
    if (c.specimen_stiffness > 0) rig_case["specimen"]["stiffness"] = c.specimen_stiffness;
    axis.values.push_back(rig_case);
    axis.labels.push_back(std::to_string(++number));
    axis.descriptions.push_back(c.name);
  }
  return axis;
}

}  // namespace

SweepPlan read_sweep_file(const std::string& path) {
  const nlohmann::json json = read_json_file(path);
  const JsonFields fields(json, path, "");
  fields.only({"name", "base_test", "set", "axes", "intensity", "monte_carlo", "plant_set", "noise_free_companion"});
  SweepPlan plan;
  plan.file = path;
  plan.name = fields.text_or("name", std::filesystem::path(path).stem().string());
  plan.base_test_file = absolute_from(path, fields.text("base_test"));
  plan.base_test = read_json_file(plan.base_test_file);
  if (!plan.base_test.is_object()) fields.fail(fields.field_path("base_test"), "the base test is not a JSON object");
  absolutise_paths(plan.base_test, plan.base_test_file);
  // Inline the rig so that a sweep can vary its fields.
  if (plan.base_test.contains("rig") && plan.base_test["rig"].is_string()) {
    const std::string rig_file = absolute_from(plan.base_test_file, plan.base_test["rig"].get<std::string>());
    plan.base_test["rig"] = read_json_file(rig_file);
    absolutise_paths(plan.base_test["rig"], rig_file);
  }
  if (fields.has("set")) {
    // Fixed settings applied to every case, e.g. a limit that the whole sweep needs changed.
    const nlohmann::json& settings = fields.raw("set");
    if (!settings.is_object()) fields.fail(fields.field_path("set"), "must be an object of \"dotted.path\": value");
    for (auto it = settings.begin(); it != settings.end(); ++it) {
      nlohmann::json value = it.value();
      absolutise_paths(value, path);
      set_at_path(plan.base_test, it.key(), value);
      plan.settings[it.key()] = value;
    }
  }
  if (fields.has("monte_carlo") && (fields.has("axes") || fields.has("plant_set")))
    fields.fail("monte_carlo", "give monte_carlo alone (not with axes or plant_set)");
  if (!fields.has("monte_carlo") && !fields.has("axes") && !fields.has("plant_set"))
    fields.fail("axes", "give axes, monte_carlo or plant_set");
  SweepAxis plants;
  if (fields.has("plant_set")) plants = plant_set_axis(fields, plan, path);
  if (fields.has("monte_carlo")) {
    plan.monte_carlo = true;
    plan.draws = read_monte_carlo(fields.object("monte_carlo"));
    SweepAxis axis;
    axis.name = "draw";
    for (long i = 0; i < plan.draws.draws; ++i) {
      axis.values.push_back(i);
      axis.labels.push_back(std::to_string(i + 1));
    }
    plan.axes.push_back(axis);
    return plan;
  }
  if (!fields.has("axes")) {
    plan.axes.push_back(plants);
    return plan;
  }
  const nlohmann::json& axes = fields.raw("axes");
  const std::size_t most = fields.has("plant_set") ? 1 : 2;
  if (!axes.is_array() || axes.empty() || axes.size() > most)
    fields.fail(fields.field_path("axes"), fields.has("plant_set") ? "must be an array of one axis (the plant set is the other)"
                                                                   : "must be an array of one or two axes");
  for (std::size_t a = 0; a < axes.size(); ++a) {
    const JsonFields axis_fields(axes[a], path, fields.element_path("axes", a));
    axis_fields.only({"name", "path", "values", "labels"});
    SweepAxis axis;
    axis.path = axis_fields.text("path");
    axis.name = axis_fields.text_or("name", axis.path);
    const nlohmann::json& values = axis_fields.raw("values");
    if (!values.is_array() || values.empty()) axis_fields.fail(axis_fields.field_path("values"), "must be a non-empty array");
    for (const auto& value : values) {
      nlohmann::json copy = value;
      absolutise_paths(copy, path);
      axis.values.push_back(copy);
    }
    if (axis_fields.has("labels")) {
      const nlohmann::json& labels = axis_fields.raw("labels");
      if (!labels.is_array() || labels.size() != values.size())
        axis_fields.fail(axis_fields.field_path("labels"), "must be an array with one label per value");
      for (const auto& label : labels) {
        if (!label.is_string()) axis_fields.fail(axis_fields.field_path("labels"), "labels must be strings");
        axis.labels.push_back(label.get<std::string>());
      }
    } else {
      for (const auto& value : values) axis.labels.push_back(label_of(value));
    }
    plan.axes.push_back(axis);
  }
  if (plan.axes.size() == 2 && plan.axes[0].path == plan.axes[1].path)
    fields.fail("/axes/1/path", "both axes set the same field");
  if (fields.has("plant_set")) {
    // The plants are the series; the axis given is the x axis. It is applied after the plant
    // (which sets the whole rig), so an axis inside the rig is not undone by it.
    if (plan.axes[0].path == "rig") fields.fail("/axes/0/path", "the plant set sets the rig already");
    plants.labels = plants.descriptions;
    plan.axes.push_back(plants);
  }
  if (fields.has("intensity")) {
    const JsonFields intensity = fields.object("intensity");
    intensity.only({"reference_peak_force", "max_scale"});
    plan.reference_peak_force = intensity.number_in("reference_peak_force", {0, 1e12, "(force units)", true});
    plan.max_scale = intensity.number_in_or("max_scale", 1.0, {0, 100, "(factor on the record)", true});
  }
  plan.noise_free_companion = fields.boolean_or("noise_free_companion", false);
  if (plan.noise_free_companion && plan.monte_carlo)
    fields.fail(fields.field_path("noise_free_companion"), "only for a matrix sweep (\"axes\"), not a Monte Carlo one");
  // Every case must be a valid test before any runs: checked by the caller, which parses each.
  return plan;
}

nlohmann::json sweep_case(const SweepPlan& plan, const std::vector<std::size_t>& indices) {
  nlohmann::json test = plan.base_test;
  if (plan.monte_carlo) {
    const std::vector<nlohmann::json>& row = plan.draws.drawn[indices[0]];
    std::string name = plan.name + ", draw " + std::to_string(indices[0] + 1);
    for (std::size_t i = 0; i < row.size(); ++i) {
      set_at_path(test, plan.draws.parameters[i].path, row[i]);
      name += ", " + plan.draws.parameters[i].name + " = " + label_of(row[i]);
    }
    test["name"] = name;
    return test;
  }
  // A plant-set axis sets the whole rig: first, so that another axis inside the rig stays set.
  for (std::size_t a = 0; a < plan.axes.size(); ++a)
    if (plan.axes[a].path == "rig") set_at_path(test, plan.axes[a].path, plan.axes[a].values[indices[a]]);
  for (std::size_t a = 0; a < plan.axes.size(); ++a)
    if (plan.axes[a].path != "rig") set_at_path(test, plan.axes[a].path, plan.axes[a].values[indices[a]]);
  std::string name = plan.name;
  for (std::size_t a = 0; a < plan.axes.size(); ++a) name += ", " + plan.axes[a].name + " = " + plan.axes[a].labels[indices[a]];
  test["name"] = name;
  return test;
}

TestSetup parse_sweep_case(const SweepPlan& plan, const std::vector<std::size_t>& indices) {
  const nlohmann::json test = sweep_case(plan, indices);
  const std::string name = test["name"].get<std::string>();
  try {
    return parse_test(test, plan.base_test_file);
  } catch (const ConfigError& error) {
    const auto sets = [&error](const std::string& dotted_path) {
      const std::string pointer = as_json_pointer(dotted_path);
      return error.field() == pointer || error.field().rfind(pointer + "/", 0) == 0;
    };
    for (std::size_t a = 0; a < plan.axes.size(); ++a)
      if (sets(plan.axes[a].path) && plan.axes[a].path != "rig")
        throw ConfigError(plan.file, "/axes/" + std::to_string(a) + "/values/" + std::to_string(indices[a]),
                          "case '" + name + "': " + error.what());
    for (std::size_t a = 0; a < plan.axes.size(); ++a)
      if (!plan.axes[a].origin.empty() && sets(plan.axes[a].path))
        throw ConfigError(plan.file, plan.axes[a].origin, "case '" + name + "': " + error.what());
    for (auto it = plan.settings.begin(); it != plan.settings.end(); ++it)
      if (sets(it.key())) throw ConfigError(plan.file, "/set/" + JsonFields::pointer_token(it.key()), "case '" + name + "': " + error.what());
    throw ConfigError(plan.file, "(case '" + name + "')", error.what());
  } catch (const std::exception& error) {  // a design or a record of the case that failed
    throw ConfigError(plan.file, "(case '" + name + "')", error.what());
  }
}

}  // namespace rths::host
