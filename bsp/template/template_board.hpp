#pragma once
#include <cstdint>

#include "drivers/adc/adc_frame.hpp"
#include "drivers/interlock/sc6000_interlock.hpp"
#include "firmware/tick/board_contract.hpp"
#include "firmware/tick/tick_record.hpp"
// The smallest board the tick runs on: the port to copy when a new board starts
// (docs/architecture.md, "Adding a board"). Every member is what the board contract
// (firmware/tick/board_contract.hpp) asks for, and each says what a real port puts there.
//
// This template has no hardware, so its converters are a loopback: the DAC's counts come back
// as the LVDT's counts at the next tick (a perfect actuator, one tick late) and the load cell
// reads zero (no specimen). That is enough for the tick to run its whole data path.
namespace rths::board_template {

class TemplateBoard {
 public:
  // A real port: start a conversion of both channels at the period boundary (timer trigger)
  // and return the result registers here, as two's-complement counts.
  AdcFrame read_adc() { return {dac_counts_, 0}; }

  // A real port: read the E-stop chain, the SC6000 lines and the board's watchdog inputs
  // (firmware/tick/tick_watchdog.hpp fills tick_overrun / missed_ticks from a free-running timer).
  InterlockInputs read_interlock_inputs() { return interlock_inputs; }

  // A real port: write the DAC's data register (the servo-valve command).
  void write_dac(std::int32_t counts) {
    dac_counts_ = counts;
    ++dac_writes;
  }

  // A real port: drive the SC6000 program-interlock and hydraulics-off lines.
  void write_interlock_outputs(const InterlockOutputs& outputs) { interlock_outputs = outputs; }

  // A real port: queue the record for telemetry outside the interrupt (or drop it).
  void record(const TickRecord& tick_record) {
    last_record = tick_record;
    ++records;
  }

  InterlockInputs interlock_inputs{};  // all lines healthy
  InterlockOutputs interlock_outputs{};
  TickRecord last_record{};
  std::uint32_t dac_writes = 0;
  std::uint32_t records = 0;

 private:
  std::int32_t dac_counts_ = 0;
};

static_assert(kIsTickBoard<TemplateBoard>, "the template board meets the board contract");

}  // namespace rths::board_template
