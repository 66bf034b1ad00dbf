// The tick's telemetry ring (firmware/core/spsc_ring.hpp), on the host: order, the overflow
// count of a full ring (the producer never waits), and a producer and a consumer thread
// racing over 2 million elements with nothing lost, duplicated or reordered that is not
// counted as an overflow.
#include "firmware/core/spsc_ring.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <thread>

namespace rths {
namespace {

TEST(SpscRing, KeepsOrderAndCountsWhatAFullRingDrops) {
  SpscRing<std::uint32_t, 8> ring;
  std::uint32_t value = 0;
  EXPECT_FALSE(ring.pop(value));
  for (std::uint32_t i = 0; i < 8; ++i) EXPECT_TRUE(ring.push(i));
  EXPECT_FALSE(ring.push(100));  // full: dropped, counted
  EXPECT_FALSE(ring.push(101));
  EXPECT_EQ(ring.overflows(), 2u);
  EXPECT_EQ(ring.size(), 8u);
  for (std::uint32_t i = 0; i < 8; ++i) {
    ASSERT_TRUE(ring.pop(value));
    EXPECT_EQ(value, i);
  }
  EXPECT_FALSE(ring.pop(value));
  // Around the end of the storage several times.
  for (std::uint32_t i = 0; i < 100; ++i) {
    EXPECT_TRUE(ring.push(i));
    ASSERT_TRUE(ring.pop(value));
    EXPECT_EQ(value, i);
  }
  EXPECT_EQ(ring.pushed(), 108u);
}

TEST(SpscRing, ProducerAndConsumerThreadsLoseNothingUncounted) {
  static SpscRing<std::uint64_t, 64> ring;
  constexpr std::uint64_t kCount = 2000000;
  std::uint64_t received = 0, out_of_order = 0, last = 0;
  std::thread consumer([&] {
    std::uint64_t value = 0;
    while (last != kCount) {
      if (!ring.pop(value)) continue;
      if (value <= last) ++out_of_order;
      last = value;
      ++received;
    }
  });
  std::uint64_t failed_pushes = 0, lost = 0;
  for (std::uint64_t i = 1; i <= kCount; ++i) {
    if (ring.push(i)) continue;
    ++failed_pushes;
    // The last element must arrive (the consumer stops on it): it is retried until it fits;
    // any other dropped element is lost to the consumer.
    if (i == kCount) {
      --i;
    } else {
      ++lost;
    }
  }
  consumer.join();
  EXPECT_EQ(out_of_order, 0u);
  EXPECT_EQ(ring.overflows(), failed_pushes);
  EXPECT_EQ(received, kCount - lost);
  std::printf("2e6 elements through a 64-slot ring: %llu failed pushes (counted), %llu lost\n",
              static_cast<unsigned long long>(failed_pushes), static_cast<unsigned long long>(lost));
}

}  // namespace
}  // namespace rths
