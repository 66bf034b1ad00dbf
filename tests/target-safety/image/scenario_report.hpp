#pragma once
#include <cstdint>
#include <new>

#include "bsp/mps2-an386/text_line.hpp"
#include "firmware/tick/control_tick.hpp"
#include "tests/safety/fault_board.hpp"
#include "tests/safety/fault_scenarios.hpp"
#include "tests/safety/random_fault_sequences.hpp"
#include "tests/safety/scenario_verdict.hpp"
#include "tests/safety/thesis_actuator.hpp"
// The safety scenarios as one report, the same code on the target image and on the host, so
// that tests/target-safety/ can compare the two line by line: every fault scenario
// (kFaultScenarios) judged by scenario_verdict, then a seeded batch of random fault
// sequences on the full tick, then one summary line. `print` takes a NUL-terminated line
// (without the newline). Returns whether everything passed.
namespace rths::safety_test {

// The actuator's physical limits, as the host's EveryFault test uses them.
constexpr double kHalfStroke = kThesisActuatorHalfStroke;
constexpr double kForceCapacity = kThesisActuatorForceCapacity;

// The converters' scale, as the host's Bench computes it (tests/safety/thesis_setup.hpp).
inline double units_per_count(const ChannelCalibration& calibration) {
  return calibration.units_per_volt * kAdcFullScaleVolts / double(1 << (kAdcBits - 1));
}

// The emulated rig, its fault board and a tick on it, built anew in fixed storage (no heap)
// for every scenario: each scenario starts from power-up, as the host's EveryFault test does
// with a fresh Bench. (A reused tick keeps the previous scenario's last command on purpose,
// which the invariant checker, starting from 0, would count as one over-rate step; the
// fault board's noise generator would also be in another state.) Holds the board's 512 KiB
// ground-motion buffer: make it static.
class ScenarioBench {
 public:
  ScenarioBench() = default;
  ScenarioBench(const ScenarioBench&) = delete;
  ScenarioBench& operator=(const ScenarioBench&) = delete;
  // No destructor: the bench lives as long as the program, and a non-trivial one would make
  // a static instance register an exit handler (which the bare-metal image does not link).

  void rebuild(const RigConfiguration& configuration) {
    destroy();
    rig_ = new (rig_storage_) EmulatedRig();
    board_ = new (board_storage_) FaultBoard(*rig_, units_per_count(configuration.displacement_sensor),
                                             units_per_count(configuration.force_sensor));
    ground_motion_ = new (ground_motion_storage_) GroundMotionBuffer();
    tick_ = new (tick_storage_) ControlTick<FaultBoard>(*board_, *ground_motion_);
  }
  EmulatedRig& rig() { return *rig_; }
  FaultBoard& board() { return *board_; }
  ControlTick<FaultBoard>& tick() { return *tick_; }

