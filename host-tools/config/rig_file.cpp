#include "host-tools/config/rig_file.hpp"

#include "host-tools/config/servo_hydraulic_fields.hpp"

#include <cmath>
#include <string>
#include <vector>

namespace rths::host {
namespace {

void parse_transfer_function(const JsonFields& fields, TransferFunction& plant) {
  fields.only({"model", "numerator", "denominator"});
  const std::vector<double> numerator = fields.numbers("numerator");
  const std::vector<double> denominator = fields.numbers("denominator");
  if (denominator.size() < 2 || denominator.size() > kMaxPlantOrder + 1)
    fields.fail(fields.field_path("denominator"), "needs 2 to " + std::to_string(kMaxPlantOrder + 1) + " coefficients");
  if (denominator[0] == 0.0) fields.fail(fields.field_path("denominator"), "leading coefficient must not be zero");
  if (numerator.empty() || numerator.size() + 3 > denominator.size() + 0)
    fields.fail(fields.field_path("numerator"),
                "the emulated actuator needs relative degree >= 3 (numerator degree <= denominator degree - 3)");
  plant = {};
  plant.numerator_degree = static_cast<int>(numerator.size()) - 1;
  plant.denominator_degree = static_cast<int>(denominator.size()) - 1;
  for (std::size_t i = 0; i < numerator.size(); ++i) plant.numerator[i] = numerator[i];
  for (std::size_t i = 0; i < denominator.size(); ++i) plant.denominator[i] = denominator[i];
  // Each coefficient may be finite and the model still not (a tiny denominator[0] overflows the
  // monic form): discretise it here, so the refusal names the field rather than the run.
  TransferFunctionActuator trial;
  if (trial.configure(plant, 1.0 / kTickRateHz) != Status::ok)
    fields.fail(fields.field_path("denominator"),
                "the model cannot be discretised at the tick rate (its coefficients overflow when normalised by "
                "denominator[0]; check their scale)");
}

ChannelCalibration calibration(const JsonFields& fields, const std::string& key) {
  const double units_per_volt = fields.number(key);
  if (units_per_volt == 0.0) fields.fail(fields.field_path(key), "calibration gain must not be zero");
  return {units_per_volt, 0.0};
}

// "limits": the safety supervisor's settings (docs/safety-concept.md). The four limits of the
// skeleton are required; the others are optional and default to off (CommandLimits).
void parse_limits(const JsonFields& limits, CommandLimits& out) {
  limits.only({"max_command", "max_command_step", "max_displacement", "max_force", "actuator_half_stroke",
               "actuator_force_capacity", "safe_position", "safe_ramp_step", "max_velocity", "max_tracking_error",
               "tracking_error_ticks", "max_command_deviation", "max_desired_displacement", "sensor_stuck_ticks", "sensor_stuck_travel",
               "max_displacement_noise", "max_force_noise", "adc_rail_margin_counts", "max_missed_ticks",
               "start_on_configure", "actions"});
  CommandLimits parsed{};
  parsed.max_command = limits.positive("max_command");
  parsed.max_command_step = limits.positive("max_command_step");
  parsed.max_displacement = limits.positive("max_displacement");
  parsed.max_force = limits.positive("max_force");
  // The soft limits must sit inside what the actuator can physically do.
  if (limits.has("actuator_half_stroke") && parsed.max_displacement >= limits.positive("actuator_half_stroke"))
    limits.fail(limits.field_path("max_displacement"), "must be inside actuator_half_stroke");
  if (limits.has("actuator_force_capacity") && parsed.max_force >= limits.positive("actuator_force_capacity"))
    limits.fail(limits.field_path("max_force"), "must be below actuator_force_capacity");
  parsed.safe_position = limits.number_or("safe_position", 0.0);
  if (std::abs(parsed.safe_position) > parsed.max_command)
    limits.fail(limits.field_path("safe_position"), "must be within +-max_command");
  parsed.safe_ramp_step = limits.has("safe_ramp_step") ? limits.positive("safe_ramp_step") : 0.0;
  if (parsed.safe_ramp_step > parsed.max_command_step)
    limits.fail(limits.field_path("safe_ramp_step"), "must not exceed max_command_step (the rate limit)");
  const auto optional_non_negative = [&limits](const std::string& key) {
    return limits.has(key) ? limits.non_negative(key) : 0.0;
  };
  const auto optional_count = [&limits](const std::string& key, long fallback, long minimum) {
    const long value = limits.integer_or(key, fallback);
    if (value < minimum || value > 1000000)
      limits.fail(limits.field_path(key), "must be " + std::to_string(minimum) + " to 1000000");
    return value;
  };
  parsed.max_velocity = optional_non_negative("max_velocity");
  parsed.max_tracking_error = optional_non_negative("max_tracking_error");
  parsed.tracking_error_ticks = static_cast<std::uint32_t>(optional_count("tracking_error_ticks", 1, 1));
  parsed.max_command_deviation = optional_non_negative("max_command_deviation");
  parsed.max_desired_displacement = optional_non_negative("max_desired_displacement");
  parsed.sensor_stuck_ticks = static_cast<std::uint32_t>(optional_count("sensor_stuck_ticks", 0, 0));
  parsed.sensor_stuck_travel = optional_non_negative("sensor_stuck_travel");
  parsed.max_displacement_noise = optional_non_negative("max_displacement_noise");
  parsed.max_force_noise = optional_non_negative("max_force_noise");
  parsed.adc_rail_margin_counts = static_cast<std::int32_t>(optional_count("adc_rail_margin_counts", 0, 0));
  parsed.max_missed_ticks = static_cast<std::uint32_t>(optional_count("max_missed_ticks", 0, 0));
  parsed.start_on_configure = limits.boolean_or("start_on_configure", true);
  if (limits.has("actions")) {
    const JsonFields actions = limits.object("actions");
    std::vector<std::string> known;
    for (int i = 1; i < kTripCauseCount; ++i) known.emplace_back(cause_name(static_cast<TripCause>(i)));
    actions.only(known);
    for (int i = 1; i < kTripCauseCount; ++i) {
      const std::string key = cause_name(static_cast<TripCause>(i));
      if (!actions.has(key)) continue;
      const std::string name = actions.text(key);
      bool found = false;
      for (int a = 0; a <= static_cast<int>(LimitAction::hydraulics_off); ++a) {
        if (name == action_name(static_cast<LimitAction>(a))) {
          parsed.action[i] = static_cast<LimitAction>(a);
          found = true;
        }
      }
      if (!found)
        actions.fail(actions.field_path(key),
                     "unknown action '" + name + "' (known: indicate, hold, ramp_to_safe, interlock, hydraulics_off)");
    }
    if (parsed.action[static_cast<int>(TripCause::emergency_stop)] < LimitAction::interlock)
      actions.fail(actions.field_path("emergency_stop"), "must be interlock or hydraulics_off");
  }
  out = parsed;
}

}  // namespace

Rig parse_rig(const JsonFields& fields) {
  fields.only({"name", "actuator", "specimen", "sensors", "limits"});
  Rig rig{};
  const JsonFields actuator = fields.object("actuator");
  const std::string model = actuator.text("model");
  if (model == "transfer_function") {
    rig.emulated.actuator_model = ActuatorModel::transfer_function;
    parse_transfer_function(actuator, rig.emulated.actuator);
  } else if (model == "servo_hydraulic") {
    rig.emulated.actuator_model = ActuatorModel::servo_hydraulic;
    parse_servo_hydraulic(actuator, rig.emulated.servo_hydraulic);
  } else {
    actuator.fail(actuator.field_path("model"),
                  "unknown actuator model '" + model + "' (known: transfer_function, servo_hydraulic)");
  }

  const JsonFields specimen = fields.object("specimen");
  specimen.only({"mass", "damping", "stiffness"});
  rig.emulated.specimen = {specimen.non_negative("mass"), specimen.non_negative("damping"),
                           specimen.non_negative("stiffness")};

  const JsonFields sensors = fields.object("sensors");
  sensors.only({"lvdt_units_per_volt", "load_cell_units_per_volt", "command_units_per_volt", "dac_bits",
                "lvdt_noise_rms", "load_cell_noise_rms", "noise_seed", "io_latency_ticks"});
  SensorModel& model_sensors = rig.emulated.sensors;
  model_sensors.displacement_sensor = calibration(sensors, "lvdt_units_per_volt");
  model_sensors.force_sensor = calibration(sensors, "load_cell_units_per_volt");
  model_sensors.command_input = calibration(sensors, "command_units_per_volt");
  const long dac_bits = sensors.integer("dac_bits");
  if (dac_bits != 16 && dac_bits != 18) sensors.fail(sensors.field_path("dac_bits"), "must be 16 or 18");
  model_sensors.dac_bits = static_cast<int>(dac_bits);
  model_sensors.displacement_noise_rms = sensors.non_negative("lvdt_noise_rms");
  model_sensors.force_noise_rms = sensors.non_negative("load_cell_noise_rms");
  const long seed = sensors.integer_or("noise_seed", 1);
  if (seed < 0) sensors.fail(sensors.field_path("noise_seed"), "must not be negative");
  model_sensors.noise_seed = static_cast<std::uint64_t>(seed);
  const long latency = sensors.integer_or("io_latency_ticks", 0);
  if (latency < 0 || latency > kMaxIoLatencyTicks)
    sensors.fail(sensors.field_path("io_latency_ticks"), "must be 0 to " + std::to_string(kMaxIoLatencyTicks));
  model_sensors.io_latency_ticks = static_cast<int>(latency);
  rig.emulated.period = 1.0 / kTickRateHz;

  rig.firmware.displacement_sensor = model_sensors.displacement_sensor;
  rig.firmware.force_sensor = model_sensors.force_sensor;
  rig.firmware.command_output = model_sensors.command_input;
  rig.firmware.dac_bits = model_sensors.dac_bits;

  const JsonFields limits = fields.object("limits");
  parse_limits(limits, rig.firmware.limits);
  const double stroke_full_scale = 10.0 * std::abs(model_sensors.displacement_sensor.units_per_volt);
  if (rig.firmware.limits.max_displacement >= stroke_full_scale)
    limits.fail(limits.field_path("max_displacement"),
                "must be inside the LVDT's full scale, 10 V x sensors/lvdt_units_per_volt = " + quoted_value(stroke_full_scale));
  const double command_full_scale = 10.0 * std::abs(model_sensors.command_input.units_per_volt);
  if (rig.firmware.limits.max_command > command_full_scale)
    limits.fail(limits.field_path("max_command"),
                "exceeds the DAC's full scale, 10 V x sensors/command_units_per_volt = " + quoted_value(command_full_scale));
  return rig;
}

Rig read_rig_file(const std::string& path) {
  const nlohmann::json json = read_json_file(path);
  return parse_rig(JsonFields(json, path, ""));
}

}  // namespace rths::host
