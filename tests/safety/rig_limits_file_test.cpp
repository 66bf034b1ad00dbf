// The "limits" section of a rig file: every field reaches CommandLimits, defaults are the
// documented ones, and bad input names the field.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "host-tools/config/config_error.hpp"
#include "host-tools/config/rig_file.hpp"
#include "tests/safety/thesis_actuator.hpp"
#include "tests/safety/thesis_setup.hpp"

namespace rths::safety_test {
namespace {

nlohmann::json thesis_rig_json() { return host::read_json_file(source_path("examples/rigs/thesis-rig.json")); }

host::Rig parse(const nlohmann::json& json) { return host::parse_rig(host::JsonFields(json, "rig.json", "")); }

std::string error_of(const nlohmann::json& json) {
  try {
    parse(json);
  } catch (const host::ConfigError& error) {
    return error.what();
  }
  return "";
}

// The safety tests' actuator bounds (tests/safety/thesis_actuator.hpp) are the rig file's.
TEST(RigLimitsFile, ThesisActuatorIsTheRigFiles) {
  const nlohmann::json limits = thesis_rig_json().at("limits");
  EXPECT_EQ(limits.at("actuator_half_stroke").get<double>(), kThesisActuatorHalfStroke);
  EXPECT_EQ(limits.at("actuator_force_capacity").get<double>(), kThesisActuatorForceCapacity);
}

TEST(RigLimitsFile, ThesisRigLimitsArrive) {
  const CommandLimits limits = parse(thesis_rig_json()).firmware.limits;
  EXPECT_DOUBLE_EQ(limits.max_command, 1.8);
  EXPECT_DOUBLE_EQ(limits.max_force, 1500);
  // The file's 6.144 in/s and 2.048 in/s at 1024 Hz: the thesis's 0.006 and 0.002 in per tick.
  EXPECT_DOUBLE_EQ(limits.max_command_step, 0.006);
  EXPECT_DOUBLE_EQ(limits.max_command_deviation, 0.1);
  EXPECT_DOUBLE_EQ(limits.safe_ramp_step, 0.002);
  EXPECT_DOUBLE_EQ(limits.max_velocity, 20.0);
  EXPECT_EQ(limits.tracking_error_ticks, 32u);
  EXPECT_EQ(limits.sensor_stuck_ticks, 16u);
  EXPECT_DOUBLE_EQ(limits.sensor_stuck_travel, 0.002);
  EXPECT_EQ(limits.adc_rail_margin_counts, 16);
  EXPECT_TRUE(limits.start_on_configure);
  EXPECT_EQ(limits.action[int(TripCause::emergency_stop)], LimitAction::hydraulics_off);
  EXPECT_EQ(limits.action[int(TripCause::force_limit)], LimitAction::ramp_to_safe);
  EXPECT_EQ(SafetySupervisor::check(limits), Status::ok);
}

TEST(RigLimitsFile, OptionalFieldsDefaultToOff) {
  nlohmann::json json = thesis_rig_json();
  json["limits"] = {{"max_command", 1.8}, {"max_command_rate", 20.48}, {"max_displacement", 1.9}, {"max_force", 2100}};
  const CommandLimits limits = parse(json).firmware.limits;
  EXPECT_EQ(limits.max_velocity, 0.0);
  EXPECT_EQ(limits.max_tracking_error, 0.0);
  EXPECT_EQ(limits.max_command_deviation, 0.0);
  EXPECT_EQ(limits.sensor_stuck_ticks, 0u);
  EXPECT_EQ(limits.action[int(TripCause::stroke_limit)], CommandLimits{}.action[int(TripCause::stroke_limit)]);
}

TEST(RigLimitsFile, BadInputNamesTheField) {
  nlohmann::json json = thesis_rig_json();
  json["limits"]["actions"]["stroke_limit"] = "pray";
  EXPECT_NE(error_of(json).find("/limits/actions/stroke_limit"), std::string::npos) << error_of(json);
  json = thesis_rig_json();
  json["limits"]["actions"]["emergency_stop"] = "indicate";
  EXPECT_NE(error_of(json).find("/limits/actions/emergency_stop"), std::string::npos) << error_of(json);
  json = thesis_rig_json();
  json["limits"]["actions"]["stroke_limt"] = "hold";
  EXPECT_NE(error_of(json).find("stroke_limt"), std::string::npos) << error_of(json);
  json = thesis_rig_json();
  json["limits"]["max_force"] = 2300;  // above the 2200 lb capacity
  EXPECT_NE(error_of(json).find("/limits/max_force"), std::string::npos) << error_of(json);
  json = thesis_rig_json();
  json["limits"]["safe_ramp_rate"] = 51.2;  // faster than the rate limit
  EXPECT_NE(error_of(json).find("/limits/safe_ramp_rate"), std::string::npos) << error_of(json);
}

// The rate is the rig's, 512 to 8192 Hz: anything else is refused with the range named.
TEST(RigLimitsFile, TickRateOutOfRangeIsRefusedWithTheRange) {
  for (const long rate : {0L, 511L, 8193L, 100000L}) {
    nlohmann::json json = thesis_rig_json();
    json["sample_rate_hz"] = rate;
    const std::string error = error_of(json);
    EXPECT_NE(error.find("sample_rate_hz"), std::string::npos) << error;
    EXPECT_NE(error.find("512 to 8192 Hz"), std::string::npos) << error;
  }
  nlohmann::json json = thesis_rig_json();
  json["sample_rate_hz"] = 4096.5;
  EXPECT_NE(error_of(json).find("sample_rate_hz"), std::string::npos) << error_of(json);
  for (const long rate : {512L, 8192L}) {
    json["sample_rate_hz"] = rate;
    EXPECT_EQ(parse(json).firmware.tick_rate_hz, std::uint32_t(rate));
  }
}

// Windows and rates are converted once, for the rig's rate: the same seconds are more ticks
// at a faster rate, the same rate per second a smaller step per tick.
TEST(RigLimitsFile, SecondsBecomeTicksOfTheRigsRate) {
  nlohmann::json json = thesis_rig_json();
  for (const std::uint32_t rate : {1024u, 2048u, 4096u, 8192u}) {
    json["sample_rate_hz"] = rate;
    const CommandLimits limits = parse(json).firmware.limits;
    const double scale = rate / 1024.0;
    EXPECT_EQ(limits.tracking_error_ticks, std::uint32_t(32 * scale)) << rate;
    EXPECT_EQ(limits.sensor_stuck_ticks, std::uint32_t(16 * scale)) << rate;
    EXPECT_EQ(limits.velocity_window_ticks, std::uint32_t(8 * scale)) << rate;
    EXPECT_EQ(limits.noise_average_ticks, std::uint32_t(64 * scale)) << rate;
    EXPECT_DOUBLE_EQ(limits.max_command_step, 0.006 / scale) << rate;
    EXPECT_DOUBLE_EQ(limits.safe_ramp_step, 0.002 / scale) << rate;
  }
}

// A field that counted ticks is refused with its new name in seconds or per second.
TEST(RigLimitsFile, TickCountedFieldsAreRefusedWithTheirNewName) {
  const char* const old_fields[][2] = {{"max_command_step", "max_command_rate"}, {"safe_ramp_step", "safe_ramp_rate"},
                                       {"tracking_error_ticks", "tracking_error_s"}, {"sensor_stuck_ticks", "sensor_stuck_s"},
                                       {"max_missed_ticks", "max_missed_s"}};
  for (const auto& pair : old_fields) {
    nlohmann::json json = thesis_rig_json();
    json["limits"][pair[0]] = 1;
    const std::string error = error_of(json);
    EXPECT_NE(error.find(std::string("/limits/") + pair[0]), std::string::npos) << error;
    EXPECT_NE(error.find(pair[1]), std::string::npos) << error;
  }
  nlohmann::json json = thesis_rig_json();
  json["limits"]["velocity_window_s"] = 0.1;  // 102 ticks: more than the 64 the window holds
  EXPECT_NE(error_of(json).find("/limits/velocity_window_s"), std::string::npos) << error_of(json);
}

}  // namespace
}  // namespace rths::safety_test
