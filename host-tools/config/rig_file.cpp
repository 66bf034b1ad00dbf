#include "host-tools/config/rig_file.hpp"

#include "host-tools/config/csi_actuator_fields.hpp"
#include "host-tools/config/servo_hydraulic_fields.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

namespace rths::host {
namespace {

void parse_transfer_function(const JsonFields& fields, std::uint32_t tick_rate_hz, TransferFunction& plant) {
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
  if (trial.configure(plant, 1.0 / double(tick_rate_hz)) != Status::ok)
    fields.fail(fields.field_path("denominator"),
                "the model cannot be discretised at the tick rate (its coefficients overflow when normalised by "
                "denominator[0]; check their scale)");
}

ChannelCalibration calibration(const JsonFields& fields, const std::string& key) {
  const double units_per_volt = fields.number(key);
  if (units_per_volt == 0.0) fields.fail(fields.field_path(key), "calibration gain must not be zero");
  return {units_per_volt, 0.0};
}

// Ticks for a window given in seconds, at `rate_hz`: the nearest whole tick. The one place the
// file's seconds become the firmware's tick counts.
std::uint32_t ticks_for(double seconds, std::uint32_t rate_hz) {
  return static_cast<std::uint32_t>(std::llround(seconds * double(rate_hz)));
}

// Fields that counted ticks or steps per tick before the tick rate was the rig's; a file that
// still has one is told the new name (a tick count would mean a different time at another rate).
void refuse_tick_counted_fields(const JsonFields& limits) {
  const char* const renamed[][2] = {{"max_command_step", "max_command_rate (units per second)"},
                                    {"safe_ramp_step", "safe_ramp_rate (units per second)"},
                                    {"tracking_error_ticks", "tracking_error_s (seconds)"},
                                    {"sensor_stuck_ticks", "sensor_stuck_s (seconds)"},
                                    {"max_missed_ticks", "max_missed_s (seconds)"}};
  for (const auto& pair : renamed)
    if (limits.has(pair[0]))
      limits.fail(limits.field_path(pair[0]),
                  std::string("counts ticks, and the tick rate is the rig's: give ") + pair[1] + " instead");
}

// "limits": the safety supervisor's settings (docs/safety-concept.md), with every window in
// seconds and every rate per second, converted here once for the rig's tick rate. The four
// limits of the skeleton are required; the others are optional and default to off
// (CommandLimits).
void parse_limits(const JsonFields& limits, std::uint32_t rate_hz, CommandLimits& out) {
  refuse_tick_counted_fields(limits);
  limits.only({"max_command", "max_command_rate", "max_displacement", "max_force", "actuator_half_stroke",
               "actuator_force_capacity", "safe_position", "safe_ramp_rate", "max_velocity", "velocity_window_s",
               "max_tracking_error", "tracking_error_s", "max_command_deviation", "max_desired_displacement",
               "sensor_stuck_s", "sensor_stuck_travel", "max_displacement_noise", "max_force_noise",
               "noise_average_s", "adc_rail_margin_counts", "max_missed_s", "start_on_configure", "actions"});
  const double period = 1.0 / double(rate_hz);
  CommandLimits parsed{};
  parsed.max_command = limits.positive("max_command");
  parsed.max_command_step = limits.positive("max_command_rate") / double(rate_hz);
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
  parsed.safe_ramp_step = limits.has("safe_ramp_rate") ? limits.positive("safe_ramp_rate") / double(rate_hz) : 0.0;
  if (parsed.safe_ramp_step > parsed.max_command_step)
    limits.fail(limits.field_path("safe_ramp_rate"), "must not exceed max_command_rate (the rate limit)");
  const auto optional_non_negative = [&limits](const std::string& key) {
    return limits.has(key) ? limits.non_negative(key) : 0.0;
  };
  const auto optional_count = [&limits](const std::string& key, long fallback, long minimum) {
    const long value = limits.integer_or(key, fallback);
    if (value < minimum || value > 1000000)
      limits.fail(limits.field_path(key), "must be " + std::to_string(minimum) + " to 1000000");
    return value;
  };
  // A window in seconds, as whole ticks of this rig: at least `minimum_ticks` of them.
  const auto window = [&limits, rate_hz, period](const std::string& key, double fallback_s, std::uint32_t minimum_ticks,
                                                 std::uint32_t maximum_ticks) {
    const double seconds = limits.has(key) ? limits.non_negative(key) : fallback_s;
    if (seconds > 1000.0) limits.fail(limits.field_path(key), "must be at most 1000 s");
    const std::uint32_t ticks = ticks_for(seconds, rate_hz);
    if (ticks < minimum_ticks || ticks > maximum_ticks)
      limits.fail(limits.field_path(key), "is " + std::to_string(ticks) + " ticks at " + std::to_string(rate_hz) +
                                              " Hz; must be " + std::to_string(minimum_ticks) + " to " +
                                              std::to_string(maximum_ticks) + " ticks (" +
                                              std::to_string(minimum_ticks * period) + " to " +
                                              std::to_string(maximum_ticks * period) + " s)");
    return ticks;
  };
  const std::uint32_t unbounded = 0xFFFFFFFFu;
  parsed.max_velocity = optional_non_negative("max_velocity");
  // 7.8 ms: long enough that LVDT noise does not read as velocity, short enough for a runaway.
  parsed.velocity_window_ticks = window("velocity_window_s", 1.0 / 128, 1, kMaxVelocityWindowTicks);
  parsed.max_tracking_error = optional_non_negative("max_tracking_error");
  parsed.tracking_error_ticks = window("tracking_error_s", period, 1, unbounded);
  parsed.max_command_deviation = optional_non_negative("max_command_deviation");
  parsed.max_desired_displacement = optional_non_negative("max_desired_displacement");
  parsed.sensor_stuck_ticks = limits.has("sensor_stuck_s") ? window("sensor_stuck_s", 0.0, 1, unbounded) : 0;
  parsed.sensor_stuck_travel = optional_non_negative("sensor_stuck_travel");
  parsed.max_displacement_noise = optional_non_negative("max_displacement_noise");
  parsed.max_force_noise = optional_non_negative("max_force_noise");
  parsed.noise_average_ticks = window("noise_average_s", 1.0 / 16, 1, unbounded);
  parsed.adc_rail_margin_counts = static_cast<std::int32_t>(optional_count("adc_rail_margin_counts", 0, 0));
  parsed.max_missed_ticks = window("max_missed_s", 0.0, 0, unbounded);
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

// "units": one of the consistent sets (F = m a holds in it without a factor).
RigUnits parse_units(const JsonFields& units) {
  units.only({"length", "force", "mass", "time"});
  const RigUnits u{units.text("length"), units.text("force"), units.text("mass"), units.text_or("time", "s")};
  const RigUnits known[] = {{"m", "N", "kg", "s"}, {"in", "lbf", "lbf s^2/in", "s"}};
  for (const RigUnits& k : known)
    if (u.length == k.length && u.force == k.force && u.mass == k.mass && u.time == k.time) return u;
  units.fail(units.field_path("length"), "'" + u.length + "', '" + u.force + "', '" + u.mass + "', '" + u.time +
                                             "' is not a consistent set (known: m N kg s; in lbf lbf s^2/in s)");
}

// "sensors.fixed_point_displacement_range" (the rig's length unit): what the Q31 controller's
// displacement inputs saturate at (docs/target.md, "Fixed-point build"). Every displacement
// the supervisor lets through must fit inside it, or the Q31 loop would clip what the float
// loop sees; the default keeps the thesis rig's +-4 in (twice its 2 in half stroke).
double fixed_point_displacement_range(const JsonFields& sensors, const JsonFields& limits, const CommandLimits& parsed,
                                      const std::string& unit) {
  const char* const key = "fixed_point_displacement_range";
  double largest_allowed = std::max(parsed.max_displacement, parsed.max_command);
  std::string largest_name = parsed.max_command > parsed.max_displacement ? "max_command" : "max_displacement";
  if (limits.has("max_desired_displacement") && limits.number("max_desired_displacement") > largest_allowed) {
    largest_allowed = limits.number("max_desired_displacement");
    largest_name = "max_desired_displacement";
  }
  if (!sensors.has(key))
    return limits.has("actuator_half_stroke") ? 2.0 * limits.positive("actuator_half_stroke") : 2.0 * largest_allowed;
  const double range = sensors.number(key);
  if (!std::isfinite(range) || !(range > 0))
    sensors.fail(sensors.field_path(key), "must be positive (a length in " + unit + ", the Q31 displacement range), found " +
                                              quoted_value(range));
  if (range < largest_allowed)
    sensors.fail(sensors.field_path(key), "must be at least limits/" + largest_name + " (" + quoted_value(largest_allowed) +
                                              " " + unit + "): the Q31 inputs would clip displacements the supervisor "
                                              "lets through; found " + quoted_value(range) + " " + unit);
  // The Q31 signals carry exponents -30..30 (firmware/signal/q31_format.hpp).
  if (range > std::ldexp(1.0, 30))
    sensors.fail(sensors.field_path(key), "must be at most 2^30 " + unit + ", found " + quoted_value(range));
  return range;
}

}  // namespace

Rig parse_rig(const JsonFields& fields) {
  fields.only({"name", "units", "sample_rate_hz", "actuator", "specimen", "sensors", "limits"});
  Rig rig{};
  // The tick rate is the rig's; a rig file that names none runs at the thesis's 1024 Hz.
  const long rate = fields.integer_or("sample_rate_hz", kThesisTickRateHz);
  if (rate < long(kMinTickRateHz) || rate > long(kMaxTickRateHz))
    fields.fail(fields.field_path("sample_rate_hz"), "must be " + std::to_string(kMinTickRateHz) + " to " +
                                                         std::to_string(kMaxTickRateHz) + " Hz, found " +
                                                         std::to_string(rate));
  rig.firmware.tick_rate_hz = static_cast<std::uint32_t>(rate);
  if (fields.has("units")) rig.units = parse_units(fields.object("units"));
  const JsonFields actuator = fields.object("actuator");
  const std::string model = actuator.text("model");
  if (model == "transfer_function") {
    rig.emulated.actuator_model = ActuatorModel::transfer_function;
    parse_transfer_function(actuator, rig.firmware.tick_rate_hz, rig.emulated.actuator);
  } else if (model == "servo_hydraulic") {
    rig.emulated.actuator_model = ActuatorModel::servo_hydraulic;
    parse_servo_hydraulic(actuator, rig.emulated.servo_hydraulic);
  } else if (model == "csi") {
    rig.emulated.actuator_model = ActuatorModel::csi;
    parse_csi_actuator(actuator, rig.emulated.csi);
  } else {
    actuator.fail(actuator.field_path("model"),
                  "unknown actuator model '" + model + "' (known: transfer_function, servo_hydraulic, csi)");
  }

  const JsonFields specimen = fields.object("specimen");
  specimen.only({"mass", "damping", "stiffness"});
  rig.emulated.specimen = {specimen.non_negative("mass"), specimen.non_negative("damping"),
                           specimen.non_negative("stiffness")};

  const JsonFields sensors = fields.object("sensors");
  sensors.only({"lvdt_units_per_volt", "load_cell_units_per_volt", "command_units_per_volt", "dac_bits",
                "dac_noise_shaping", "lvdt_noise_rms", "load_cell_noise_rms", "noise_seed", "io_latency_ticks",
                "fixed_point_displacement_range"});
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
  rig.emulated.period = 1.0 / double(rig.firmware.tick_rate_hz);

  rig.firmware.displacement_sensor = model_sensors.displacement_sensor;
  rig.firmware.force_sensor = model_sensors.force_sensor;
  rig.firmware.command_output = model_sensors.command_input;
  rig.firmware.dac_bits = model_sensors.dac_bits;
  // The firmware's, not the converter's: the emulated DAC converts whatever counts it is given.
  rig.firmware.dac_noise_shaping = sensors.boolean_or("dac_noise_shaping", false);

  const JsonFields limits = fields.object("limits");
  parse_limits(limits, rig.firmware.tick_rate_hz, rig.firmware.limits);
  const double stroke_full_scale = 10.0 * std::abs(model_sensors.displacement_sensor.units_per_volt);
  if (rig.firmware.limits.max_displacement >= stroke_full_scale)
    limits.fail(limits.field_path("max_displacement"),
                "must be inside the LVDT's full scale, 10 V x sensors/lvdt_units_per_volt = " + quoted_value(stroke_full_scale));
  const double command_full_scale = 10.0 * std::abs(model_sensors.command_input.units_per_volt);
  if (rig.firmware.limits.max_command > command_full_scale)
    limits.fail(limits.field_path("max_command"),
                "exceeds the DAC's full scale, 10 V x sensors/command_units_per_volt = " + quoted_value(command_full_scale));
  rig.fixed_point_displacement_range = fixed_point_displacement_range(sensors, limits, rig.firmware.limits, rig.length_unit());
  return rig;
}

Rig read_rig_file(const std::string& path) {
  const nlohmann::json json = read_json_file(path);
  return parse_rig(JsonFields(json, path, ""));
}

}  // namespace rths::host
