#pragma once
#include <cstdint>

#include "tests/safety/fault_scenarios.hpp"
#include "tests/safety/thesis_actuator.hpp"
// The pass/fail rules of a fault scenario, in one place: the host's EveryFault and
// EveryFaultInQ31 (tests/safety/) judge by them, and so does the image that runs the scenarios
// on the target (tests/target-safety/image/), which prints one line per scenario. A plain
// function, portable to the target. Each failed rule sets one bit.
namespace rths::safety_test {

enum VerdictBit : std::uint32_t {
  kNotDetected = 1u << 0,
  kExpectedCauseNotLatched = 1u << 1,
  kTooLate = 1u << 2,
  kNotTripped = 1u << 3,
  kReactionTooWeak = 1u << 4,
  kInterlockOutputsWrong = 1u << 5,
  kSafeStateNotReached = 1u << 6,
  kSafeStateTooLate = 1u << 7,
  kLatchNotHeld = 1u << 8,
  kResetAcceptedWhileActive = 1u << 9,
  kCauseStillPresentAfterClearing = 1u << 10,
  kResetAnswerWrong = 1u << 11,
  kRestartFailed = 1u << 12,
  kInvariantViolated = 1u << 13,
  kActuatorPastItsLimits = 1u << 14,
};
inline constexpr int kVerdictRuleCount = 15;

// The rule a bit stands for, for the tests' messages and the image's lines.
inline const char* verdict_rule_name(std::uint32_t bit) {
  switch (bit) {
    case kNotDetected: return "not_detected";
    case kExpectedCauseNotLatched: return "expected_cause_not_latched";
    case kTooLate: return "detected_too_late";
    case kNotTripped: return "not_tripped_at_detection";
    case kReactionTooWeak: return "reaction_weaker_than_configured";
    case kInterlockOutputsWrong: return "interlock_outputs_wrong";
    case kSafeStateNotReached: return "safe_state_not_reached";
    case kSafeStateTooLate: return "safe_state_too_late";
    case kLatchNotHeld: return "latch_not_held";
    case kResetAcceptedWhileActive: return "reset_accepted_while_active";
    case kCauseStillPresentAfterClearing: return "cause_still_present_after_clearing";
    case kResetAnswerWrong: return "reset_answer_wrong";
    case kRestartFailed: return "restart_failed";
    case kInvariantViolated: return "invariant_violated";
    case kActuatorPastItsLimits: return "actuator_past_its_limits";
  }
  return "unknown_rule";
}

// `half_stroke` and `force_capacity`: the actuator's physical limits (the thesis's:
// tests/safety/thesis_actuator.hpp).
inline std::uint32_t scenario_verdict(const FaultScenario& scenario, const ScenarioResult& r,
                                      const CommandLimits& limits, double half_stroke, double force_capacity) {
  std::uint32_t failed = 0;
  if (r.status != Status::ok || !r.detected) return kNotDetected;
  const LimitAction action = limits.action[static_cast<int>(scenario.expected)];
  if (!r.expected_latched) failed |= kExpectedCauseNotLatched;
  if (r.latency > scenario.detect_within) failed |= kTooLate;
  if (r.state_at_detection != SafetyState::tripped) failed |= kNotTripped;
  if (r.reaction < action) failed |= kReactionTooWeak;
  if ((r.reaction >= LimitAction::interlock && !r.program_hold_at_detection) ||
      r.hydraulics_off_at_detection != (r.reaction == LimitAction::hydraulics_off))
    failed |= kInterlockOutputsWrong;
  if (!r.safe_state_reached) failed |= kSafeStateNotReached;
  if (r.safe_state_after > r.safe_state_bound) failed |= kSafeStateTooLate;
  if (!r.latch_held) failed |= kLatchNotHeld;
  if (r.reset_while_active != CommandResult::refused_cause_active) failed |= kResetAcceptedWhileActive;
  // After the fault is removed only the numerical substructure's lost state may persist.
  const std::uint32_t persisting = r.active_at_reset & r.latched_at_reset;
  const std::uint32_t substructure_lost = cause_bit(TripCause::divergence) | cause_bit(TripCause::non_finite);
  if (scenario.clears) {
    if ((r.active_at_reset & cause_bit(scenario.expected)) != 0 || (persisting & ~substructure_lost) != 0)
      failed |= kCauseStillPresentAfterClearing;
    const CommandResult expected = persisting == 0 ? CommandResult::accepted : CommandResult::refused_cause_active;
    if (r.reset_after_clear != expected) failed |= kResetAnswerWrong;
    if (persisting == 0 &&
        (r.state_after_reset != SafetyState::safe || r.arm_result != CommandResult::accepted ||
         r.start_result != CommandResult::accepted ||
         !(r.state_after_resume == SafetyState::running || r.state_after_resume == SafetyState::tripped)))
      failed |= kRestartFailed;
  } else if (r.reset_after_clear != CommandResult::refused_cause_active) {
    failed |= kResetAnswerWrong;
  }
  if (r.invariants.violations != 0) failed |= kInvariantViolated;
  if (r.peak_true_displacement >= half_stroke || r.peak_true_force >= force_capacity) failed |= kActuatorPastItsLimits;
  return failed;
}

}  // namespace rths::safety_test
