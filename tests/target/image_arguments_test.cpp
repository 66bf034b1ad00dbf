// The QEMU images' arguments (test hooks and run mode) (bsp/mps2-an386/image_arguments.hpp): what
// they mean, and that anything else is refused with the word named.
#include "bsp/mps2-an386/image_arguments.hpp"

#include <gtest/gtest.h>

#include <string>

namespace rths::target {
namespace {

TEST(ImageArguments, NoArgumentsInjectNothing) {
  ImageArguments faults;
  const char* problem = "x";
  ASSERT_TRUE(parse_image_arguments("", faults, problem));
  EXPECT_EQ(problem, nullptr);
  // QEMU's command line without arg=: the -kernel path alone, the program's name.
  ASSERT_TRUE(parse_image_arguments("/build/rths-mps2-an386.elf", faults, problem));
  EXPECT_EQ(faults.long_tick, ImageArguments::kNone);
  EXPECT_EQ(faults.stalled_tick, ImageArguments::kNone);
  EXPECT_EQ(faults.ticks, ImageArguments::kNone);
  EXPECT_FALSE(faults.stress);
  for (std::uint32_t k = 0; k < 100; ++k) EXPECT_EQ(faults.extra_periods_programmed_at(k), 0u);
}

TEST(ImageArguments, ParsesEachFaultAndProgramsTheStallTwoInterruptsAhead) {
  ImageArguments faults;
  const char* problem = nullptr;
  ASSERT_TRUE(parse_image_arguments("image.elf long-tick=2000:120  stall=2500:3 ticks=3000 stress hold=77", faults, problem));
  EXPECT_TRUE(faults.stress);
  EXPECT_EQ(faults.hold_tick, 77u);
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

TEST(ImageArguments, RefusesUnknownAndMalformedWordsNamingThem) {
  const char* bad[] = {"long-tick=5", "long-tick=a:1", "stall=10:601", "stall=1:2", "ticks=", "tick=5",
                       "ticks=5x", "ticks=99999999999", "stressed", "hold="};
  for (const char* line : bad) {
    ImageArguments faults;
    const char* problem = nullptr;
    const std::string command_line = std::string("image.elf ") + line;  // outlives `problem`
    EXPECT_FALSE(parse_image_arguments(command_line.c_str(), faults, problem)) << line;
    ASSERT_NE(problem, nullptr) << line;
    EXPECT_EQ(std::string(problem), std::string(line)) << line;
  }
  ImageArguments faults;
  const char* problem = nullptr;
  EXPECT_FALSE(parse_image_arguments("image.elf ticks=10 bogus", faults, problem));
  EXPECT_EQ(std::string(problem), "bogus");
}

}  // namespace
}  // namespace rths::target
