// The table-driven CRC-32 the RTOS tick checks sets with equals the project's bitwise one
// (zlib's) on known strings and on random data of every length up to 300 bytes.
#include "firmware/core/crc32_table.hpp"

#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "firmware/core/crc32.hpp"

namespace rths {
namespace {

TEST(Crc32Table, EqualsTheBitwiseCrc) {
  EXPECT_EQ(crc32_by_table("123456789", 9), 0xCBF43926u);  // the CRC-32 check value
  EXPECT_EQ(crc32_by_table("", 0), 0u);
  std::mt19937 random(15);
  std::vector<unsigned char> data(300);
  for (std::size_t length = 0; length <= data.size(); ++length) {
    for (auto& b : data) b = static_cast<unsigned char>(random());
    ASSERT_EQ(crc32_by_table(data.data(), length), crc32(data.data(), length)) << length;
    ASSERT_EQ(crc32_by_table(data.data(), length, 0x12345678u), crc32(data.data(), length, 0x12345678u)) << length;
  }
}

}  // namespace
}  // namespace rths
