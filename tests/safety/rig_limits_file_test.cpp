// The "limits" section of a rig file: every field reaches CommandLimits, defaults are the
// documented ones, and bad input names the field.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "host-tools/config/config_error.hpp"
#include "host-tools/config/rig_file.hpp"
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

TEST(RigLimitsFile, ThesisRigLimitsArrive) {
  const CommandLimits limits = parse(thesis_rig_json()).firmware.limits;
  EXPECT_DOUBLE_EQ(limits.max_command, 1.8);
  EXPECT_DOUBLE_EQ(limits.max_force, 1500);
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
  json["limits"] = {{"max_command", 1.8}, {"max_command_step", 0.02}, {"max_displacement", 1.9}, {"max_force", 2100}};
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
  json["limits"]["safe_ramp_step"] = 0.05;  // faster than the rate limit
  EXPECT_NE(error_of(json).find("/limits/safe_ramp_step"), std::string::npos) << error_of(json);
}

}  // namespace
}  // namespace rths::safety_test
