#pragma once
#include <cstdint>
#include <type_traits>
#include <utility>

#include "drivers/adc/adc_frame.hpp"
#include "drivers/interlock/sc6000_interlock.hpp"
#include "firmware/tick/tick_record.hpp"
// The board contract: what ControlTick<Board> needs from a board, checked by the compiler
// (C++17: a static_assert trait; with C++20 it would be a concept). A board provides
//   AdcFrame read_adc();                                  the LVDT and load-cell counts of this tick
//   InterlockInputs read_interlock_inputs();              E-stop chain, SC6000 lines, watchdog inputs
//   void write_dac(std::int32_t counts);                  the servo-valve command, in DAC counts
//   void write_interlock_outputs(const InterlockOutputs&);
//   void record(const TickRecord&);                       telemetry; may do nothing
// bound at compile time: no virtual calls on the tick. A board that lacks one of them, or has
// it with another type, stops the build at the tick with the message of the missing one
// (tests/architecture/ compiles such a board and checks the message). bsp/template/ is the
// smallest board that meets it; docs/architecture.md says how to write one.
namespace rths {
namespace board_contract {

template <class Board, class = void>
struct reads_adc : std::false_type {};
template <class Board>
struct reads_adc<Board, std::void_t<decltype(std::declval<Board&>().read_adc())>>
    : std::is_same<decltype(std::declval<Board&>().read_adc()), AdcFrame> {};

template <class Board, class = void>
struct reads_interlock_inputs : std::false_type {};
template <class Board>
struct reads_interlock_inputs<Board, std::void_t<decltype(std::declval<Board&>().read_interlock_inputs())>>
    : std::is_same<decltype(std::declval<Board&>().read_interlock_inputs()), InterlockInputs> {};

template <class Board, class = void>
struct writes_dac : std::false_type {};
template <class Board>
struct writes_dac<Board, std::void_t<decltype(std::declval<Board&>().write_dac(std::int32_t{}))>> : std::true_type {};

template <class Board, class = void>
struct writes_interlock_outputs : std::false_type {};
template <class Board>
struct writes_interlock_outputs<
    Board, std::void_t<decltype(std::declval<Board&>().write_interlock_outputs(std::declval<const InterlockOutputs&>()))>>
    : std::true_type {};

template <class Board, class = void>
struct records : std::false_type {};
template <class Board>
struct records<Board, std::void_t<decltype(std::declval<Board&>().record(std::declval<const TickRecord&>()))>>
    : std::true_type {};

}  // namespace board_contract

// True when Board meets the whole contract (for a board's own static_assert).
template <class Board>
inline constexpr bool kIsTickBoard =
    board_contract::reads_adc<Board>::value && board_contract::reads_interlock_inputs<Board>::value &&
    board_contract::writes_dac<Board>::value && board_contract::writes_interlock_outputs<Board>::value &&
    board_contract::records<Board>::value;

// Instantiated by ControlTick<Board>: one message per missing part of the contract.
template <class Board>
struct BoardContract {
  static_assert(board_contract::reads_adc<Board>::value,
                "board contract: the board must provide AdcFrame read_adc()");
  static_assert(board_contract::reads_interlock_inputs<Board>::value,
                "board contract: the board must provide InterlockInputs read_interlock_inputs()");
  static_assert(board_contract::writes_dac<Board>::value,
                "board contract: the board must provide void write_dac(std::int32_t counts)");
  static_assert(board_contract::writes_interlock_outputs<Board>::value,
                "board contract: the board must provide void write_interlock_outputs(const InterlockOutputs&)");
  static_assert(board_contract::records<Board>::value,
                "board contract: the board must provide void record(const TickRecord&)");
  static constexpr bool value = kIsTickBoard<Board>;
};

}  // namespace rths
