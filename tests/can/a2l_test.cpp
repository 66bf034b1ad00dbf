// The A2L description (docs/rths_coefficients.a2l), parsed with a grammar (tests/can/
// asap2_reader.hpp), against the firmware: every calibration object at its member's offset with
// its member's size, every byte of the image described or named as reserved, the limits
// admitting every value the firmware accepts, the status block's measurements, the memory
// segments, and the XCP connection data (identifiers, MAX_CTO/MAX_DTO, block mode, pages,
// checksum type, the commands the node answers) against what the node does.
#include <dlfcn.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cstddef>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>

#include "firmware/tick/rig_configuration.hpp"
#include "firmware/xcp/xcp_on_can.hpp"
#include "firmware/xcp/xcp_slave.hpp"
#include "tests/can/asap2_reader.hpp"
#include "tests/can/test_images.hpp"

namespace rths {
namespace {

using test::Asap2Block;
using test::Asap2Fields;
using test::asap2_integer;
using test::asap2_number;

struct Member {
  std::size_t offset, size;
};

#define RTHS_IMAGE_MEMBER(name) \
  { #name, Member{offsetof(CoefficientImage, name), sizeof(CoefficientImage::name)} }
#define RTHS_STATUS_MEMBER(a2l_name, name) \
  { a2l_name, Member{offsetof(xcp::NodeStatusBlock, name), sizeof(xcp::NodeStatusBlock::name)} }

// Every member of the image a tool may see; `reserved_tail` holds the only bytes
// the A2L leaves out (checked below: the rest is covered exactly).
const std::map<std::string, Member> kImageMembers = {
    RTHS_IMAGE_MEMBER(magic),           RTHS_IMAGE_MEMBER(layout_version),  RTHS_IMAGE_MEMBER(strategy),
    RTHS_IMAGE_MEMBER(sample_rate_hz),  RTHS_IMAGE_MEMBER(controller_order), RTHS_IMAGE_MEMBER(filter_sections),
    RTHS_IMAGE_MEMBER(flags),           RTHS_IMAGE_MEMBER(design_id),       RTHS_IMAGE_MEMBER(feedback_filter),
    RTHS_IMAGE_MEMBER(a),               RTHS_IMAGE_MEMBER(b),               RTHS_IMAGE_MEMBER(c),
    RTHS_IMAGE_MEMBER(d),               RTHS_IMAGE_MEMBER(state_exponent),  RTHS_IMAGE_MEMBER(input_exponent),
    RTHS_IMAGE_MEMBER(output_exponent), RTHS_IMAGE_MEMBER(filter_exponent), RTHS_IMAGE_MEMBER(adaptation),
    RTHS_IMAGE_MEMBER(rths_version),    RTHS_IMAGE_MEMBER(rths_commit),     RTHS_IMAGE_MEMBER(crc32),
};
const std::map<std::string, Member> kImageReserved = {RTHS_IMAGE_MEMBER(reserved_tail)};

const std::map<std::string, Member> kStatusMembers = {
    RTHS_STATUS_MEMBER("status_magic", magic),
    RTHS_STATUS_MEMBER("active_crc32", active_crc32),
    RTHS_STATUS_MEMBER("active_design_id", active_design_id),
    RTHS_STATUS_MEMBER("active_strategy", active_strategy),
    RTHS_STATUS_MEMBER("active_layout_version", active_layout_version),
    RTHS_STATUS_MEMBER("active_flags", active_flags),
    RTHS_STATUS_MEMBER("activations", activations),
    RTHS_STATUS_MEMBER("test_running", test_running),
    RTHS_STATUS_MEMBER("activation_pending", activation_pending),
    RTHS_STATUS_MEMBER("last_activation_status", last_activation_status),
    RTHS_STATUS_MEMBER("boot_source", boot_source),
    RTHS_STATUS_MEMBER("staged_crc32", staged_crc32),
};

std::size_t datatype_size(const std::string& type) {
  static const std::map<std::string, std::size_t> sizes = {
      {"UBYTE", 1}, {"SBYTE", 1}, {"UWORD", 2}, {"SWORD", 2}, {"ULONG", 4}, {"SLONG", 4}, {"FLOAT32_IEEE", 4}, {"FLOAT64_IEEE", 8}};
  const auto it = sizes.find(type);
  if (it == sizes.end()) throw std::runtime_error("unknown ASAP2 datatype " + type);
  return it->second;
}

// The value at `offset` of an image, read as the ASAP2 datatype says (little-endian host).
double read_value(const CoefficientImage& image, std::size_t offset, const std::string& type) {
  const auto* bytes = reinterpret_cast<const std::uint8_t*>(&image) + offset;
  auto get = [&](auto value) {
    std::memcpy(&value, bytes, sizeof(value));
    return double(value);
  };
  if (type == "UBYTE") return get(std::uint8_t{});
  if (type == "SBYTE") return get(std::int8_t{});
  if (type == "UWORD") return get(std::uint16_t{});
  if (type == "SWORD") return get(std::int16_t{});
  if (type == "ULONG") return get(std::uint32_t{});
  if (type == "SLONG") return get(std::int32_t{});
  if (type == "FLOAT64_IEEE") return get(double{});
  throw std::runtime_error("unknown ASAP2 datatype " + type);
}

// The keywords the reader accepts after each block's fixed parameters (ASAP2 1.61 and the XCP
// AML): anything else in these blocks is an error, so a misspelt keyword fails the test.
const std::vector<Asap2Fields::Keyword> kCharacteristicKeywords = {
    {"READ_ONLY", 0}, {"NUMBER", 1}, {"MATRIX_DIM", 3}, {"FORMAT", 1}, {"PHYS_UNIT", 1}, {"BYTE_ORDER", 1}};
const std::vector<Asap2Fields::Keyword> kMeasurementKeywords = {
    {"ECU_ADDRESS", 1}, {"READ_WRITE", 0}, {"ARRAY_SIZE", 1}, {"FORMAT", 1}, {"PHYS_UNIT", 1}, {"BYTE_ORDER", 1}};
const std::vector<Asap2Fields::Keyword> kProtocolLayerKeywords = {{"OPTIONAL_CMD", 1},
                                                                  {"COMMUNICATION_MODE_SUPPORTED", 0},
                                                                  {"BLOCK", 0},
                                                                  {"SLAVE", 0},
                                                                  {"MASTER", 2},
                                                                  {"INTERLEAVED", 1},
                                                                  {"SEED_AND_KEY_EXTERNAL_FUNCTION", 1}};
const std::vector<Asap2Fields::Keyword> kXcpOnCanKeywords = {
    {"CAN_ID_BROADCAST", 1}, {"CAN_ID_MASTER", 1}, {"CAN_ID_SLAVE", 1}, {"BAUDRATE", 1}, {"SAMPLE_POINT", 1},
    {"SAMPLE_RATE", 1},      {"BTL_CYCLES", 1},    {"SJW", 1},          {"SYNC_EDGE", 1}, {"MAX_DLC_REQUIRED", 0}};
const std::vector<Asap2Fields::Keyword> kCanFdKeywords = {
    {"MAX_DLC", 1}, {"CAN_FD_DATA_TRANSFER_BAUDRATE", 1}, {"SAMPLE_POINT", 1}, {"BTL_CYCLES", 1},
    {"SJW", 1},     {"SYNC_EDGE", 1},                     {"MAX_DLC_REQUIRED", 0}, {"SECONDARY_SAMPLE_POINT", 1},
    {"TRANSCEIVER_DELAY_COMPENSATION", 1}};

class A2lDescription : public ::testing::Test {
 protected:
  void SetUp() override {
    std::ifstream file(RTHS_SOURCE_DIR "/docs/rths_coefficients.a2l");
    ASSERT_TRUE(file) << "docs/rths_coefficients.a2l missing";
    std::stringstream text;
    text << file.rdbuf();
    root = test::parse_asap2(text.str());
  }
  const Asap2Block& module() const { return root.block("PROJECT").block("MODULE"); }
  const Asap2Block& segment(const std::string& name) const {
    for (const Asap2Block* s : module().block("MOD_PAR").blocks("MEMORY_SEGMENT"))
      if (s->tokens().at(0).text == name) return *s;
    throw std::runtime_error("no MEMORY_SEGMENT " + name);
  }
  // RECORD_LAYOUT name -> datatype of its FNC_VALUES.
  std::map<std::string, std::string> record_layouts() const {
    std::map<std::string, std::string> layouts;
    for (const Asap2Block* layout : module().blocks("RECORD_LAYOUT")) {
      const Asap2Fields fields(*layout, 1, {{"FNC_VALUES", 4}});
      layouts[fields.fixed(0).text] = fields.one("FNC_VALUES").at(1).text;
    }
    return layouts;
  }
  Asap2Block root;
};

TEST_F(A2lDescription, ParsesAndNamesThisModule) {
  const std::vector<test::Asap2Token> version = root.tokens();
  ASSERT_EQ(version.size(), 3u);
  EXPECT_EQ(version[0].text, "ASAP2_VERSION");
  EXPECT_EQ(module().tokens().at(0).text, "rths_coefficients") << "GET_ID type 1 names the A2L file";
  const Asap2Fields common(module().block("MOD_COMMON"), 1, {{"BYTE_ORDER", 1}, {"ALIGNMENT_BYTE", 1}, {"ALIGNMENT_WORD", 1},
                                                             {"ALIGNMENT_LONG", 1}, {"ALIGNMENT_FLOAT64_IEEE", 1}});
  EXPECT_EQ(common.one("BYTE_ORDER").at(0).text, "MSB_LAST") << "the image is little-endian";
  EXPECT_EQ(asap2_integer(common.one("ALIGNMENT_FLOAT64_IEEE").at(0)), alignof(double));
}

TEST_F(A2lDescription, GrammarRefusesBrokenFiles) {
  EXPECT_THROW(test::parse_asap2("/begin A x /end B"), std::runtime_error) << "mismatched /end";
  EXPECT_THROW(test::parse_asap2("/begin A \"open string /end A"), std::runtime_error);
  EXPECT_THROW(test::parse_asap2("/begin A /* open comment /end A"), std::runtime_error);
  EXPECT_THROW(test::parse_asap2("/begin A 0x1G /end A"), std::runtime_error) << "not a number";
  const Asap2Block ok = test::parse_asap2("/begin A x \"s\" /* c */ 0x10 /begin B 1 /end B /end A");
  EXPECT_EQ(ok.block("A").tokens().size(), 3u);
  EXPECT_EQ(asap2_integer(ok.block("A").tokens()[2]), 16u);
  EXPECT_THROW(Asap2Fields(ok.block("A"), 1, {}), std::runtime_error) << "an unexpected keyword";
}

TEST_F(A2lDescription, EveryCharacteristicSitsOnItsMemberWithItsSize) {
  const std::map<std::string, std::string> layouts = record_layouts();
  std::map<std::string, Member> described;
  for (const Asap2Block* characteristic : module().blocks("CHARACTERISTIC")) {
    // Name LongIdentifier Type Address Deposit MaxDiff Conversion LowerLimit UpperLimit
    const Asap2Fields fields(*characteristic, 9, kCharacteristicKeywords);
    const std::string name = fields.fixed(0).text;
    const std::string type = fields.fixed(2).text;
    ASSERT_TRUE(layouts.count(fields.fixed(4).text)) << name << ": no RECORD_LAYOUT " << fields.fixed(4).text;
    std::size_t count = 1;
    if (type == "VAL_BLK" || type == "ASCII") {  // ASCII: a string of NUMBER characters
      if (fields.has("MATRIX_DIM")) {
        count = 1;
        for (const auto& dimension : fields.one("MATRIX_DIM")) count *= asap2_integer(dimension);
      } else {
        count = asap2_integer(fields.one("NUMBER").at(0));
      }
    } else {
      ASSERT_EQ(type, "VALUE") << name;
    }
    const std::uint64_t address = asap2_integer(fields.fixed(3));
    ASSERT_GE(address, xcp::kCalibrationSegmentAddress) << name;
    described[name] = {std::size_t(address - xcp::kCalibrationSegmentAddress), count * datatype_size(layouts.at(fields.fixed(4).text))};
  }
  EXPECT_EQ(described.size(), kImageMembers.size());
  for (const auto& [name, member] : kImageMembers) {
    ASSERT_TRUE(described.count(name)) << name << " is missing from the A2L";
    EXPECT_EQ(described[name].offset, member.offset) << name << ": address";
    EXPECT_EQ(described[name].size, member.size) << name << ": size";
  }
  // Every byte of the image is described once, or is one of the reserved members.
  std::vector<int> covered(sizeof(CoefficientImage), 0);
  for (const auto& [name, member] : described)
    for (std::size_t i = member.offset; i < member.offset + member.size && i < covered.size(); ++i) ++covered[i];
  for (const auto& [name, member] : kImageReserved)
    for (std::size_t i = member.offset; i < member.offset + member.size; ++i) covered[i] += 10;
  for (std::size_t i = 0; i < covered.size(); ++i)
    EXPECT_TRUE(covered[i] == 1 || covered[i] == 10) << "image byte " << i << " described " << covered[i] % 10
                                                     << " times" << (covered[i] >= 10 ? " (reserved)" : "");
}

TEST_F(A2lDescription, LimitsAdmitEveryValueTheFirmwareAccepts) {
  const std::map<std::string, std::string> layouts = record_layouts();
  std::map<std::string, std::pair<double, double>> limits;
  std::map<std::string, std::string> datatype;
  for (const Asap2Block* characteristic : module().blocks("CHARACTERISTIC")) {
    const Asap2Fields fields(*characteristic, 9, kCharacteristicKeywords);
    limits[fields.fixed(0).text] = {asap2_number(fields.fixed(7)), asap2_number(fields.fixed(8))};
    datatype[fields.fixed(0).text] = layouts.at(fields.fixed(4).text);
  }
  auto admits = [&](const std::string& name, double value) {
    return limits.at(name).first <= value && value <= limits.at(name).second;
  };
  // Every combination of the flags the firmware knows (a designed image has 0x2, a bumpless
  // one 0x3), every strategy, every order and section count the layout holds.
  for (std::uint32_t flags = 0; flags <= kKnownCoefficientFlags; ++flags) {
    if ((flags & ~kKnownCoefficientFlags) == 0) {
      EXPECT_TRUE(admits("flags", flags)) << "flags " << flags;
    }
  }
  EXPECT_FALSE(admits("flags", kKnownCoefficientFlags + 1)) << "an unknown flag is refused at activation";
  for (int strategy = 0; strategy <= int(TrackingStrategy::h_infinity); ++strategy) EXPECT_TRUE(admits("strategy", strategy));
  EXPECT_TRUE(admits("controller_order", 0) && admits("controller_order", kMaxControllerOrder));
  EXPECT_FALSE(admits("controller_order", kMaxControllerOrder + 1));
  EXPECT_TRUE(admits("filter_sections", 0) && admits("filter_sections", kMaxFilterSections));
  EXPECT_FALSE(admits("filter_sections", kMaxFilterSections + 1));
  EXPECT_TRUE(admits("sample_rate_hz", kMinTickRateHz) && admits("sample_rate_hz", kMaxTickRateHz)) << "every rig's tick rate";
  // The scalar values of images the firmware accepts lie inside their limits.
  for (const CoefficientImage& image :
       {make_inner_loop_only_image(kThesisTickRateHz), test::linear_inverse(15.0, 0xFFFFFFFFu, kFlagBumpless)}) {
    for (const auto& [name, member] : kImageMembers) {
      if (member.size != datatype_size(datatype.at(name))) continue;  // arrays: checked through their type's range
      EXPECT_TRUE(admits(name, read_value(image, member.offset, datatype.at(name)))) << name;
    }
  }
}

TEST_F(A2lDescription, MeasurementsDescribeTheNodeStatusBlock) {
  std::map<std::string, Member> described;
  for (const Asap2Block* measurement : module().blocks("MEASUREMENT")) {
    // Name LongIdentifier Datatype Conversion Resolution Accuracy LowerLimit UpperLimit
    const Asap2Fields fields(*measurement, 8, kMeasurementKeywords);
    const std::uint64_t address = asap2_integer(fields.one("ECU_ADDRESS").at(0));
    ASSERT_GE(address, xcp::kNodeStatusAddress);
    described[fields.fixed(0).text] = {std::size_t(address - xcp::kNodeStatusAddress), datatype_size(fields.fixed(2).text)};
  }
  EXPECT_EQ(described.size(), kStatusMembers.size());
  for (const auto& [name, member] : kStatusMembers) {
    ASSERT_TRUE(described.count(name)) << name << " is missing from the A2L";
    EXPECT_EQ(described[name].offset, member.offset) << name;
    EXPECT_EQ(described[name].size, member.size) << name;
  }
}

TEST_F(A2lDescription, SegmentsPagesAndChecksumMatchTheNode) {
  // Name LongIdentifier PrgType MemoryType Attribute Address Size Offset x 5
  const Asap2Fields coefficients(segment("coefficients"), 12, {});
  EXPECT_EQ(asap2_integer(coefficients.fixed(5)), xcp::kCalibrationSegmentAddress);
  EXPECT_EQ(asap2_integer(coefficients.fixed(6)), sizeof(CoefficientImage));
  const Asap2Fields status(segment("node_status"), 12, {});
  EXPECT_EQ(asap2_integer(status.fixed(5)), xcp::kNodeStatusAddress);
  EXPECT_EQ(asap2_integer(status.fixed(6)), sizeof(xcp::NodeStatusBlock));

  const Asap2Block& xcp_segment = segment("coefficients").block("IF_DATA").block("SEGMENT");
  const Asap2Fields segment_fields(xcp_segment, 5, {});
  EXPECT_EQ(asap2_integer(segment_fields.fixed(0)), 0u) << "segment number (SET_CAL_PAGE segment 0)";
  EXPECT_EQ(asap2_integer(segment_fields.fixed(1)), 2u) << "pages";
  const Asap2Fields checksum(xcp_segment.block("CHECKSUM"), 1, {{"MAX_BLOCK_SIZE", 1}});
  EXPECT_EQ(checksum.fixed(0).text, "XCP_CRC_32");
  EXPECT_GE(asap2_integer(checksum.one("MAX_BLOCK_SIZE").at(0)), sizeof(CoefficientImage));
  std::map<std::uint64_t, std::string> write_access;
  for (const Asap2Block* page : xcp_segment.blocks("PAGE")) {
    const Asap2Fields fields(*page, 4, {{"INIT_SEGMENT", 1}});
    write_access[asap2_integer(fields.fixed(0))] = fields.fixed(3).text;
  }
  EXPECT_EQ(write_access[xcp::kActivePage], "XCP_WRITE_ACCESS_NOT_ALLOWED");
  EXPECT_EQ(write_access[xcp::kStagedPage], "XCP_WRITE_ACCESS_DONT_CARE");
}

// Both transport variants: the identifiers the tools default to, MAX_CTO/MAX_DTO, byte order,
// block mode with the node's MAX_BS, seed & key, and every OPTIONAL_CMD one the node answers.
TEST_F(A2lDescription, XcpConnectionDataMatchesTheNode) {
  const Asap2Block& if_data = module().block("IF_DATA");
  ASSERT_EQ(if_data.tokens().at(0).text, "XCP");
  const xcp::XcpCanIdentifiers identifiers;
  const xcp::XcpSlaveConfiguration node;
  auto check_protocol_layer = [&](const Asap2Block& layer, std::uint64_t max_cto) {
    // version, T1..T7, MAX_CTO, MAX_DTO, byte order, address granularity
    const Asap2Fields fields(layer, 12, kProtocolLayerKeywords);
    EXPECT_EQ(asap2_integer(fields.fixed(0)) >> 8, xcp::kProtocolLayerVersion);
    EXPECT_EQ(asap2_integer(fields.fixed(8)), max_cto);
    EXPECT_EQ(asap2_integer(fields.fixed(9)), max_cto);
    EXPECT_EQ(fields.fixed(10).text, "BYTE_ORDER_MSB_LAST");
    EXPECT_EQ(fields.fixed(11).text, "ADDRESS_GRANULARITY_BYTE");
    EXPECT_TRUE(fields.has("SLAVE")) << "slave block mode (UPLOAD)";
    EXPECT_EQ(asap2_integer(fields.one("MASTER").at(0)), node.max_block_size) << "MAX_BS";
    EXPECT_EQ(asap2_integer(fields.one("MASTER").at(1)), 0u) << "MIN_ST";
    EXPECT_FALSE(fields.one("SEED_AND_KEY_EXTERNAL_FUNCTION").at(0).text.empty());
    // Every optional command listed is answered by the node (not ERR_CMD_UNKNOWN), once unlocked.
    CalibrationPages pages;
    test::MemoryStore store;
    pages.boot(&store, make_inner_loop_only_image(kThesisTickRateHz), kThesisTickRateHz);
    xcp::XcpSlaveConfiguration configuration;
    configuration.tick_rate_hz = kThesisTickRateHz;
    configuration.calibration_protected = false;
    xcp::XcpSlave slave(pages, configuration);
    const std::uint8_t connect[2] = {xcp::CONNECT, 0};
    ASSERT_EQ(slave.handle(connect, 2), 1);
    int listed = 0;
    for (const auto& argument : fields.all("OPTIONAL_CMD")) {
      int code = -1;
      for (int c = 0; c < 256; ++c)
        if (argument.at(0).text == xcp::command_name(std::uint8_t(c))) code = c;
      ASSERT_GE(code, 0) << argument.at(0).text << " is not an XCP command";
      std::uint8_t command[8] = {std::uint8_t(code), 0, 0, 0, 0, 0, 0, 0};
      if (code == xcp::GET_SEED) command[2] = xcp::kResourceCalibrationPaging;
      if (code == xcp::UPLOAD || code == xcp::SHORT_UPLOAD || code == xcp::DOWNLOAD) command[1] = 1;
      if (code == xcp::SET_CAL_PAGE || code == xcp::GET_CAL_PAGE) command[1] = xcp::kPageModeXcp;
      const int responses = slave.handle(command, sizeof(command));
      const bool unknown = responses == 1 && slave.response(0).data[0] == xcp::kPidError &&
                           slave.response(0).data[1] == xcp::ERR_CMD_UNKNOWN;
      EXPECT_FALSE(unknown) << argument.at(0).text << " is listed but the node does not know it";
      ++listed;
    }
    EXPECT_EQ(listed, 12);
  };
  check_protocol_layer(if_data.block("PROTOCOL_LAYER"), 8);

  const std::vector<const Asap2Block*> transports = if_data.blocks("XCP_ON_CAN");
  ASSERT_EQ(transports.size(), 2u) << "classic CAN and CAN FD";
  int fd_variants = 0;
  for (const Asap2Block* transport : transports) {
    const Asap2Fields fields(*transport, 1, kXcpOnCanKeywords);
    EXPECT_EQ(asap2_integer(fields.one("CAN_ID_MASTER").at(0)), identifiers.command_id);
    EXPECT_EQ(asap2_integer(fields.one("CAN_ID_SLAVE").at(0)), identifiers.response_id);
    EXPECT_EQ(asap2_integer(fields.one("BAUDRATE").at(0)), 1000000u);
    if (transport->blocks("CAN_FD").empty()) {
      EXPECT_TRUE(transport->blocks("PROTOCOL_LAYER").empty()) << "classic: the module's protocol layer";
      continue;
    }
    ++fd_variants;
    const Asap2Fields fd(transport->block("CAN_FD"), 0, kCanFdKeywords);
    EXPECT_EQ(asap2_integer(fd.one("MAX_DLC").at(0)), 64u);
    EXPECT_GT(asap2_integer(fd.one("CAN_FD_DATA_TRANSFER_BAUDRATE").at(0)), 1000000u);
    check_protocol_layer(transport->block("PROTOCOL_LAYER"), xcp::kMaxCtoCanFd);
  }
  EXPECT_EQ(fd_variants, 1);
}

// The library the A2L names for seed & key computes the node's key (ASAM's two entry points).
TEST_F(A2lDescription, SeedAndKeyLibraryComputesTheNodesKey) {
  const Asap2Fields layer(module().block("IF_DATA").block("PROTOCOL_LAYER"), 12, kProtocolLayerKeywords);
  const std::string named = layer.one("SEED_AND_KEY_EXTERNAL_FUNCTION").at(0).text;
  const std::string built = RTHS_SEED_KEY_LIBRARY;
  ASSERT_EQ(built.substr(built.size() - named.size()), named) << "the A2L names the library the build makes";
  void* library = dlopen(built.c_str(), RTLD_NOW | RTLD_LOCAL);
  ASSERT_NE(library, nullptr) << dlerror();
  using Privileges = unsigned (*)(std::uint8_t*);
  using ComputeKey = unsigned (*)(std::uint8_t, std::uint8_t, const std::uint8_t*, std::uint8_t*, std::uint8_t*);
  auto privileges = reinterpret_cast<Privileges>(dlsym(library, "XCP_GetAvailablePrivileges"));
  auto compute = reinterpret_cast<ComputeKey>(dlsym(library, "XCP_ComputeKeyFromSeed"));
  ASSERT_NE(privileges, nullptr);
  ASSERT_NE(compute, nullptr);
  std::uint8_t available = 0;
  EXPECT_EQ(privileges(&available), 0u);
  EXPECT_EQ(available, xcp::kResourceCalibrationPaging);
  for (const std::uint32_t seed : {0u, 1u, 0xDEADBEEFu, 0x12345678u}) {
    const std::uint8_t seed_bytes[4] = {std::uint8_t(seed), std::uint8_t(seed >> 8), std::uint8_t(seed >> 16), std::uint8_t(seed >> 24)};
    std::uint8_t key[8] = {};
    std::uint8_t key_length = sizeof(key);
    ASSERT_EQ(compute(xcp::kResourceCalibrationPaging, 4, seed_bytes, &key_length, key), 0u);
    ASSERT_EQ(key_length, 4);
    const std::uint32_t expected = xcp::key_from_seed(seed, xcp::kDefaultSeedKeySecret);
    EXPECT_EQ(std::uint32_t(key[0]) | (std::uint32_t(key[1]) << 8) | (std::uint32_t(key[2]) << 16) | (std::uint32_t(key[3]) << 24),
              expected);
  }
  std::uint8_t key[4], key_length = 4;
  const std::uint8_t seed[4] = {};
  EXPECT_NE(compute(xcp::kResourceDaq, 4, seed, &key_length, key), 0u) << "only CAL/PAG";
  EXPECT_NE(compute(xcp::kResourceCalibrationPaging, 3, seed, &key_length, key), 0u) << "a 3-byte seed";
  key_length = 3;
  EXPECT_NE(compute(xcp::kResourceCalibrationPaging, 4, seed, &key_length, key), 0u) << "no room for the key";
  dlclose(library);
}

}  // namespace
}  // namespace rths
