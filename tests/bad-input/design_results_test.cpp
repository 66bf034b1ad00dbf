#include <gtest/gtest.h>

#include <filesystem>

#include "host-tools/config/config_error.hpp"
#include "host-tools/design/design_file.hpp"
#include "tests/bad-input/bad_input_support.hpp"

// `rths design` writes no image for a degenerate controller: a target numerator of -1 gave
// gamma_min = 1 and an "infinite" phase margin, and an image.
namespace rths::bad_input {
namespace {

TEST(Design, ANegativeTargetIsRefusedAndNoImageWritten) {
  const std::string folder = scratch("design-degenerate");
  nlohmann::json design = read_json(example("designs/thesis-hinf.json"));
  design["target"]["numerator"] = {-1};
  write_text(folder + "/design.json", design.dump());
  try {
    host::design_h_infinity_from_file(folder + "/design.json");
    FAIL() << "a target numerator of -1 was designed";
  } catch (const host::ConfigError& error) {
    EXPECT_EQ(error.field(), "/target/numerator") << error.what();
  }
  const CommandResult result = run_rths("design " + quoted(folder + "/design.json") + " --image " +
                                        quoted(folder + "/set.rthsc") + " --report " + quoted(folder + "/report.json"));
  EXPECT_EQ(result.status, 1) << result.output;
  EXPECT_FALSE(std::filesystem::exists(folder + "/set.rthsc"));
  EXPECT_FALSE(std::filesystem::exists(folder + "/report.json"));
}

TEST(Design, TheThesisDesignIsStillDesigned) {
  // The control: the checks above refuse degenerate designs, not designs.
  const host::HInfinityDesign design = host::design_h_infinity_from_file(example("designs/thesis-hinf.json"));
  EXPECT_GT(design.ncf.gamma_min, 3.0);
  EXPECT_TRUE(std::isfinite(design.discrete_margins.phase_margin_deg));
}

}  // namespace
}  // namespace rths::bad_input
