#include "host-tools/analysis/analysis_file.hpp"

#include <cmath>
#include <filesystem>

#include "host-tools/config/relative_path.hpp"
#include "host-tools/analysis/rig_plant.hpp"
#include "host-tools/config/test_file.hpp"
#include "host-tools/config/json_fields.hpp"
#include "host-tools/design/coefficient_image_file.hpp"
#include "host-tools/design/design_file.hpp"
#include "host-tools/design/linear_inverse_compensation.hpp"
#include "host-tools/design/model_based_feedforward_fields.hpp"
#include "host-tools/design/transfer_function_fields.hpp"

namespace rths::host {
namespace {

AnalysisStrategy parse_strategy(const JsonFields& f, const AnalysisSetup& setup) {
  AnalysisStrategy s;
  const std::string strategy = f.text("strategy");
  const std::string name = f.text_or("name", strategy);
  const auto rate = static_cast<std::uint32_t>(std::llround(setup.sample_rate_hz));
  if (strategy == "inner_loop_only") {
    f.only({"name", "strategy"});
    s.model = strategy_from_image(name, make_inner_loop_only_image(rate));
    s.description = "x_c = x_d";
  } else if (strategy == "linear_inverse") {
    f.only({"name", "strategy", "alpha"});
    const double alpha = f.number_in("alpha", {1, 1000, "(ticks of delay compensated)"});
    s.model = strategy_from_image(name, make_linear_inverse_image(alpha, rate));
    s.description = "alpha = " + std::to_string(alpha);
  } else if (strategy == "model_based_feedforward") {
    s.model = strategy_from_image(
        name, model_based_feedforward_from_json(f, &setup.plant_numerator, &setup.plant_denominator, rate, {"name"},
                                                s.description));
  } else if (strategy == "h_infinity") {
    f.only({"name", "strategy", "design", "image"});
    if (f.has("design") == f.has("image")) f.fail(f.field_path("design"), "give exactly one of design (a design file) or image");
    if (f.has("design")) {
      const std::string path = relative_to(setup.file, f.text("design"));
      s.design = design_h_infinity_from_file(path);
      s.model.name = name;
      s.model.image = s.design->image;
      s.model.continuous_controller = error_feedback_form(s.design->controller_continuous);
      s.model.continuous_filter = s.design->filter.continuous;
      s.description = "designed from " + path;
    } else {
      const std::string path = relative_to(setup.file, f.text("image"));
      CoefficientImage image;
      try {
        image = read_coefficient_image(path);
      } catch (const std::exception& e) {
        f.fail(f.field_path("image"), e.what());
      }
      s.model = strategy_from_image(name, image);
      s.description = "image " + path;
    }
  } else {
    f.fail(f.field_path("strategy"), "unknown strategy '" + strategy +
                                         "' (known: inner_loop_only, linear_inverse, model_based_feedforward, h_infinity)");
  }
  if (s.model.image.sample_rate_hz != rate)
    f.fail(f.field_path("strategy"), "the image's sample rate differs from sample_rate_hz");
  return s;
}

}  // namespace

MdofPartition AnalysisSetup::mdof_at(double value) const {
  return sweep_parameter == "frequency_scale" ? scaled_partition(*mdof, value, 1.0) : scaled_partition(*mdof, 1.0, value);
}

PartitionedStructure AnalysisSetup::structure_at(double hz) const {
  return sweep ? thesis_table1(hz, physical_damping) : explicit_structure;
}

AnalysisSetup read_analysis_file(const std::string& path) {
  nlohmann::json json;
  try {
    json = read_json_file(path);
  } catch (const nlohmann::json::exception& e) {  // e.g. a number that overflows to infinity
    throw ConfigError(path, "(file)", e.what());
  }
  const JsonFields fields(json, path, "");
  fields.only({"name", "comment", "sample_rate_hz", "plant", "structure", "sweep", "io_latency_ticks", "strategies",
               "transfer_plot_hz", "plots", "accuracy_test"});
  AnalysisSetup setup;
  setup.file = path;
  setup.name = fields.text_or("name", std::filesystem::path(path).stem().string());
  setup.sample_rate_hz = double(fields.integer_in_or("sample_rate_hz", 1024, 1, 1000000, "Hz"));
  const JsonFields plant = fields.object("plant");
  if (plant.has("rig")) {
    // The rig's own actuator (rig_plant.hpp): the physical model linearised, optionally with
    // its SC6000 P gain changed (a robustness study without a rig file per gain).
    plant.only({"rig", "proportional_gain", "comment"});
    const std::string rig_file = relative_to(path, plant.text("rig"));
    Rig rig;
    try {
      rig = read_rig_file(rig_file);
    } catch (const std::exception& e) {
      plant.fail(plant.field_path("rig"), e.what());
    }
    if (plant.has("proportional_gain")) {
      if (rig.emulated.actuator_model != ActuatorModel::servo_hydraulic)
        plant.fail(plant.field_path("proportional_gain"), "only for a rig whose actuator model is servo_hydraulic");
      rig.emulated.servo_hydraulic.proportional_gain = plant.positive("proportional_gain");
      setup.plant_proportional_gain = rig.emulated.servo_hydraulic.proportional_gain;
    }
    try {
      const PlantPolynomials polynomials = rig_plant(rig, rig_file);
      setup.plant_numerator = polynomials.numerator;
      setup.plant_denominator = polynomials.denominator;
    } catch (const std::runtime_error& e) {
      plant.fail(plant.field_path("rig"), e.what());
    }
    setup.plant_source = rig_file;
  } else {
    parse_transfer_function(plant, setup.plant_numerator, setup.plant_denominator);
  }
  if (degree(setup.plant_denominator) - degree(setup.plant_numerator) < 3)
    plant.fail(plant.field_path("numerator"), "the plant's relative degree must be at least 3 (the specimen force uses x_m'')");
  for (const auto& r : roots(setup.plant_denominator))
    if (!(r.real() < 0)) plant.fail(plant.field_path("denominator"), "the plant is unstable (pole at " + std::to_string(r.real()) + ")");
  setup.plant = realise(setup.plant_numerator, setup.plant_denominator);

  const JsonFields structure = fields.object("structure");
  const std::string recipe = structure.text_or("recipe", "explicit");
  if (recipe == "thesis_table1") {
    structure.only({"recipe", "physical_damping", "sweep_hz"});
    setup.sweep = true;
    setup.physical_damping = structure.number_or("physical_damping", kThesisPhysicalDamping);
    const JsonFields sweep = structure.object("sweep_hz");
    sweep.only({"from", "to", "points"});
    const Range hz{0, setup.sample_rate_hz / 2, "Hz (below Nyquist)", true, true};
    const double from = sweep.number_in("from", hz), to = sweep.number_in("to", hz);
    const long points = sweep.integer_in("points", 2, 2000);
    if (!(to > from)) sweep.fail(sweep.field_path("to"), "must exceed from");
    for (long i = 0; i < points; ++i) setup.sweep_hz.push_back(from + (to - from) * double(i) / double(points - 1));
    // Mn = K/w^2 - Me must stay positive for the explicit integrator.
    const PartitionedStructure last = thesis_table1(to, setup.physical_damping);
    if (!(last.numerical_mass > 0))
      sweep.fail(sweep.field_path("to"), "at " + std::to_string(to) + " Hz the numerical mass K/w^2 - Me is not positive");
  } else if (recipe == "mdof") {
    const long rate = std::lround(setup.sample_rate_hz);
    setup.mdof = parse_mdof_partition(structure, static_cast<std::uint32_t>(rate));
    const JsonFields sweep = fields.object("sweep");
    sweep.only({"parameter", "from", "to", "points"});
    setup.sweep_parameter = sweep.text("parameter");
    if (setup.sweep_parameter != "frequency_scale" && setup.sweep_parameter != "specimen_stiffness_ratio")
      sweep.fail(sweep.field_path("parameter"), "unknown parameter '" + setup.sweep_parameter +
                                                    "' (known: frequency_scale, specimen_stiffness_ratio)");
    const double from = sweep.positive("from"), to = sweep.positive("to");
    const long points = sweep.integer("points");
    if (!(to > from)) sweep.fail(sweep.field_path("to"), "must exceed from");
    if (points < 2 || points > 500) sweep.fail(sweep.field_path("points"), "must be 2..500");
    for (long i = 0; i < points; ++i) setup.sweep_values.push_back(from + (to - from) * double(i) / double(points - 1));
  } else if (recipe == "explicit") {
    structure.only({"recipe", "numerical_mass", "numerical_damping", "numerical_stiffness", "physical_mass", "physical_damping",
                    "physical_stiffness"});
    PartitionedStructure& s = setup.explicit_structure;
    s.numerical_mass = structure.positive("numerical_mass");
    s.numerical_damping = structure.number("numerical_damping");
    s.numerical_stiffness = structure.number("numerical_stiffness");
    s.physical_mass = structure.non_negative("physical_mass");
    s.physical_damping = structure.number("physical_damping");
    s.physical_stiffness = structure.number("physical_stiffness");
    if (!(s.stiffness() > 0)) structure.fail(structure.field_path("physical_stiffness"), "total stiffness must be positive");
    s.reference_frequency_hz = std::sqrt(s.stiffness() / s.mass()) / (2 * M_PI);
    setup.sweep_hz = {s.reference_frequency_hz};
  } else {
    structure.fail(structure.field_path("recipe"), "unknown recipe '" + recipe + "' (known: thesis_table1, explicit, mdof)");
  }
  if (!setup.mdof && fields.has("sweep")) fields.fail("sweep", "only for \"recipe\": \"mdof\" (thesis_table1 sweeps with sweep_hz)");
  setup.io_latency_ticks = static_cast<int>(fields.integer_in_or("io_latency_ticks", 0, 0, 8, "ticks"));
  setup.transfer_plot_hz =
      fields.number_in_or("transfer_plot_hz", 8.0, {0, setup.sample_rate_hz / 2, "Hz (below Nyquist)", true, true});
  setup.plots = fields.boolean_or("plots", true);
  if (fields.has("accuracy_test")) {
    if (setup.mdof)
      fields.fail(fields.field_path("accuracy_test"), "only for a 1-DOF structure (recipe thesis_table1 or explicit)");
    setup.accuracy_test_file = relative_to(path, fields.text("accuracy_test"));
    TestSetup test;
    try {
      test = read_test_file(setup.accuracy_test_file);
    } catch (const std::exception& e) {
      fields.fail(fields.field_path("accuracy_test"), e.what());
    }
    if (double(test.rate_hz()) != setup.sample_rate_hz)
      fields.fail(fields.field_path("accuracy_test"), "the test's tick rate (" + std::to_string(test.rate_hz()) +
                                                          " Hz) differs from sample_rate_hz");
    setup.accuracy_ground_acceleration = test.ground_acceleration;
    setup.accuracy_ticks = test.ticks;
  }

  const nlohmann::json& list = fields.raw("strategies");
  if (!list.is_array() || list.empty()) fields.fail(fields.field_path("strategies"), "must be a non-empty array");
  for (std::size_t i = 0; i < list.size(); ++i)
    setup.strategies.push_back(parse_strategy(JsonFields(list[i], path, fields.element_path("strategies", i)), setup));
  return setup;
}

}  // namespace rths::host
