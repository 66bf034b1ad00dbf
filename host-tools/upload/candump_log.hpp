#pragma once
#include <istream>
#include <string>
#include <vector>

#include "drivers/can/can_frame.hpp"
// Reads `candump -L` logs: "(1700000000.123456) vcan0 7F0#FF00" for classic frames and
// "(1700000000.123456) vcan0 7F0##1FF00..." for CAN FD frames (the digit after "##" holds the
// flags: 1 bit-rate switch, 2 error-state indicator).
namespace rths::host {

struct LoggedCanFrame {
  double time_s;
  std::string interface;
  CanFrame frame;
};

// Throws std::runtime_error naming the file and line that is not a candump -L line.
std::vector<LoggedCanFrame> read_candump_log(std::istream& log, const std::string& name);

}  // namespace rths::host
