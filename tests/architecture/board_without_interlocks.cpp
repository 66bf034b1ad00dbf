// A board that breaks the board contract (firmware/tick/board_contract.hpp): it has no
// read_interlock_inputs(). Instantiating the tick on it must stop the build with the contract's
// message for that member (tests/architecture/CMakeLists.txt).
#include "firmware/tick/control_tick.hpp"

struct BoardWithoutInterlocks {
  rths::AdcFrame read_adc() { return {0, 0}; }
  void write_dac(std::int32_t) {}
  void write_interlock_outputs(const rths::InterlockOutputs&) {}
  void record(const rths::TickRecord&) {}
};

void run(BoardWithoutInterlocks& board, rths::GroundMotionBuffer& ground_motion) {
  rths::ControlTick<BoardWithoutInterlocks> tick(board, ground_motion);
  tick.run_once();
}
