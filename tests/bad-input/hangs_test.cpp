#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "bsp/specimen/transfer_function_actuator.hpp"
#include "host-tools/config/config_error.hpp"
#include "host-tools/config/test_file.hpp"
#include "host-tools/design/design_file.hpp"
#include "host-tools/control_math/linear_system.hpp"
#include "tests/bad-input/bad_input_support.hpp"

// The eight hangs, each now a prompt refusal. Each test has its CTest TIMEOUT: were a
// loop unbounded again, the test would be killed and fail rather than pass late.
namespace rths::bad_input {
namespace {

std::string refusal_of_test(const nlohmann::json& test) {
  try {
    host::parse_test(test, example("tests/thesis-worst-case-5hz.json"));
  } catch (const host::ConfigError& error) {
    return error.field();
  }
  return "accepted";
}

nlohmann::json worst_case_with_rig() {
  nlohmann::json test = read_json(example("tests/thesis-worst-case-5hz.json"));
  test["rig"] = read_json(example("rigs/thesis-rig.json"));
  return test;
}

TEST(Hangs, TinyLeadingCoefficientOfTheRigsTransferFunction) {
  nlohmann::json test = worst_case_with_rig();
  test["rig"]["actuator"]["denominator"][0] = 1e-300;  // looped for ever in power_of_two_scale
  EXPECT_EQ(refusal_of_test(test), "/rig/actuator/denominator");
}

TEST(Hangs, TheActuatorModelRefusesAnOverflowingMonicForm) {
  // The same, at the firmware-side model that the target image shares: a status, not a loop.
  TransferFunction plant{};
  plant.numerator_degree = 0;
  plant.denominator_degree = 4;
  plant.numerator[0] = 4.529e9;
  const double denominator[5] = {1e-300, 577, 2.68e5, 6.28e7, 4.93e9};
  for (int i = 0; i < 5; ++i) plant.denominator[i] = denominator[i];
  TransferFunctionActuator actuator;
  EXPECT_EQ(actuator.configure(plant, 1.0 / 1024), Status::not_finite);
  plant.denominator[0] = 1;  // and the same plant with a sane leading coefficient is fine
  EXPECT_EQ(actuator.configure(plant, 1.0 / 1024), Status::ok);
}

std::string refusal_of_design(const nlohmann::json& design, const std::string& name) {
  // Beside the example, as the other design tests write theirs.
  const std::string path = example("designs/.rths-bad-input-" + name + ".json");
  write_text(path, design.dump());
  std::string result = "accepted";
  try {
    host::design_h_infinity_from_file(path);
  } catch (const host::ConfigError& error) {
    result = std::string(error.what());
  }
  std::filesystem::remove(path);
  return result;
}

TEST(Hangs, HugePlantNumeratorTargetOrGainOfADesign) {
  // 1e308 looped for ever in balance_diagonally (an infinite row sum halved for ever).
  for (const char* pointer : {"/plant/numerator/0", "/target/numerator/0", "/precompensator/gain"}) {
    nlohmann::json design = read_json(example("designs/thesis-hinf.json"));
    design[nlohmann::json::json_pointer(pointer)] = 1e308;
    const std::string refusal = refusal_of_design(design, "huge");
    EXPECT_NE(refusal, "accepted") << pointer;
    EXPECT_NE(refusal.find("designs/.rths-bad-input-huge.json"), std::string::npos) << pointer << ": " << refusal;
  }
}

TEST(Hangs, BalancingAnInfiniteModelIsRefused) {
  host::StateSpace s;
  s.a = Eigen::MatrixXd::Zero(2, 2);
  s.a(0, 1) = INFINITY;
  s.a(1, 0) = 1.0;
  s.b = Eigen::MatrixXd::Ones(2, 1);
  s.c = Eigen::MatrixXd::Ones(1, 2);
  s.d = Eigen::MatrixXd::Zero(1, 1);
  EXPECT_THROW(host::balance_diagonally(s), std::invalid_argument);
}

TEST(Hangs, AMillionRollOffPoles) {
  nlohmann::json design = read_json(example("designs/thesis-hinf.json"));
  design["precompensator"]["roll_off_poles"] = 1000000;
  const std::string refusal = refusal_of_design(design, "roll-off");
  EXPECT_NE(refusal.find("/precompensator/roll_off_poles: must be a whole number 0 to 16"), std::string::npos) << refusal;
  // 2^64 - 1 used to wrap to -1, "as many as needed".
  design["precompensator"]["roll_off_poles"] = std::numeric_limits<std::uint64_t>::max();
  EXPECT_NE(refusal_of_design(design, "roll-off").find("/precompensator/roll_off_poles: is too large"), std::string::npos);
}

TEST(Hangs, SealingAnEndlessDevice) {
  const std::string folder = scratch("seal-dev-zero");
  const CommandResult result = run_rths("seal-image /dev/zero " + quoted(folder + "/out.bin"), 60);
  EXPECT_EQ(result.status, 1) << result.output;
  EXPECT_NE(result.output.find("/dev/zero: larger than the board's 4 MiB code memory"), std::string::npos) << result.output;
  EXPECT_FALSE(std::filesystem::exists(folder + "/out.bin"));
}

}  // namespace
}  // namespace rths::bad_input
