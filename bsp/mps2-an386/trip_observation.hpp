#pragma once
#include <cstdint>

#include "firmware/tick/tick_record.hpp"
// What an image reports about a trip, from the tick records as telemetry sees them: the first
// tripped tick, the DAC code the tick before it wrote, and how often the DAC left that code
// afterwards (0 for the "hold" reaction: the actuator stays where it was).
namespace rths::target {

struct TripObservation {
  static constexpr std::uint32_t kNever = 0xFFFFFFFFu;
  std::uint32_t trip_tick = kNever;
  std::int32_t dac_before_trip = 0;
  std::uint32_t dac_changes_after_trip = 0;

  void add(const TickRecord& record) {
    if (trip_tick == kNever) {
      if (record.safety_state == SafetyState::tripped) {
        trip_tick = record.tick;
        if (record.dac_counts != last_dac_) ++dac_changes_after_trip;
        dac_before_trip = last_dac_;
      }
    } else if (record.dac_counts != dac_before_trip) {
      ++dac_changes_after_trip;
    }
    last_dac_ = record.dac_counts;
  }

 private:
  std::int32_t last_dac_ = 0;
};

}  // namespace rths::target
