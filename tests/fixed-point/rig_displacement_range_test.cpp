// The Q31 displacement range is the rig's ("sensors.fixed_point_displacement_range", in the
// rig's length unit; issue 12): a test run scales its controller for its rig, the thesis rig's
// 4 in keeps the images (and so the runs) as they were, an SI rig gets exponents for metres,
// and bad ranges are refused with the field, its unit and the reason.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "host-tools/config/config_error.hpp"
#include "host-tools/config/rig_file.hpp"
#include "host-tools/config/test_file.hpp"
#include "host-tools/design/coefficient_image_file.hpp"
#include "host-tools/design/design_file.hpp"
#include "host-tools/design/fixed_point_scaling.hpp"

namespace rths {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

const std::string kExamples = std::string(RTHS_SOURCE_DIR) + "/examples";

json read(const std::string& path) {
  std::ifstream in(path);
  return json::parse(in);
}

// The thesis Q31 test with its rig inline (paths made absolute), for edits of the rig.
json thesis_q31_test_with_inline_rig() {
  json test = read(kExamples + "/tests/thesis-worst-case-5hz-q31.json");
  test["controller"]["design"] = kExamples + "/designs/thesis-hinf.json";
  test["ground_motion"]["file"] = fs::absolute(kExamples + "/../../shared/data/ground-motions/I-ELC180.AT2").lexically_normal().string();
  test["rig"] = read(kExamples + "/rigs/thesis-rig.json");
  return test;
}

std::string refusal(const json& test) {
  try {
    host::parse_test(test, "range-test.json");
  } catch (const host::ConfigError& error) {
    return error.what();
  }
  return "";
}

int ceil_log2(double x) { return static_cast<int>(std::ceil(std::log2(x))); }

TEST(RigDisplacementRange, TheThesisRigsRangeIsFourInchesWithOrWithoutTheField) {
  EXPECT_EQ(host::read_rig_file(kExamples + "/rigs/thesis-rig.json").fixed_point_displacement_range, 4.0);
  json rig = read(kExamples + "/rigs/thesis-rig.json");
  rig["sensors"].erase("fixed_point_displacement_range");
  // The default: twice the actuator's half stroke (2 in).
  EXPECT_EQ(host::parse_rig(host::JsonFields(rig, "rig.json", "")).fixed_point_displacement_range,
            2 * rig["limits"]["actuator_half_stroke"].get<double>());
}

// The thesis Q31 test's set, scaled again for its rig's 4 in, is bit for bit the image `rths
// design` writes (the default range): its runs and their checksums are what they were.
TEST(RigDisplacementRange, TheThesisTestsImageIsTheDesignsImageBitForBit) {
  const host::TestSetup setup = host::read_test_file(kExamples + "/tests/thesis-worst-case-5hz-q31.json");
  const CoefficientImage designed = host::design_from_file(kExamples + "/designs/thesis-hinf.json");
  ASSERT_EQ(setup.coefficients.crc32, designed.crc32);
  EXPECT_EQ(std::memcmp(&setup.coefficients, &designed, sizeof designed), 0);
  EXPECT_EQ(setup.coefficients.input_exponent[0], 2);  // 2^2 = 4 in
}

// An SI rig (the CSI frame, metres): its 0.1 m range gives the inputs 2^-3 m = 0.125 m, not the
// 4 (metres) of the old constant; the exponents follow the range as the scaling's rule says.
TEST(RigDisplacementRange, AnSiRigsRangeInMetresSetsTheExponents) {
  const host::Rig rig = host::read_rig_file(kExamples + "/rigs/csi-frame-4096.json");
  EXPECT_EQ(rig.length_unit(), "m");
  EXPECT_EQ(rig.fixed_point_displacement_range, 0.1);
  for (double range : {0.1, 0.03, 0.5}) {
    CoefficientImage image = host::design_from_file(kExamples + "/designs/csi-frame-hinf-4096.json");
    host::scale_for_fixed_point(image, range);
    EXPECT_EQ(image.input_exponent[0], ceil_log2(range)) << range;
    const host::FixedPointBounds bounds = host::fixed_point_bounds(image, range);
    EXPECT_EQ(image.input_exponent[1], ceil_log2(bounds.filter_l1_gain * range)) << range;
  }
  // The SI 3-storey test runs with its rig's range.
  const host::TestSetup setup = host::read_test_file(kExamples + "/tests/frame-3storey-si-4096.json");
  if (setup.coefficients.flags & kFlagFixedPointScaled) EXPECT_EQ(setup.coefficients.input_exponent[0], -3);
}

TEST(RigDisplacementRange, BadRangesAreRefusedWithTheFieldAndItsUnit) {
  const json base = thesis_q31_test_with_inline_rig();
  ASSERT_EQ(refusal(base), "");
  struct Case {
    json value;
    const char* says;
  };
  const Case cases[] = {
      {0.0, "must be positive"},
      {-4.0, "must be positive"},
      {"4 in", "must be a number"},
      {1.0, "must be at least limits/max_desired_displacement (2.0 in)"},
      {1e12, "must be at most 2^30 in"},
  };
  for (const Case& c : cases) {
    json test = base;
    test["rig"]["sensors"]["fixed_point_displacement_range"] = c.value;
    const std::string message = refusal(test);
    EXPECT_NE(message.find("/rig/sensors/fixed_point_displacement_range"), std::string::npos) << message;
    EXPECT_NE(message.find(c.says), std::string::npos) << c.value.dump() << ": " << message;
  }
  // In an SI rig the unit in the message is the rig's.
  json si = read(kExamples + "/rigs/csi-frame-4096.json");
  si["sensors"]["fixed_point_displacement_range"] = 0.01;
  try {
    host::parse_rig(host::JsonFields(si, "si-rig.json", ""));
    ADD_FAILURE() << "0.01 m accepted";
  } catch (const host::ConfigError& error) {
    EXPECT_NE(std::string(error.what()).find("(0.05 m)"), std::string::npos) << error.what();
  }
}

// An image file scaled for a smaller range than the rig's is refused for a Q31 run (its inputs
// would clip displacements the supervisor lets through); a float run does not use the scaling.
TEST(RigDisplacementRange, AQ31ImageFileScaledForLessThanTheRigsRangeIsRefused) {
  const fs::path scratch = fs::path(RTHS_TEST_OUT_DIR) / "rig-displacement-range";
  fs::create_directories(scratch);
  CoefficientImage image = host::design_from_file(kExamples + "/designs/thesis-hinf.json");
  host::scale_for_fixed_point(image, 1.0);  // +-1 in
  seal_coefficient_image(image);
  const std::string path = (scratch / "one-inch.img").string();
  host::write_coefficient_image(path, image);
  json test = thesis_q31_test_with_inline_rig();
  test["controller"] = {{"image", path}};
  const std::string message = refusal(test);
  EXPECT_NE(message.find("controller_arithmetic"), std::string::npos) << message;
  EXPECT_NE(message.find("saturate at +-1.0 in"), std::string::npos) << message;
  test["controller_arithmetic"] = "floating_point";
  EXPECT_EQ(refusal(test), "");
  test["controller_arithmetic"] = "q31";
  test["rig"]["sensors"]["fixed_point_displacement_range"] = 1.0;
  test["rig"]["limits"]["max_desired_displacement"] = 0.9;
  test["rig"]["limits"]["max_displacement"] = 0.9;
  test["rig"]["limits"]["max_command"] = 0.9;
  EXPECT_EQ(refusal(test), "") << "a rig whose range is the image's";
}

}  // namespace
}  // namespace rths
