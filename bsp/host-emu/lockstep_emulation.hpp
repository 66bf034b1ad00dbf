#pragma once
#include <cstdint>
#include <vector>

#include "bsp/host-emu/host_board.hpp"
#include "firmware/tick/control_tick.hpp"
// One RTHS test on the host-emulation board, in lockstep virtual time: tick k samples the rig at
// t = k T, computes, writes the DAC; then the rig advances exactly one period T with that
// command held. Nothing depends on the wall clock, so a run is a pure function of its inputs:
// the same configuration gives the same history bit for bit, however fast the host is.
namespace rths {

class RealtimePacer;  // bsp/host-emu/realtime_pacer.hpp

struct EmulationInputs {
  RigConfiguration rig;
  EmulatedRigConfiguration emulated_rig;
  StructureConfiguration structure;
  CoefficientImage coefficients;
  // The filter's and controller's arithmetic: floating point (`rths::real`), or Q31 as the
  // fixed-point image runs it (bit for bit, docs/target.md).
  ControllerArithmetic controller_arithmetic = ControllerArithmetic::floating_point;
  const double* ground_acceleration;  // on the tick grid
  std::uint32_t ground_samples;
  std::uint32_t ticks;
  bool keep_history;
  // Opt-in real-time pacing (null: as fast as the host goes). Waited on once before each tick;
  // it changes when ticks run, never what they compute. The caller start()s it and reads its
  // statistics afterwards.
  RealtimePacer* pacer = nullptr;
  // Stops the run early once |desired displacement| exceeds this (0: never). A diverging RTHS
  // need not be integrated to overflow; the safety supervisor on the rig would have stopped it.
  double abort_displacement = 0;
  // Stops the run this many ticks after the safety supervisor trips (0: run to the end), and
  // as many after the simulated plant diverged.
  std::uint32_t stop_ticks_after_trip = 0;
  // Called every 1024 ticks (progress bars); may be null.
  void (*progress)(std::uint32_t tick, std::uint32_t ticks, void* context) = nullptr;
  void* progress_context = nullptr;
};

struct EmulationResult {
  Status status = Status::ok;  // configuration refused -> nothing ran
  RunSummary summary;
  std::vector<TickRecord> history;
  std::vector<double> true_displacement;
  std::uint32_t ticks_run = 0;
  bool aborted = false;  // stopped by abort_displacement
  // The first tick after which the simulated plant's state was not finite (-1: never). The run
  // stops a few ticks later: what follows is the supervisor reacting to the broken sensors.
  std::int64_t plant_diverged_tick = -1;
};

EmulationResult run_lockstep_emulation(const EmulationInputs& inputs);

}  // namespace rths
