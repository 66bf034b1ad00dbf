#pragma once
#include <vector>

#include "bsp/specimen/emulated_rig.hpp"
#include "bsp/specimen/run_summary.hpp"
#include "firmware/tick/tick_watchdog.hpp"
#include "firmware/tick/tick_record.hpp"
// The Linux host-emulation board: the tick's ADC, DAC and interlock lines are the emulated
// rig's, and every tick's record goes to a history in memory (reserved before the run, so the
// lockstep loop does not allocate). The tick watchdog's inputs come from the board's own
// clock (lockstep: virtual time; paced: CLOCK_MONOTONIC), see lockstep_emulation.cpp.
namespace rths {

class HostBoard {
 public:
  explicit HostBoard(EmulatedRig& rig) : rig_(rig) {}

  AdcFrame read_adc() { return rig_.read_adc(); }
  InterlockInputs read_interlock_inputs() {
    InterlockInputs lines = rig_.interlock_inputs;
    watchdog.fill(lines);
    return lines;
  }
  void write_dac(std::int32_t counts) { rig_.write_dac(counts); }
  void write_interlock_outputs(const InterlockOutputs& outputs) { rig_.interlock_outputs = outputs; }
  void record(const TickRecord& record) {
    summary.add(record);
    if (history.size() < history.capacity()) {
      history.push_back(record);
      true_displacement.push_back(rig_.displacement());
    }
  }

  RunSummary summary;
  TickWatchdog watchdog;  // tick_started / tick_finished by the loop that runs the ticks
  std::vector<TickRecord> history;         // reserve() it to the ticks to be kept
  std::vector<double> true_displacement;   // the specimen's real displacement at each ADC sample

 private:
  EmulatedRig& rig_;
};

}  // namespace rths
