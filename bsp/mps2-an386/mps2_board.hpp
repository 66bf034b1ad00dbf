#pragma once
#include <cstdint>

#include "bsp/specimen/emulated_rig.hpp"
#include "bsp/specimen/run_summary.hpp"
#include "firmware/tick/tick_record.hpp"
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
namespace rths::target {

class Mps2Board {
 public:
  explicit Mps2Board(EmulatedRig& rig) : rig_(rig) {}

  AdcFrame read_adc() { return sampled_; }
  InterlockInputs read_interlock_inputs() { return rig_.interlock_inputs; }
  void write_dac(std::int32_t counts) { rig_.write_dac(counts); }
  void write_interlock_outputs(const InterlockOutputs& outputs) { rig_.interlock_outputs = outputs; }
  void record(const TickRecord& record) { last_record_ = record; }

  void sample_sensors() { sampled_ = rig_.read_adc(); }
  void publish_record() { summary.add(last_record_); }

  RunSummary summary;

 private:
  EmulatedRig& rig_;
  AdcFrame sampled_{};
  TickRecord last_record_{};
};

}  // namespace rths::target
