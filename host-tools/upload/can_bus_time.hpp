#pragma once
#include "host-tools/command_line/subcommand.hpp"
#include <cstdint>
#include <istream>
#include <string>
#include <vector>

#include "drivers/can/can_frame.hpp"
// Bus time of classic CAN frames, counted bit by bit: a data frame is SOF, identifier, control
// bits, data and CRC-15 (these with bit stuffing: after five equal bits one complementary bit),
// then CRC delimiter, ACK slot and delimiter, end of frame (7) and interframe space (3). An
// 8-byte standard frame is 111 bits without stuff bits and at most 135 with; the count here
// uses the frame's actual bits, so it is exact for the frames of a log.
namespace rths::host {

int can_frame_bits(const CanFrame& frame);
int can_frame_stuff_bits(const CanFrame& frame);

struct LoggedCanFrame {
  double time_s;
  std::string interface;
  CanFrame frame;
};

// Reads `candump -L` lines ("(1700000000.123456) vcan0 7F0#FF00"); throws naming the line
// that is not one.
std::vector<LoggedCanFrame> read_candump_log(std::istream& log, const std::string& name);

struct BusTimeReport {
  int frames = 0;
  int data_bytes = 0;
  long bits = 0;
  long stuff_bits = 0;
};

BusTimeReport bus_time(const std::vector<LoggedCanFrame>& frames);

// `rths bus-time LOG [--bitrate BPS] [--payload BYTES]`: the report for a log.
SubcommandAction add_bus_time_subcommand(CLI::App& rths);
int bus_time_command(const std::vector<std::string>& arguments);  // the same, in-process (usage errors return 2)

}  // namespace rths::host