 private:
  void destroy() {
    if (tick_) tick_->~ControlTick<FaultBoard>();
    if (ground_motion_) ground_motion_->~GroundMotionBuffer();
    if (board_) board_->~FaultBoard();
    if (rig_) rig_->~EmulatedRig();
    tick_ = nullptr;
    ground_motion_ = nullptr;
    board_ = nullptr;
    rig_ = nullptr;
  }
  alignas(EmulatedRig) unsigned char rig_storage_[sizeof(EmulatedRig)];
  alignas(FaultBoard) unsigned char board_storage_[sizeof(FaultBoard)];
  alignas(GroundMotionBuffer) unsigned char ground_motion_storage_[sizeof(GroundMotionBuffer)];
  alignas(ControlTick<FaultBoard>) unsigned char tick_storage_[sizeof(ControlTick<FaultBoard>)];
  EmulatedRig* rig_ = nullptr;
  FaultBoard* board_ = nullptr;
  GroundMotionBuffer* ground_motion_ = nullptr;
  ControlTick<FaultBoard>* tick_ = nullptr;
};

// Small enough for QEMU (about 4 s of virtual time), the same case length as the host's test.
constexpr std::uint64_t kRandomCases = 50;
constexpr std::uint32_t kRandomCaseTicks = 400;

// `ground` (setup.ground_acceleration) is scaled in place for the random batch, as the host's
// random test does (ten times the record, so that short cases from the record's start move).
template <class Print>
bool run_scenario_report(ScenarioSetup& setup, ScenarioBench& bench, Print print) {
  const CommandLimits& limits = setup.rig.limits;
  int failed_scenarios = 0;
  for (int i = 0; i < kFaultScenarioCount; ++i) {
    const FaultScenario& scenario = kFaultScenarios[i];
    bench.rebuild(setup.rig);
    const ScenarioResult r = run_fault_scenario(setup, scenario, bench.tick(), bench.rig(), bench.board());
    const std::uint32_t verdict = scenario_verdict(scenario, r, limits, kHalfStroke, kForceCapacity);
    if (verdict != 0) ++failed_scenarios;
    // The verdict first (what the test checks), then the measured numbers that the host and
    // the target must agree on exactly (IEEE doubles on both).
    target::TextLine line;
    line.text("scenario ").text(scenario.name).text(" verdict ").unsigned_decimal(verdict);
    line.text(" latency ").unsigned_decimal(r.latency).text(" safe_state_after ").unsigned_decimal(r.safe_state_after);
    line.text(" ticks ").unsigned_decimal(r.invariants.ticks).text(" largest_step ").general(r.invariants.largest_step, 9);
    print(line.c_str());
  }

  // One bench for the whole batch, as the host's random test has (each case starts where the
  // previous one left the tick: run_random_tick_case allows for it).
  for (std::uint32_t k = 0; k < setup.ground_samples; ++k) setup.ground_acceleration[k] *= 10.0;
  bench.rebuild(setup.rig);
  EmulatedRig& rig = bench.rig();
  ControlTick<FaultBoard>& tick = bench.tick();
  FaultBoard& board = bench.board();
  std::uint64_t random_ticks = 0, trips = 0, violations = 0, bad_resets = 0, short_cases = 0;
  bool random_ready = rig.configure(setup.emulated) == Status::ok &&
                      tick.configure(setup.rig, setup.structure, setup.coefficients) == Status::ok &&
                      tick.ground_motion().load(setup.ground_acceleration, setup.ground_samples) == Status::ok;
  for (std::uint64_t seed = 1; random_ready && seed <= kRandomCases; ++seed) {
    const RandomCaseResult r = run_random_tick_case(seed, setup, tick, rig, board, kRandomCaseTicks);
    if (r.invariants.ticks != kRandomCaseTicks) ++short_cases;  // configuration refused
    random_ticks += r.invariants.ticks;
    trips += r.trips;
    violations += r.invariants.violations;
    bad_resets += r.accepted_resets_with_latched_cause_present;
  }
  const bool random_pass = random_ready && short_cases == 0 && violations == 0 && bad_resets == 0;
  {
    target::TextLine line;
    line.text("random cases ").unsigned_decimal(random_ready ? kRandomCases : 0).text(" ticks ").unsigned_decimal(random_ticks);
    line.text(" trips ").unsigned_decimal(trips).text(" violations ").unsigned_decimal(violations);
    line.text(" bad_resets ").unsigned_decimal(bad_resets).text(" short_cases ").unsigned_decimal(short_cases);
    line.text(" verdict ").unsigned_decimal(random_pass ? 0 : 1);
    print(line.c_str());
  }
  const bool pass = failed_scenarios == 0 && random_pass;
  {
    target::TextLine line;
    line.text("scenarios ").unsigned_decimal(kFaultScenarioCount).text(" failed ").unsigned_decimal(failed_scenarios);
    line.text(pass ? " PASS" : " FAIL");
    print(line.c_str());
  }
  return pass;
}

}  // namespace rths::safety_test
