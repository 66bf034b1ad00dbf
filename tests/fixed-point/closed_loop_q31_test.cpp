// The Q31 controller in the closed loop (the lockstep host emulation of the thesis's worst
// case): it stays within the target suite's tolerances of the double run, and a tick in Q31
// never runs a coefficient set that has no Q31 scaling.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "bsp/host-emu/lockstep_emulation.hpp"
#include "host-tools/config/config_error.hpp"
#include "host-tools/config/json_fields.hpp"
#include "host-tools/config/test_file.hpp"
#include "host-tools/design/coefficient_image_file.hpp"
#include "host-tools/run/rths_test_run.hpp"

namespace rths::fixed_point_test {
namespace {

std::string example(const char* name) { return std::string(RTHS_SOURCE_DIR) + "/examples/tests/" + name; }

double relative_difference(double reference, double value) {
  return std::fabs(value - reference) / std::fabs(reference);
}

struct CommandDifference {
  double largest = 0;  // in
  double snr_db = 0;   // command power over difference power
};

CommandDifference command_difference(const EmulationResult& reference, const EmulationResult& other) {
  CommandDifference result;
  double difference_power = 0, signal_power = 0;
  for (std::size_t k = 0; k < reference.history.size(); ++k) {
    const double difference = other.history[k].command - reference.history[k].command;
    result.largest = std::fmax(result.largest, std::fabs(difference));
    difference_power += difference * difference;
    signal_power += reference.history[k].command * reference.history[k].command;
  }
  result.snr_db = 10 * std::log10(signal_power / difference_power);
  return result;
}

TEST(ClosedLoopQ31, TheWorstCaseInQ31StaysWithinTheTargetTolerancesOfDouble) {
  const host::TestSetup double_setup = host::read_test_file(example("thesis-worst-case-5hz.json"));
  const host::TestSetup q31_setup = host::read_test_file(example("thesis-worst-case-5hz-q31.json"));
  ASSERT_EQ(q31_setup.controller_arithmetic, ControllerArithmetic::q31);
  EmulationInputs double_inputs = host::emulation_inputs(double_setup);
  EmulationInputs q31_inputs = host::emulation_inputs(q31_setup);
  double_inputs.keep_history = q31_inputs.keep_history = true;
  const EmulationResult reference = run_lockstep_emulation(double_inputs);
  const EmulationResult fixed = run_lockstep_emulation(q31_inputs);
  ASSERT_EQ(reference.status, Status::ok);
  ASSERT_EQ(fixed.status, Status::ok);
  ASSERT_EQ(fixed.ticks_run, reference.ticks_run);
  EXPECT_NE(fixed.summary.checksum, reference.summary.checksum) << "the Q31 run computed in floating point";

  // The tolerances of tests/target/CMakeLists.txt (RTHS_TOLERANCES), on the same runs.
  const RunSummary& d = reference.summary;
  const RunSummary& q = fixed.summary;
  EXPECT_LE(relative_difference(d.peak_desired_displacement, q.peak_desired_displacement), 5e-3);
  EXPECT_LE(relative_difference(d.peak_measured_displacement, q.peak_measured_displacement), 5e-3);
  EXPECT_LE(relative_difference(d.peak_measured_force, q.peak_measured_force), 5e-3);
  EXPECT_LE(relative_difference(d.peak_command, q.peak_command), 5e-3);
  EXPECT_LE(relative_difference(d.tracking_error_sum_squares, q.tracking_error_sum_squares), 2e-3);
  EXPECT_LE(relative_difference(d.peak_tracking_error, q.peak_tracking_error), 3e-2);

  // Sample by sample the commands differ by a few DAC codes: once the arithmetic differs at
  // all, some sample lands on the neighbouring ADC or DAC code, and the controller's
  // high-frequency gain passes that on. The yardstick is the double controller with its input
  // gains (B, D) changed by 1e-6 relative, far below any design's uncertainty: Q31 must disturb
  // the loop no more than that does (measured: 3.74 and 3.80 codes, 41.4 and 41.7 dB).
  EmulationInputs perturbed_inputs = double_inputs;
  CoefficientImage& image = perturbed_inputs.coefficients;
  for (int i = 0; i < image.controller_order; ++i)
    for (double& gain : image.b[i]) gain *= 1 + 1e-6;
  for (double& gain : image.d) gain *= 1 + 1e-6;
  seal_coefficient_image(image);
  const EmulationResult perturbed = run_lockstep_emulation(perturbed_inputs);
  ASSERT_EQ(perturbed.status, Status::ok);
  const CommandDifference q31_difference = command_difference(reference, fixed);
  const CommandDifference perturbed_difference = command_difference(reference, perturbed);
  const double dac_code = 2.0 / 32768;  // 0.2 in/V over +-10 V, 16 bits
  std::printf("closed loop, command vs double: Q31 largest %.2f DAC codes, SNR %.1f dB; gains x (1 + 1e-6) %.2f codes, %.1f dB\n",
              q31_difference.largest / dac_code, q31_difference.snr_db, perturbed_difference.largest / dac_code,
              perturbed_difference.snr_db);
  EXPECT_LE(q31_difference.largest, 1.5 * perturbed_difference.largest);
  EXPECT_GE(q31_difference.snr_db, perturbed_difference.snr_db - 3.0);
  EXPECT_LE(q31_difference.largest, 6 * dac_code);
}

TEST(ClosedLoopQ31, AQ31TickRefusesASetWithoutScalingAndTheDoubleTickTakesIt) {
  const host::TestSetup setup = host::read_test_file(example("thesis-worst-case-5hz.json"));
  EmulationInputs inputs = host::emulation_inputs(setup);
  inputs.ticks = 16;
  inputs.coefficients.flags &= ~kFlagFixedPointScaled;
  seal_coefficient_image(inputs.coefficients);
  EXPECT_EQ(run_lockstep_emulation(inputs).status, Status::ok);
  inputs.controller_arithmetic = ControllerArithmetic::q31;
  const EmulationResult refused = run_lockstep_emulation(inputs);
  EXPECT_EQ(refused.status, Status::bad_fixed_point_scaling);
  EXPECT_EQ(refused.ticks_run, 0u);
}

TEST(ClosedLoopQ31, ATestFileAsksForQ31OnlyWithAScaledSet) {
  const host::TestSetup setup = host::read_test_file(example("thesis-worst-case-5hz.json"));
  CoefficientImage unscaled = setup.coefficients;
  unscaled.flags &= ~kFlagFixedPointScaled;
  const std::string image_path = ::testing::TempDir() + "unscaled-hinf.img";
  host::write_coefficient_image(image_path, unscaled);
  nlohmann::json test = host::read_json_file(example("thesis-worst-case-5hz-q31.json"));
  test["controller"] = {{"image", image_path}};
  try {
    host::parse_test(test, example("in-memory-q31.json"));
    FAIL() << "a Q31 test with an unscaled set was accepted";
  } catch (const host::ConfigError& error) {
    EXPECT_EQ(error.field(), "/controller_arithmetic");
    EXPECT_NE(std::string(error.what()).find("no Q31 scaling"), std::string::npos) << error.what();
  }
}

}  // namespace
}  // namespace rths::fixed_point_test
