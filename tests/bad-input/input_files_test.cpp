#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <iterator>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "bsp/mps2-an386/image_header.hpp"
#include "host-tools/config/config_error.hpp"
#include "host-tools/config/json_fields.hpp"
#include "host-tools/config/test_file.hpp"
#include "host-tools/design/coefficient_image_file.hpp"
#include "host-tools/design/design_file.hpp"
#include "host-tools/ground_motion/ground_motion_record.hpp"
#include "host-tools/upload/can_bus_time.hpp"
#include "tests/bad-input/bad_input_support.hpp"

// The file families that are not JSON (ground-motion records, command logs, candump logs,
// images) and the JSON file as a whole: each bad file is refused with its name and what is
// wrong, and nothing is written.
namespace rths::bad_input {
namespace {

// ---- JSON files -----------------------------------------------------------------------------

TEST(JsonFiles, ANumberBeyondADoubleNamesTheFile) {
  const std::string path = scratch("json-overflow") + "/test.json";
  std::string text = read_json(example("tests/thesis-worst-case-5hz.json")).dump();
  text.replace(text.find("5.0"), 3, "1e400");
  write_text(path, text);
  try {
    host::read_test_file(path);
    FAIL() << "1e400 was accepted";
  } catch (const host::ConfigError& error) {
    EXPECT_NE(std::string(error.what()).find(path), std::string::npos) << error.what();
    EXPECT_NE(std::string(error.what()).find("beyond the range of a double"), std::string::npos) << error.what();
  }
}

TEST(JsonFiles, IntegersNeverWrap) {
  nlohmann::json test = read_json(example("tests/thesis-linear-inverse-5hz.json"));
  test["rig"] = read_json(example("rigs/thesis-rig.json"));
  test["controller"] = {{"strategy", "model_based_feedforward"},
                        {"model", {{"numerator", {4.529e9}}, {"denominator", {1, 577, 2.68e5, 6.28e7, 4.93e9}}}},
                        {"low_pass_order", std::int64_t(4294967298)},  // was read as 2
                        {"low_pass_hz", 200}};
  try {
    host::parse_test(test, example("tests/thesis-linear-inverse-5hz.json"));
    FAIL() << "low_pass_order 4294967298 was accepted";
  } catch (const host::ConfigError& error) {
    EXPECT_EQ(error.field(), "/controller/low_pass_order") << error.what();
    EXPECT_NE(std::string(error.what()).find("0 to 8"), std::string::npos) << error.what();
  }
}

TEST(JsonFiles, RangesAreStatedWithTheirUnit) {
  nlohmann::json test = read_json(example("tests/thesis-worst-case-5hz.json"));
  test["rig"] = read_json(example("rigs/thesis-rig.json"));
  test["free_vibration_s"] = -3.0;  // was a std::bad_alloc
  try {
    host::parse_test(test, example("tests/thesis-worst-case-5hz.json"));
    FAIL() << "a negative free_vibration_s was accepted";
  } catch (const host::ConfigError& error) {
    EXPECT_EQ(std::string(error.what()).substr(std::string(error.what()).find(": ") + 2),
              "/free_vibration_s: must be in [0, 3600] s, found -3.0");
  }
}

TEST(JsonFiles, ASampleRateIsAWholeNumberOfHertz) {
  nlohmann::json design = read_json(example("designs/thesis-hinf.json"));
  design["sample_rate_hz"] = 1024.5;  // was rounded to 1025
  const std::string path = scratch("design-rate") + "/design.json";
  write_text(path, design.dump());
  try {
    host::read_design_file(path);
    FAIL() << "1024.5 Hz was accepted";
  } catch (const host::ConfigError& error) {
    EXPECT_EQ(error.field(), "/sample_rate_hz") << error.what();
    EXPECT_NE(std::string(error.what()).find("whole number"), std::string::npos) << error.what();
  }
}

// ---- ground-motion records (AT2) ------------------------------------------------------------

std::string at2(const std::string& counts_line, int values) {
  std::ostringstream text;
  text << "PEER NGA STRONG MOTION DATABASE RECORD\nA TEST RECORD\nACCELERATION TIME HISTORY IN UNITS OF G\n"
       << counts_line << "\n";
  for (int i = 0; i < values; ++i) text << " 0.1E-01" << ((i % 5 == 4) ? "\n" : "");
  text << "\n";
  return text.str();
}

std::string record_refusal(const std::string& text) {
  const std::string path = scratch("at2") + "/record.AT2";
  write_text(path, text);
  try {
    host::read_ground_motion(path, 0.0);
  } catch (const host::GroundMotionError& error) {
    return error.what();
  }
  return "accepted";
}

TEST(GroundMotionRecords, HugeOrTinyCountsAndStepsAreRefusedBeforeAnyAllocation) {
  EXPECT_NE(record_refusal(at2("10000000000    0.0100    NPTS, DT", 10)).find("NPTS must be 1 to 1000000"), std::string::npos);
  EXPECT_NE(record_refusal(at2("NPTS= 1e10, DT= 0.01 SEC", 10)).find("NPTS must be 1 to 1000000"), std::string::npos);
  EXPECT_NE(record_refusal(at2("10    1e300    NPTS, DT", 10)).find("DT must be in [1e-05, 1] s"), std::string::npos);
  EXPECT_NE(record_refusal(at2("10    1e-300    NPTS, DT", 10)).find("DT must be in [1e-05, 1] s"), std::string::npos);
  EXPECT_NE(record_refusal(at2("10    -0.01    NPTS, DT", 10)).find("DT missing or not positive"), std::string::npos);
  EXPECT_NE(record_refusal(at2("-10    0.01    NPTS, DT", 10)).find("NPTS missing or not positive"), std::string::npos);
  EXPECT_EQ(record_refusal(at2("10    0.01    NPTS, DT", 10)), "accepted");  // the control
}

TEST(GroundMotionRecords, ARecordLongerThanATestIsRefusedWithTheField) {
  const std::string folder = scratch("long-record");
  write_text(folder + "/long.AT2", at2("1000000    0.0100    NPTS, DT", 1000000));  // 10,000 s
  nlohmann::json test = read_json(example("tests/thesis-worst-case-5hz.json"));
  test["rig"] = read_json(example("rigs/thesis-rig.json"));
  test["ground_motion"]["file"] = folder + "/long.AT2";
  try {
    host::parse_test(test, example("tests/thesis-worst-case-5hz.json"));
    FAIL() << "a 10,000 s record was accepted";
  } catch (const host::ConfigError& error) {
    EXPECT_EQ(error.field(), "/ground_motion/file") << error.what();
  }
}

TEST(GroundMotionRecords, AZeroRecordGivesNoVerdictOnStability) {
  // Checked where a run judges it (run_results_test.cpp); here: the scale to a PGA is refused.
  const std::string folder = scratch("zero-record");
  std::string text = at2("10    0.01    NPTS, DT", 0);
  for (int i = 0; i < 10; ++i) text += " 0.0\n";
  write_text(folder + "/zero.AT2", text);
  nlohmann::json test = read_json(example("tests/thesis-worst-case-5hz.json"));
  test["rig"] = read_json(example("rigs/thesis-rig.json"));
  test["ground_motion"] = {{"file", folder + "/zero.AT2"}, {"target_pga_g", 0.3}};
  try {
    host::parse_test(test, example("tests/thesis-worst-case-5hz.json"));
    FAIL() << "a PGA target for a zero record was accepted";
  } catch (const host::ConfigError& error) {
    EXPECT_EQ(error.field(), "/ground_motion/target_pga_g") << error.what();
  }
}

// ---- command logs (rths identify) -----------------------------------------------------------

std::string chirp_log(bool zero_command) {
  std::ostringstream log;
  log << "time,command,displacement\n";
  for (int k = 0; k < 4096; ++k) {
    const double t = k / 1024.0;
    const double u = zero_command ? 0.0 : std::sin(2 * M_PI * (0.2 + 2.0 * t) * t);
    log << t << "," << u << "," << 0.9 * u << "\n";
  }
  return log.str();
}

TEST(CommandLogs, AnAllZeroCommandIsRefusedNotFittedToNaN) {
  const std::string path = scratch("identify-zero") + "/log.csv";
  write_text(path, chirp_log(true));
  const CommandResult result = run_rths("identify " + quoted(path));
  EXPECT_NE(result.status, 0) << result.output;
  EXPECT_NE(result.output.find("the command is constant"), std::string::npos) << result.output;
  EXPECT_EQ(result.output.find("nan"), std::string::npos) << result.output;
}

TEST(CommandLogs, RatesPolesAndFitErrorsOutOfRange) {
  const std::string folder = scratch("identify-options");
  write_text(folder + "/log.csv", chirp_log(false));
  const CommandResult poles = run_rths("identify " + quoted(folder + "/log.csv") + " --poles 200");
  EXPECT_NE(poles.status, 0) << poles.output;  // refused where the option is read, or by the fit
  EXPECT_TRUE(poles.output.find("--poles") != std::string::npos || poles.output.find("poles <= 20") != std::string::npos)
      << poles.output;
  // A log whose displacement is noise: no model fits, and none is printed.
  std::ostringstream noise;
  noise << "time,command,displacement\n";
  std::uint64_t state = 1;
  for (int k = 0; k < 4096; ++k) {
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    const double t = k / 1024.0;
    noise << t << "," << std::sin(2 * M_PI * (0.2 + 2.0 * t) * t) << "," << double(state >> 11) / 9007199254740992.0 - 0.5 << "\n";
  }
  write_text(folder + "/noise.csv", noise.str());
  const CommandResult fit = run_rths("identify " + quoted(folder + "/noise.csv") + " --out " + quoted(folder + "/fit.json"));
  EXPECT_NE(fit.status, 0) << fit.output;
  EXPECT_NE(fit.output.find("no model with"), std::string::npos) << fit.output;
  EXPECT_FALSE(std::filesystem::exists(folder + "/fit.json"));
}

TEST(CommandLogs, AnInfiniteRateIsRefused) {
  const std::string path = scratch("identify-rate") + "/log.csv";
  std::string log = chirp_log(false);
  std::string without_time = "command,displacement\n";
  std::istringstream rows(log.substr(log.find('\n') + 1));
  std::string row;
  while (std::getline(rows, row)) without_time += row.substr(row.find(',') + 1) + "\n";
  write_text(path, without_time);
  const CommandResult result = run_rths("identify " + quoted(path) + " --rate inf");
  EXPECT_NE(result.status, 0) << result.output;
  EXPECT_TRUE(result.output.find("--rate") != std::string::npos ||
              result.output.find("sample rate must be in (0, 1000000] Hz") != std::string::npos)
      << result.output;
}

// ---- candump logs (rths bus-time) -----------------------------------------------------------

std::string candump_refusal(const std::string& line) {
  std::istringstream log(line + "\n");
  try {
    host::read_candump_log(log, "session.log");
  } catch (const std::runtime_error& error) {
    return error.what();
  }
  return "accepted";
}

TEST(CandumpLogs, IdentifiersDataAndTimeStampsOutOfRange) {
  EXPECT_EQ(candump_refusal("(1.000000) vcan0 7F0#0102"), "accepted");  // the control
  EXPECT_NE(candump_refusal("(1.000000) vcan0 FFF#0102").find("session.log:1: a standard identifier has 11 bits"), std::string::npos);
  EXPECT_NE(candump_refusal("(1.000000) vcan0 FFFFFFFF#0102").find("an extended identifier has 29 bits"), std::string::npos);
  EXPECT_NE(candump_refusal("(1.000000) vcan0 7F0#-1").find("data must be 0 to 8 bytes in hex"), std::string::npos);
  EXPECT_NE(candump_refusal("(1.000000) vcan0 7F0#0-01").find("data must be 0 to 8 bytes in hex"), std::string::npos);
  EXPECT_NE(candump_refusal("(nan) vcan0 7F0#0102").find("time stamp"), std::string::npos);
  EXPECT_NE(candump_refusal("(-1.0) vcan0 7F0#0102").find("time stamp"), std::string::npos);
  EXPECT_NE(candump_refusal("(1.0) vcan0 7F0#01\n(0.5) vcan0 7F0#01").find("session.log:2: the time stamp goes back"),
            std::string::npos);
}

TEST(CandumpLogs, AnEmptyLogAndAnOverflowingPayload) {
  const std::string folder = scratch("bus-time");
  write_text(folder + "/empty.log", "");
  const CommandResult empty = run_rths("bus-time " + quoted(folder + "/empty.log") + " --payload 2664");
  EXPECT_EQ(empty.status, 1) << empty.output;
  EXPECT_NE(empty.output.find("no frames in the log"), std::string::npos) << empty.output;
  EXPECT_EQ(empty.output.find("inf"), std::string::npos) << empty.output;
  write_text(folder + "/one.log", "(1.000000) vcan0 7F0#FF\n(1.000100) vcan0 7F1#FF\n");
  const CommandResult huge = run_rths("bus-time " + quoted(folder + "/one.log") + " --payload 9223372036854775807");
  EXPECT_EQ(huge.status, 2) << huge.output;  // was a signed overflow (UBSan)
  EXPECT_NE(huge.output.find("--payload"), std::string::npos) << huge.output;
  EXPECT_NE(huge.output.find("16777216"), std::string::npos) << huge.output;
}

// ---- images ---------------------------------------------------------------------------------

TEST(Images, UnknownFlagsAreRefusedByRunAndArithmetic) {
  const std::string folder = scratch("image-flags");
  CoefficientImage image = make_inner_loop_only_image(1024);
  image.flags = 0xFFFFFFFFu;
  seal_coefficient_image(image);
  {
    std::ofstream stream(folder + "/flags.img", std::ios::binary);
    stream.write(reinterpret_cast<const char*>(&image), sizeof image);
  }
  try {
    host::read_coefficient_image(folder + "/flags.img");
    FAIL() << "flags 0xFFFFFFFF were accepted";
  } catch (const std::runtime_error& error) {
    EXPECT_NE(std::string(error.what()).find("unknown flags 0xffffffff"), std::string::npos) << error.what();
  }
  const CommandResult arithmetic = run_rths("arithmetic " + quoted(folder + "/flags.img"));
  EXPECT_EQ(arithmetic.status, 1) << arithmetic.output;
  EXPECT_NE(arithmetic.output.find("unknown flags"), std::string::npos) << arithmetic.output;
}

// An image as the link leaves it, as far as seal-image looks: bytes with the header's magic,
// version and size at 0xC0, length and CRC still zero.
std::string unsealed_image(std::size_t size) {
  std::string bytes(size, '\0');
  for (std::size_t i = 0; i < size; ++i) bytes[i] = static_cast<char>((i * 131u) & 0xFF);
  target::ImageHeader header{target::kImageHeaderMagic, target::kImageHeaderVersion, sizeof(target::ImageHeader), 0, 0, {}, {}};
  std::memcpy(&bytes[target::kImageHeaderOffset], &header, sizeof header);
  return bytes;
}

TEST(Images, SealImageRefusesTheSamePathTwiceAndTakesItsDocumentedForms) {
  const std::string folder = scratch("seal-image");
  const std::size_t size = 423 * 1024;
  write_text(folder + "/x.bin", unsealed_image(size));
  const CommandResult same = run_rths("seal-image " + quoted(folder + "/x.bin") + " " + quoted(folder + "/x.bin"));
  EXPECT_EQ(same.status, 1) << same.output;
  EXPECT_NE(same.output.find("is the image itself"), std::string::npos) << same.output;
  EXPECT_EQ(std::filesystem::file_size(folder + "/x.bin"), size);  // was replaced by its 16-byte header
  const CommandResult same_by_another_name =
      run_rths("seal-image " + quoted(folder + "/x.bin") + " " + quoted(folder + "/../seal-image/x.bin"));
  EXPECT_EQ(same_by_another_name.status, 1) << same_by_another_name.output;
  EXPECT_EQ(std::filesystem::file_size(folder + "/x.bin"), size);

  // docs/target.md's form: the header to its own file. The README's: sealed in place. Both
  // give the same header; sealing in place writes it where the image's header is.
  const CommandResult two = run_rths("seal-image " + quoted(folder + "/x.bin") + " " + quoted(folder + "/header.bin"));
  ASSERT_EQ(two.status, 0) << two.output;
  ASSERT_EQ(std::filesystem::file_size(folder + "/header.bin"), sizeof(target::ImageHeader));
  const CommandResult one = run_rths("seal-image " + quoted(folder + "/x.bin"));
  ASSERT_EQ(one.status, 0) << one.output;
  ASSERT_EQ(std::filesystem::file_size(folder + "/x.bin"), size);
  std::ifstream header_file(folder + "/header.bin", std::ios::binary), image_file(folder + "/x.bin", std::ios::binary);
  const std::string header((std::istreambuf_iterator<char>(header_file)), std::istreambuf_iterator<char>());
  const std::string sealed((std::istreambuf_iterator<char>(image_file)), std::istreambuf_iterator<char>());
  EXPECT_EQ(sealed.substr(target::kImageHeaderOffset, sizeof(target::ImageHeader)), header);
  target::ImageHeader read{};
  std::memcpy(&read, header.data(), sizeof read);
  EXPECT_EQ(read.length, size);
  EXPECT_EQ(read.crc32, target::image_crc(reinterpret_cast<const unsigned char*>(sealed.data()), read.length));
  // Everything but the header is as it was.
  const std::string original = unsealed_image(size);
  EXPECT_EQ(sealed.substr(0, target::kImageHeaderOffset), original.substr(0, target::kImageHeaderOffset));
  EXPECT_EQ(sealed.substr(target::kImageHeaderOffset + 16), original.substr(target::kImageHeaderOffset + 16));
}

}  // namespace
}  // namespace rths::bad_input
