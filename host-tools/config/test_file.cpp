#include "host-tools/config/test_file.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "firmware/substructure/ground_motion_buffer.hpp"
#include "firmware/tick/rig_configuration.hpp"
#include "host-tools/config/relative_path.hpp"
#include "host-tools/design/coefficient_image_file.hpp"
#include "host-tools/design/design_file.hpp"
#include "host-tools/design/fixed_point_scaling.hpp"
#include "host-tools/design/linear_inverse_compensation.hpp"
#include "host-tools/design/model_based_feedforward_fields.hpp"
#include "host-tools/ground_motion/ground_motion_record.hpp"

namespace rths::host {
namespace {

// The ranges of the structure's fields, in the structure's units (those of the ground motion,
// "units"): wide enough for any lab structure, narrow enough that their products and quotients
// in the integrator stay far from overflow and underflow.
const Range kMassRange{1e-9, 1e9, "(force s^2 / length)"};
const Range kDampingRange{-1e12, 1e12, "(force s / length)"};
const Range kStiffnessRange{-1e12, 1e12, "(force / length)"};
// Below the tick's Nyquist frequency: faster than that the tick cannot integrate the structure.
Range frequency_range(std::uint32_t rate_hz) { return {0, rate_hz / 2.0, "Hz (below the tick's Nyquist)", true, true}; }

PartitionedStructure parse_structure(const JsonFields& fields, std::uint32_t rate_hz) {
  const Range kFrequencyRange = frequency_range(rate_hz);
  const std::string recipe = fields.text_or("recipe", "explicit");
  if (recipe == "thesis_table1") {
    fields.only({"recipe", "frequency_hz", "physical_damping", "integrator", "time_step"});
    const double frequency = fields.number_in("frequency_hz", kFrequencyRange);
    const PartitionedStructure s =
        thesis_table1(frequency, fields.number_in_or("physical_damping", kThesisPhysicalDamping, kDampingRange));
    // The recipe derives the numerical mass K / w^2 - Me: a low frequency makes it enormous.
    if (!(s.numerical_mass <= kMassRange.high) || !std::isfinite(s.numerical_damping))
      fields.fail(fields.field_path("frequency_hz"), "gives a numerical mass K / w^2 - Me of " + quoted_value(s.numerical_mass) +
                                                         ", outside " + kMassRange.text());
    return s;
  }
  if (recipe != "explicit")
    fields.fail(fields.field_path("recipe"), "unknown recipe '" + recipe + "' (known: thesis_table1, explicit, mdof)");
  fields.only({"recipe", "numerical_mass", "numerical_damping", "numerical_stiffness", "physical_mass",
               "physical_damping", "physical_stiffness", "integrator", "time_step"});
  PartitionedStructure s{};
  s.numerical_mass = fields.number_in("numerical_mass", kMassRange);
  s.numerical_damping = fields.number_in("numerical_damping", kDampingRange);
  s.numerical_stiffness = fields.number_in("numerical_stiffness", kStiffnessRange);
  s.physical_mass = fields.number_in("physical_mass", {0, kMassRange.high, kMassRange.unit});
  s.physical_damping = fields.number_in("physical_damping", kDampingRange);
  s.physical_stiffness = fields.number_in("physical_stiffness", kStiffnessRange);
  if (!(s.stiffness() > 0)) fields.fail(fields.field_path("physical_stiffness"), "total stiffness must be positive");
  s.reference_frequency_hz = std::sqrt(s.stiffness() / s.mass()) / (2.0 * M_PI);
  if (!kFrequencyRange.contains(s.reference_frequency_hz))
    fields.fail(fields.field_path("numerical_mass"),
                "the structure's natural frequency sqrt(K / M) / 2 pi is " + std::to_string(s.reference_frequency_hz) +
                    " Hz, outside " + kFrequencyRange.text() + " (the tick cannot integrate it)");
  return s;
}

// The structure is integrated at the tick's period: a file that states its time step must
// state that one.
void check_time_step(const JsonFields& fields, std::uint32_t rate_hz) {
  if (!fields.has("time_step")) return;
  const double step = fields.positive("time_step");
  const double period = 1.0 / double(rate_hz);
  if (std::abs(step - period) > 1e-9 * period)
    fields.fail(fields.field_path("time_step"), "must equal the tick period 1/sample_rate_hz = 1/" +
                                                    std::to_string(rate_hz) + " s, found " + std::to_string(step));
}

StructureConfiguration to_structure_configuration(const PartitionedStructure& s, const JsonFields& fields,
                                                  std::uint32_t rate_hz) {
  check_time_step(fields, rate_hz);
  const std::string integrator = fields.text_or("integrator", "chen_ricles");
  Integrator chosen = Integrator::chen_ricles;
  if (integrator == "newmark_average") {
    chosen = Integrator::newmark_average;
  } else if (integrator != "chen_ricles") {
    fields.fail(fields.field_path("integrator"), "unknown integrator '" + integrator + "' (known: chen_ricles, newmark_average)");
  }
  if (!(s.numerical_mass > 0))
    fields.fail(fields.field_path("numerical_mass"), "numerical mass must be positive (the explicit integrator needs it), found " +
                                        std::to_string(s.numerical_mass));
  return one_dof_structure(s, chosen, rate_hz);
}

CoefficientImage parse_controller(const JsonFields& fields, const std::string& test_file, std::uint32_t rate_hz,
                                  std::string& description) {
  if (fields.has("image")) {
    fields.only({"image"});
    const std::string path = relative_to(test_file, fields.text("image"));
    try {
      CoefficientImage image = read_coefficient_image(path);
      description = std::string(strategy_name(static_cast<TrackingStrategy>(image.strategy))) + " from " + path;
      return image;
    } catch (const std::exception& error) {
      fields.fail(fields.field_path("image"), error.what());
    }
  }
  if (fields.has("store")) {
    // The set a calibration node activated over CAN (rths node --store DIR; docs/can-upload.md):
    // the board's next run uses what was uploaded last.
    fields.only({"store"});
    const std::string path = relative_to(test_file, fields.text("store")) + "/active.img";
    try {
      CoefficientImage image = read_coefficient_image(path);
      description = std::string(strategy_name(static_cast<TrackingStrategy>(image.strategy))) + " from the store " + path;
      return image;
    } catch (const std::exception& error) {
      fields.fail(fields.field_path("store"), error.what());
    }
  }
  if (fields.has("design")) {
    // Designed on the spot from a design file (rths design), so a test always runs the design
    // its file describes; `rths design` writes the same image to disk for upload.
    fields.only({"design"});
    const std::string path = relative_to(test_file, fields.text("design"));
    const CoefficientImage image = design_from_file(path);
    description = std::string(strategy_name(static_cast<TrackingStrategy>(image.strategy))) + " designed from " + path;
    return image;
  }
  const std::string strategy = fields.text("strategy");
  if (strategy == "inner_loop_only") {
    fields.only({"strategy"});
    description = "inner_loop_only";
    return make_inner_loop_only_image(rate_hz);
  }
  if (strategy == "linear_inverse") {
    fields.only({"strategy", "alpha"});
    const double alpha = fields.number_in("alpha", {1, 1000, "(ticks of delay compensated)"});
    description = "linear_inverse (alpha = " + std::to_string(alpha) + ")";
    return make_linear_inverse_image(alpha, rate_hz);
  }
  if (strategy == "model_based_feedforward")
    return model_based_feedforward_from_json(fields, nullptr, nullptr, rate_hz, {}, description);
  fields.fail(fields.field_path("strategy"),
              "unknown strategy '" + strategy + "' (known here: inner_loop_only, linear_inverse, model_based_feedforward; or give \"design\" or \"image\")");
}

}  // namespace

TestSetup read_test_file(const std::string& path) { return parse_test(read_json_file(path), path); }

std::uint32_t ground_samples_used(const TestSetup& setup) {
  const std::uint64_t needed = std::uint64_t(setup.ticks) + 1;
  return static_cast<std::uint32_t>(std::min<std::uint64_t>(setup.ground_acceleration.size(), needed));
}

StructureConfiguration one_dof_structure(const PartitionedStructure& s, Integrator integrator, std::uint32_t rate_hz) {
  StructureConfiguration c{};
  c.dofs = 1;
  c.time_step = 1.0 / double(rate_hz);
  c.integrator = integrator;
  c.mass[0][0] = s.numerical_mass;
  c.damping[0][0] = s.numerical_damping;
  c.stiffness[0][0] = s.numerical_stiffness;
  c.earthquake_mass[0] = s.mass();
  c.physical_damping_estimate[0] = s.physical_damping;
  c.physical_stiffness_estimate[0] = s.physical_stiffness;
  c.reference_mode_frequency_hz = s.reference_frequency_hz;
  c.actuators = 1;
  c.actuator_dof[0] = 0;
  return c;
}

TestSetup parse_test(const nlohmann::json& json, const std::string& path) {
  const JsonFields fields(json, path, "");
  fields.only({"name", "structure", "controller", "controller_arithmetic", "ground_motion", "rig", "duration_s",
               "free_vibration_s"});
  TestSetup setup{};
  setup.file = path;
  setup.name = fields.text_or("name", std::filesystem::path(path).stem().string());

  if (fields.raw("rig").is_string()) {
    setup.rig = read_rig_file(relative_to(path, fields.text("rig")));
  } else {
    setup.rig = parse_rig(fields.object("rig"));
  }
  // The rig's tick rate: the structure's time step, the controller's design and the ground
  // motion's grid all follow it.
  const std::uint32_t rate_hz = setup.rig.firmware.tick_rate_hz;

  const JsonFields structure = fields.object("structure");
  if (structure.text_or("recipe", "explicit") == "mdof") {
    check_time_step(structure, rate_hz);
    setup.mdof = parse_mdof_partition(structure, rate_hz);
    setup.structure = setup.mdof->structure;
    const int a = setup.mdof->actuated_dof;
    PartitionedStructure& view = setup.partition;
    view.reference_frequency_hz = setup.mdof->mode_frequencies_hz.front();
    view.numerical_mass = setup.structure.mass[a][a];
    view.numerical_damping = setup.structure.damping[a][a];
    view.numerical_stiffness = setup.structure.stiffness[a][a];
    view.physical_mass = setup.mdof->specimen_mass;
    view.physical_damping = setup.mdof->specimen_damping;
    view.physical_stiffness = setup.mdof->specimen_stiffness;
  } else {
    setup.partition = parse_structure(structure, rate_hz);
    setup.structure = to_structure_configuration(setup.partition, structure, rate_hz);
  }

  const JsonFields controller = fields.object("controller");
  setup.coefficients = parse_controller(controller, path, rate_hz, setup.controller_description);
  // A set designed here gets its Q31 scaling for this rig's displacement range; a set from an
  // image file or a store keeps the scaling it was designed with (checked below for Q31 runs).
  const bool designed_here = !controller.has("image") && !controller.has("store");
  if (designed_here && (setup.coefficients.flags & kFlagFixedPointScaled)) {
    try {
      scale_for_fixed_point(setup.coefficients, setup.rig.fixed_point_displacement_range);
    } catch (const std::invalid_argument& error) {
      fields.fail("rig", std::string("sensors/fixed_point_displacement_range (") +
                             quoted_value(setup.rig.fixed_point_displacement_range) + " " + setup.rig.length_unit() +
                             ") cannot scale the controller: " + error.what());
    }
    seal_coefficient_image(setup.coefficients);
  }
  if (setup.coefficients.sample_rate_hz != rate_hz)
    fields.fail("controller", setup.controller_description + " is for " + std::to_string(setup.coefficients.sample_rate_hz) +
                                  " Hz, the rig's tick runs at " + std::to_string(rate_hz) +
                                  " Hz (sample_rate_hz of the design and of the rig file must agree)");
  // Which arithmetic the filter and controller run in: the image's (docs/target.md).
  const std::string arithmetic = fields.text_or("controller_arithmetic", "floating_point");
  if (arithmetic == "q31") {
    if (!(setup.coefficients.flags & kFlagFixedPointScaled))
      fields.fail(fields.field_path("controller_arithmetic"),
                  "the controller's coefficient set has no Q31 scaling (export it again with `rths design`)");
    // The Q31 inputs saturate at 2^(input exponent): a set scaled for a smaller range than this
    // rig's would clip displacements the supervisor lets through.
    const double saturates_at = std::ldexp(1.0, setup.coefficients.input_exponent[0]);
    if (saturates_at < setup.rig.fixed_point_displacement_range)
      fields.fail(fields.field_path("controller_arithmetic"),
                  "the controller's Q31 inputs saturate at +-" + quoted_value(saturates_at) + " " +
                      setup.rig.length_unit() + ", inside the rig's sensors/fixed_point_displacement_range (" +
                      quoted_value(setup.rig.fixed_point_displacement_range) + " " + setup.rig.length_unit() +
                      "): design the set for this rig");
    setup.controller_arithmetic = ControllerArithmetic::q31;
    setup.controller_description += " (Q31 controller and filter)";
  } else if (arithmetic != "floating_point") {
    fields.fail(fields.field_path("controller_arithmetic"), "must be \"floating_point\" or \"q31\", found '" + arithmetic + "'");
  }


  const JsonFields motion = fields.object("ground_motion");
  motion.only({"file", "time_step", "scale", "target_pga_g", "units"});
  setup.ground_motion_file = relative_to(path, motion.text("file"));
  GroundMotionRecord record;
  try {
    record = read_ground_motion(setup.ground_motion_file,
                                motion.number_in_or("time_step", 0.0, {kLeastTimeStep, kMostTimeStep, "s"}));
  } catch (const GroundMotionError& error) {
    motion.fail(motion.field_path("file"), error.what());
  }
  if (motion.has("scale") && motion.has("target_pga_g"))
    motion.fail(motion.field_path("target_pga_g"), "give either scale or target_pga_g, not both");
  // A factor on a record in g (a target PGA in g): beyond 100 g no structure or rig survives.
  if (motion.has("target_pga_g")) {
    try {
      setup.ground_motion_scale = factor_for_target_pga(record, motion.number_in("target_pga_g", {0, 100, "g", true}));
    } catch (const GroundMotionError& error) {
      motion.fail(motion.field_path("target_pga_g"), error.what());
    }
  } else {
    setup.ground_motion_scale = motion.number_in("scale", {0, 100, "(factor on the record)", true});
  }
  const std::string units = motion.text_or("units", "in/s^2");
  double units_per_g = 0;
  if (units == "in/s^2") {
    units_per_g = kStandardGravityInchesPerSecondSquared;
  } else if (units == "m/s^2") {
    units_per_g = kStandardGravityMetersPerSecondSquared;
  } else {
    motion.fail(motion.field_path("units"), "unknown units '" + units + "' (known: in/s^2, m/s^2)");
  }
  // A rig that states its units takes the ground motion in its own length unit.
  const std::string& length = setup.rig.units.length;
  if (!length.empty() && units != length + "/s^2")
    motion.fail(motion.field_path("units"), "is " + units + ", the rig's length unit is " + length + " (give " + length + "/s^2)");
  // The record on the tick grid must fit the tick's ground-motion buffer (checked again when it
  // is loaded); its length bounds the resampling before any allocation.
  const double record_seconds = record.time_step * double(record.samples.size() - 1);
  if (!(record_seconds < double(kMostTestSeconds)))
    motion.fail(motion.field_path("file"), "the record lasts " + std::to_string(record_seconds) + " s, longer than a test (" +
                                               std::to_string(kMostTestSeconds) + " s)");
  setup.ground_acceleration =
      scaled_samples(resample_linear(record, 1.0 / double(rate_hz)), units_per_g, setup.ground_motion_scale);

  const double record_duration = double(setup.ground_acceleration.size()) / double(rate_hz);
  // By default the record plus 8 s of free vibration, in which the stability verdict looks for
  // growth (host-tools/run/stability_verdict.hpp).
  if (fields.has("duration_s") && fields.has("free_vibration_s"))
    fields.fail(fields.field_path("free_vibration_s"), "give either duration_s or free_vibration_s, not both");
  const Range seconds{0, double(kMostTestSeconds), "s", true};
  const double duration =
      fields.has("duration_s")
          ? fields.number_in("duration_s", seconds)
          : record_duration + fields.number_in_or("free_vibration_s", 8.0, {0, double(kMostTestSeconds), "s"});
  if (!seconds.contains(duration))
    fields.fail(fields.field_path("free_vibration_s"),
                "the record and its free vibration last " + std::to_string(duration) + " s, outside " + seconds.text());
  setup.ticks = static_cast<std::uint32_t>(std::llround(duration * rate_hz));
  if (ground_samples_used(setup) > kMaxGroundMotionSamples)
    fields.fail(fields.has("duration_s") ? "duration_s" : "ground_motion",
                std::to_string(duration) + " s of the record at " + std::to_string(rate_hz) + " Hz needs " +
                    std::to_string(ground_samples_used(setup)) + " samples; the tick's buffer holds " +
                    std::to_string(kMaxGroundMotionSamples) + " (" +
                    std::to_string(double(kMaxGroundMotionSamples) / rate_hz) + " s at this rate): give a shorter duration_s");
  return setup;
}

}  // namespace rths::host
