// Seeded random fault sequences (property-based): thousands of short cases; on every tick the
// command is finite, inside +-max_command (and the DAC counts inside the counts of that),
// steps by at most the rate limit, and "tripped" is left only through an accepted reset, which
// is never accepted while a latched cause is present.
#include <gtest/gtest.h>

#include <cstdio>
#include <string>
#include <tuple>

#include "tests/safety/random_fault_sequences.hpp"
#include "tests/safety/thesis_setup.hpp"

namespace rths::safety_test {
namespace {

// A case's invariants: none violated, and no reset accepted while a latched cause was present.
::testing::AssertionResult kept_the_invariants(const RandomCaseResult& r) {
  if (r.invariants.violations != 0)
    return ::testing::AssertionFailure() << "non-finite " << r.invariants.non_finite_commands << ", outside "
                                         << r.invariants.commands_outside_limits << ", rate "
                                         << r.invariants.steps_over_rate_limit << ", exits "
                                         << r.invariants.exits_from_tripped_without_reset;
  if (r.accepted_resets_with_latched_cause_present != 0)
    return ::testing::AssertionFailure() << r.accepted_resets_with_latched_cause_present
                                         << " resets accepted with a latched cause present";
  return ::testing::AssertionSuccess();
}

// What a batch of cases exercised (so that a test can show it exercised what it claims).
struct Totals {
  std::uint64_t ticks = 0, trips = 0, accepted = 0, refused = 0, running = 0;
  void add(const RandomCaseResult& r) {
    ticks += r.invariants.ticks;
    trips += r.trips;
    accepted += r.resets_accepted;
    refused += r.resets_refused;
    running += r.ticks_running;
  }
  void print(const char* what, int cases) const {
    std::printf("[safety] %s: %d cases, %llu ticks, %llu trips, %llu resets accepted, %llu refused, %llu ticks running\n",
                what, cases, (unsigned long long)ticks, (unsigned long long)trips, (unsigned long long)accepted,
                (unsigned long long)refused, (unsigned long long)running);
  }
};

TEST(RandomFaultSequences, SupervisorAloneKeepsTheInvariants) {
  const auto setup = thesis_setup();
  CommandLimits limits = setup->scenario.rig.limits;
  Totals totals;
  for (std::uint64_t seed = 1; seed <= 5000; ++seed) {
    CommandLimits case_limits = limits;
    case_limits.start_on_configure = (seed % 2) == 0;
    const RandomCaseResult r = run_random_supervisor_case(seed, case_limits, 300);
    ASSERT_TRUE(kept_the_invariants(r)) << "seed " << seed;
    totals.add(r);
  }
  totals.print("supervisor", 5000);
  // The sequences exercise what they claim to: trips, refused and accepted resets, running.
  EXPECT_GT(totals.trips, 5000u);
  EXPECT_GT(totals.accepted, 1000u);
  EXPECT_GT(totals.refused, 1000u);
  EXPECT_GT(totals.running, 10000u);
}

// Once with each controller of kThesisTestFiles, in each arithmetic of the filter and
// controller (the build's floating point, and Q31 as the fixed-point image runs them).
template <class Arithmetic>
void full_tick_keeps_the_invariants(int file, const char* arithmetic) {
  auto setup = thesis_setup(kThesisTestFiles[file]);
  // Ten times the record's scale, so that short cases from the record's start still move.
  for (double& a : setup->ground) a *= 10.0;
  Bench<Arithmetic> bench(setup->scenario.rig);
  ASSERT_EQ(bench.start(setup->scenario), Status::ok);
  Totals totals;
  for (std::uint64_t seed = 1; seed <= 2000; ++seed) {
    const RandomCaseResult r =
        run_random_tick_case(seed, setup->scenario, *bench.tick, bench.emulated_rig, bench.board, 400);
    ASSERT_EQ(r.invariants.ticks, 400u) << "seed " << seed << ": configuration refused";
    ASSERT_TRUE(kept_the_invariants(r)) << "seed " << seed;
    totals.add(r);
  }
  totals.print((std::string(kThesisControllerNames[file]) + " (" + arithmetic + ") full tick").c_str(), 2000);
  EXPECT_GT(totals.trips, 2000u);
  EXPECT_GT(totals.accepted, 200u);
  EXPECT_GT(totals.refused, 200u);
  EXPECT_GT(totals.running, 10000u);
}

// (test file, Q31?)
class RandomFaultSequencesOnTheRig : public ::testing::TestWithParam<std::tuple<int, bool>> {};

TEST_P(RandomFaultSequencesOnTheRig, FullTickKeepsTheInvariants) {
  const int file = std::get<0>(GetParam());
  if (std::get<1>(GetParam())) {
    full_tick_keeps_the_invariants<Q31Arithmetic>(file, "Q31");
  } else {
    full_tick_keeps_the_invariants<FloatingPointArithmetic>(file, "floating point");
  }
}

INSTANTIATE_TEST_SUITE_P(Safety, RandomFaultSequencesOnTheRig,
                         ::testing::Combine(::testing::Range(0, kThesisTestFileCount), ::testing::Bool()),
                         [](const ::testing::TestParamInfo<std::tuple<int, bool>>& info) {
                           return std::string(kThesisControllerNames[std::get<0>(info.param)]) +
                                  (std::get<1>(info.param) ? "_Q31" : "");
                         });

}  // namespace
}  // namespace rths::safety_test
