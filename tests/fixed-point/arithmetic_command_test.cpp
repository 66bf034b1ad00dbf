// `rths arithmetic`: the report of a lab's set, the exit status that keeps a set with too coarse
// a scaling out of the Q31 image, and errors that name the input.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

#include "host-tools/arithmetic/arithmetic_command.hpp"
#include "host-tools/design/coefficient_image_file.hpp"
#include "host-tools/design/design_file.hpp"

namespace rths::host {
namespace {

const std::string kDesign = std::string(RTHS_SOURCE_DIR) + "/examples/designs/thesis-hinf.json";

TEST(ArithmeticCommand, ReportsTheThesisDesignAndPasses) {
  const std::string report_path = ::testing::TempDir() + "arithmetic-report.json";
  ASSERT_EQ(arithmetic_command({kDesign, "--report", report_path}), 0);
  std::ifstream stream(report_path);
  const nlohmann::json report = nlohmann::json::parse(stream);
  ASSERT_EQ(report.size(), 4u);  // controller and filter, each in Q31 and float
  for (const nlohmann::json& entry : report) {
    EXPECT_TRUE(entry["meets_threshold"].get<bool>()) << entry["part"] << " " << entry["arithmetic"];
    EXPECT_EQ(entry["frequencies"].size(), 9u);
  }
  EXPECT_EQ(report[0]["part"], "controller");
  EXPECT_EQ(report[0]["arithmetic"], "q31");
  EXPECT_GT(report[0]["worst_snr_db"].get<double>(), 100.0);
}

TEST(ArithmeticCommand, ASetScaledTooCoarselyExitsWithThree) {
  CoefficientImage image = design_from_file(kDesign);
  for (auto& e : image.state_exponent) e = static_cast<std::int8_t>(e + 12);
  const std::string path = ::testing::TempDir() + "coarse.rthsc";
  write_coefficient_image(path, image);
  EXPECT_EQ(arithmetic_command({path}), 3);
}

TEST(ArithmeticCommand, BadInputIsNamed) {
  EXPECT_EQ(arithmetic_command({}), 2);
  try {
    arithmetic_command({"/nonexistent/set.rthsc"});
    FAIL() << "a missing file was accepted";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/set.rthsc"), std::string::npos) << e.what();
  }
  CoefficientImage unscaled = design_from_file(kDesign);
  unscaled.flags &= ~kFlagFixedPointScaled;
  const std::string path = ::testing::TempDir() + "unscaled.rthsc";
  write_coefficient_image(path, unscaled);
  try {
    arithmetic_command({path});
    FAIL() << "an unscaled set was compared";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("no Q31 scaling"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace rths::host
