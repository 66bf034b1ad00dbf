#pragma once
#include "drivers/can/can_frame.hpp"
// Bus time of CAN frames, counted bit by bit (ISO 11898-1:2015).
//
// Classic data frame: SOF, identifier, control bits, data and CRC-15 (these with dynamic bit
// stuffing: after five equal bits one complementary bit), then CRC delimiter, ACK slot and
// delimiter, end of frame (7) and interframe space (3). An 8-byte standard frame is 111 bits
// without stuff bits and at most 135 with.
//
// CAN FD frame: SOF, identifier, RRS, IDE, FDF, res, BRS, ESI, DLC and data with dynamic
// stuffing; then the stuff count (4 bits) and CRC-17 (up to 16 data bytes) or CRC-21, with a
// fixed stuff bit before the stuff count and after every 4 bits (6 or 7 of them); then the same
// 13-bit tail. With the bit-rate switch (BRS), ESI through the CRC field run at the data rate;
// BRS and the CRC delimiter, where the switches happen at the sample point, are counted at the
// nominal rate (so the data phase is undercounted by under two data-rate bit times a frame).
//
// The counts use the frame's actual bits, so they are exact for the frames of a log.
namespace rths::host {

struct CanFrameBits {
  int nominal = 0;        // bit times at the nominal (arbitration) bit rate
  int data = 0;           // bit times at the data bit rate (CAN FD with BRS; else 0)
  // Dynamic stuff bits among them, by phase (the FD CRC field's fixed stuff bits are format).
  int stuff_nominal = 0;
  int stuff_data = 0;
  int total() const { return nominal + data; }
  int dynamic_stuff() const { return stuff_nominal + stuff_data; }
  // On the bus at these rates; without_stuff: as if no dynamic stuff bit were sent.
  double seconds(double nominal_rate, double data_rate, bool without_stuff = false) const {
    return without_stuff ? (nominal - stuff_nominal) / nominal_rate + (data - stuff_data) / data_rate
                         : nominal / nominal_rate + data / data_rate;
  }
};

CanFrameBits count_can_frame_bits(const CanFrame& frame);

// Classic frames' totals (the bit-rate split only matters for CAN FD).
inline int can_frame_bits(const CanFrame& frame) { return count_can_frame_bits(frame).total(); }
inline int can_frame_stuff_bits(const CanFrame& frame) { return count_can_frame_bits(frame).dynamic_stuff(); }

}  // namespace rths::host
