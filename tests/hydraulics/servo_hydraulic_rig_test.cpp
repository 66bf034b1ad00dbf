// The physical actuator as a rig chooses it: the rig file's "servo_hydraulic" model (fields,
// defaults, errors that name the field) and EmulatedRig's dispatch to it, up to a whole RTHS
// run against the transfer-function rig.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "host-tools/run/rths_test_run.hpp"
#include "bsp/host-emu/lockstep_emulation.hpp"
#include "host-tools/config/config_error.hpp"
#include "host-tools/config/rig_file.hpp"
#include "host-tools/config/test_file.hpp"

namespace rths {
namespace {

const char* const kPhysicalRig = RTHS_SOURCE_DIR "/examples/rigs/thesis-rig-physical.json";
const char* const kTransferFunctionRig = RTHS_SOURCE_DIR "/examples/rigs/thesis-rig.json";

nlohmann::json physical_rig_json() { return host::read_json_file(kPhysicalRig); }

host::Rig parse(const nlohmann::json& json) { return host::parse_rig(host::JsonFields(json, "rig.json", "/rig")); }

// The field path of the error parsing `json` reports (empty: no error).
std::string error_field(const nlohmann::json& json, std::string* message = nullptr) {
  try {
    parse(json);
  } catch (const host::ConfigError& error) {
    if (message != nullptr) *message = error.what();
    return error.field();
  }
  return "";
}

TEST(ServoHydraulicRigFile, ExampleRigIsTheCalibratedThesisRig) {
  const host::Rig rig = host::read_rig_file(kPhysicalRig);
  ASSERT_EQ(rig.emulated.actuator_model, ActuatorModel::servo_hydraulic);
  const ServoHydraulicParameters& read = rig.emulated.servo_hydraulic;
  const ServoHydraulicParameters thesis = thesis_servo_hydraulic_parameters();
  EXPECT_EQ(read.proportional_gain, 3.0);
  EXPECT_EQ(read.valve_natural_frequency_hz, thesis.valve_natural_frequency_hz);
  EXPECT_EQ(read.valve_rated_flow, thesis.valve_rated_flow);
  EXPECT_EQ(read.supply_pressure, 2800.0);
  EXPECT_DOUBLE_EQ(read.piston_area, thesis.piston_area);
  EXPECT_EQ(read.leakage_coefficient, thesis.leakage_coefficient);
  EXPECT_NEAR(read.piston_mass, thesis.piston_mass, 1e-15);
  EXPECT_EQ(read.friction, thesis.friction);
  EXPECT_EQ(read.substeps, thesis.substeps);
}

TEST(ServoHydraulicRigFile, FieldsLeftOutKeepTheThesisValues) {
  nlohmann::json json = physical_rig_json();
  json["actuator"] = {{"model", "servo_hydraulic"}, {"proportional_gain", 2.5}, {"integral_gain", 4.0}};
  const ServoHydraulicParameters read = parse(json).emulated.servo_hydraulic;
  const ServoHydraulicParameters thesis = thesis_servo_hydraulic_parameters();
  EXPECT_EQ(read.proportional_gain, 2.5);
  EXPECT_EQ(read.integral_gain, 4.0);
  EXPECT_EQ(read.derivative_gain, thesis.derivative_gain);
  EXPECT_EQ(read.bulk_modulus, thesis.bulk_modulus);
  EXPECT_EQ(read.dead_volume, thesis.dead_volume);
  EXPECT_EQ(read.return_pressure, thesis.return_pressure);
}

TEST(ServoHydraulicRigFile, EachBadFieldIsNamed) {
  struct Case {
    const char* key;
    nlohmann::json value;
    const char* words;  // expected in the message
  };
  const Case cases[] = {
      {"proportional_gian", 3.0, "unknown field"},
      {"proportional_gain", 0.0, "positive"},
      {"integral_gain", -1.0, "negative"},
      {"valve_damping_ratio", 0.0, "positive"},
      {"valve_natural_frequency_hz", "fast", "number"},
      {"return_pressure", 2800.0, "above the return"},
      {"bulk_modulus", -1e5, "positive"},
      {"substeps", 0, "sub-steps"},
      {"substeps", 1000, "sub-steps"},
      {"substeps", 2.5, "whole number"},
      {"friction", -3.0, "negative"},
  };
  for (const Case& c : cases) {
    nlohmann::json json = physical_rig_json();
    json["actuator"][c.key] = c.value;
    std::string message;
    EXPECT_EQ(error_field(json, &message), std::string("/rig/actuator/") + c.key) << message;
    EXPECT_NE(message.find(c.words), std::string::npos) << message;
  }
  nlohmann::json json = physical_rig_json();
  json["actuator"]["model"] = "servo_hydralic";
  std::string message;
  EXPECT_EQ(error_field(json, &message), "/rig/actuator/model");
  EXPECT_NE(message.find("servo_hydraulic"), std::string::npos) << message;  // lists the known models
}

TEST(ServoHydraulicRigFile, TransferFunctionRigStillChoosesTheTransferFunction) {
  EXPECT_EQ(host::read_rig_file(kTransferFunctionRig).emulated.actuator_model, ActuatorModel::transfer_function);
}

TEST(ServoHydraulicEmulatedRig, RigDispatchesToThePhysicalModelBitForBit) {
  const host::Rig rig = host::read_rig_file(kPhysicalRig);
  EmulatedRig emulated;
  ASSERT_EQ(emulated.configure(rig.emulated), Status::ok);
  ServoHydraulicActuator alone;
  ASSERT_EQ(alone.configure(rig.emulated.servo_hydraulic, rig.emulated.specimen, rig.emulated.period), Status::ok);
  for (int k = 0; k < 300; ++k) {
    const std::int32_t counts = static_cast<std::int32_t>(2000.0 * std::sin(0.05 * k));
    emulated.write_dac(counts);
    emulated.read_adc();
    emulated.advance();
    alone.advance(emulated.command());  // the command the rig's valve received this tick
    ASSERT_EQ(emulated.displacement(), alone.displacement()) << k;
    ASSERT_EQ(emulated.force(), alone.load_cell_force()) << k;
  }
  EXPECT_GT(std::abs(emulated.displacement()), 1e-3);
}

EmulationResult run_on(const char* rig_file, std::uint32_t ticks, double scale) {
  host::TestSetup setup = host::read_test_file(RTHS_SOURCE_DIR "/examples/tests/thesis-linear-inverse-5hz.json");
  setup.rig = host::read_rig_file(rig_file);
  for (double& value : setup.ground_acceleration) value *= scale;
  EmulationInputs inputs = host::emulation_inputs(setup);
  inputs.ticks = ticks;
  inputs.keep_history = true;
  return run_lockstep_emulation(inputs);
}

// Largest |x_physical - x_identified| over the run, relative to the identified run's peak.
double relative_difference(double scale) {
  const std::uint32_t ticks = 8 * 1024;
  const EmulationResult physical = run_on(kPhysicalRig, ticks, scale);
  const EmulationResult identified = run_on(kTransferFunctionRig, ticks, scale);
  EXPECT_EQ(physical.status, Status::ok);
  EXPECT_EQ(identified.status, Status::ok);
  EXPECT_EQ(physical.true_displacement.size(), identified.true_displacement.size());
  EXPECT_NE(physical.summary.checksum, identified.summary.checksum);  // really two different models
  double largest_difference = 0, peak = 0, physical_peak = 0;
  for (std::size_t k = 0; k < physical.true_displacement.size(); ++k) {
    largest_difference =
        std::max(largest_difference, std::abs(physical.true_displacement[k] - identified.true_displacement[k]));
    peak = std::max(peak, std::abs(identified.true_displacement[k]));
    physical_peak = std::max(physical_peak, std::abs(physical.true_displacement[k]));
  }
  std::printf("  El Centro x %.3f, w = 5 Hz, 8 s: peak x %.5f in (G(s)), %.5f in (physical); largest difference "
              "%.3e in = %.2f %% of peak\n",
              0.1 * scale, peak, physical_peak, largest_difference, 100 * largest_difference / peak);
  EXPECT_GT(peak, 1e-4 * scale);
  return largest_difference / peak;
}

TEST(ServoHydraulicEmulatedRig, ThesisWorstCaseRunsAlikeOnBothModelsAndDepartsWithAmplitude) {
  // The thesis's worst case (mass numerical, stiffness physical: the partition most sensitive to
  // the actuator) with the linear inverse compensation, on the physical model and on G(s).
  // The physical model matches G(s) in the small-signal limit but its gain and lag grow with
  // amplitude (the orifices' kink at null), and this RTHS magnifies plant differences: the runs
  // must agree more closely at a quarter of the record's scale than at the full 0.1 g scale,
  // and closely there. (Measured: 11 % at 0.1, 3 % at 0.025; below that the shared LVDT noise's
  // response above 20 Hz, where the models differ, keeps it near 2.5 %.)
  const double full = relative_difference(1.0);
  const double quarter = relative_difference(0.25);
  EXPECT_LT(quarter, 0.05);
  EXPECT_LT(quarter, 0.5 * full);
  EXPECT_LT(full, 0.25);
}

}  // namespace
}  // namespace rths
