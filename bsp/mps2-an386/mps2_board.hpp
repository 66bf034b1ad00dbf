#pragma once
#include <cstdint>

#include "bsp/specimen/emulated_rig.hpp"
#include "bsp/mps2-an386/trip_observation.hpp"
#include "bsp/specimen/run_summary.hpp"
#include "firmware/tick/tick_record.hpp"
#include "firmware/tick/tick_watchdog.hpp"
// The QEMU board as the tick sees it. QEMU's mps2 has no ADC, DAC or interlock lines, so they
// are the replay rig's: the same simulated specimen that the host-emulation board runs
// (bsp/specimen), compiled into the image. Telemetry goes into the run summary that the image
// prints at the end.
//
// The replay rig and the telemetry are not the firmware, so the ISR keeps their cost out of
// the measured tick (bsp/mps2-an386/main.cpp): the rig's converters are sampled after the rig
// has advanced, at the period boundary, as a sample-and-hold ADC would (sample_sensors), and
// the tick's record is summarised after the tick (publish_record). The order of the rig's
// noise draws is the same as if the tick sampled them itself, so the run is bit-identical.
//
// The tick watchdog's inputs (tick_overrun, missed_ticks) are the board's own: the interrupt
// time-stamps each tick's start and end on the free-running CMSDK timer 1 (`watchdog`).
namespace rths::target {

class Mps2Board {
 public:
  explicit Mps2Board(EmulatedRig& rig) : rig_(rig) {}

  AdcFrame read_adc() { return sampled_; }
  InterlockInputs read_interlock_inputs() {
    InterlockInputs lines = rig_.interlock_inputs;
    watchdog.fill(lines);
    return lines;
  }
  void write_dac(std::int32_t counts) { rig_.write_dac(counts); }
  void write_interlock_outputs(const InterlockOutputs& outputs) { rig_.interlock_outputs = outputs; }
  void record(const TickRecord& record) { last_record_ = record; }

  void sample_sensors() { sampled_ = rig_.read_adc(); }
  void publish_record() { publish(last_record_); }
  const TickRecord& last_record() const { return last_record_; }
  // Telemetry: the summary and what a trip did (the FreeRTOS image calls it from its task).
  void publish(const TickRecord& record) {
    summary.add(record);
    trip.add(record);
  }

  RunSummary summary;
  TripObservation trip;
  TickWatchdog watchdog;

 private:
  EmulatedRig& rig_;
  AdcFrame sampled_{};
  TickRecord last_record_{};
};

}  // namespace rths::target
