// The QEMU images' fault-injection arguments (bsp/mps2-an386/timing_fault_injection.hpp): what
// they mean, and that anything else is refused with the word named.
#include "bsp/mps2-an386/timing_fault_injection.hpp"

#include <gtest/gtest.h>

#include <string>

namespace rths::target {
namespace {

TEST(TimingFaultInjection, NoArgumentsInjectNothing) {
  TimingFaultInjection faults;
  const char* problem = "x";
  ASSERT_TRUE(parse_timing_faults("", faults, problem));
  EXPECT_EQ(problem, nullptr);
  EXPECT_EQ(faults.long_tick, TimingFaultInjection::kNone);
  EXPECT_EQ(faults.stalled_tick, TimingFaultInjection::kNone);
  EXPECT_EQ(faults.ticks, TimingFaultInjection::kNone);
  for (std::uint32_t k = 0; k < 100; ++k) EXPECT_EQ(faults.extra_periods_programmed_at(k), 0u);
}

TEST(TimingFaultInjection, ParsesEachFaultAndProgramsTheStallTwoInterruptsAhead) {
  TimingFaultInjection faults;
  const char* problem = nullptr;
  ASSERT_TRUE(parse_timing_faults("long-tick=2000:120  stall=2500:3 ticks=3000", faults, problem));
  EXPECT_EQ(faults.long_tick, 2000u);
  EXPECT_EQ(faults.long_tick_percent, 120u);
  EXPECT_EQ(faults.stalled_tick, 2500u);
  EXPECT_EQ(faults.stall_periods, 3u);
  EXPECT_EQ(faults.ticks, 3000u);
  // Interrupt k sets the period from tick k+1 to k+2: the one before tick 2500 is set at 2498.
  EXPECT_EQ(faults.extra_periods_programmed_at(2498), 3u);
  EXPECT_EQ(faults.extra_periods_programmed_at(2497), 0u);
  EXPECT_EQ(faults.extra_periods_programmed_at(2499), 0u);
}

TEST(TimingFaultInjection, RefusesUnknownAndMalformedWordsNamingThem) {
  const char* bad[] = {"long-tick=5", "long-tick=a:1", "stall=10:601", "stall=1:2", "ticks=", "tick=5",
                       "ticks=5x", "ticks=99999999999"};
  for (const char* line : bad) {
    TimingFaultInjection faults;
    const char* problem = nullptr;
    EXPECT_FALSE(parse_timing_faults(line, faults, problem)) << line;
    ASSERT_NE(problem, nullptr) << line;
    EXPECT_EQ(std::string(problem), std::string(line)) << line;
  }
  TimingFaultInjection faults;
  const char* problem = nullptr;
  EXPECT_FALSE(parse_timing_faults("ticks=10 bogus", faults, problem));
  EXPECT_EQ(std::string(problem), "bogus");
}

}  // namespace
}  // namespace rths::target
