#include "host-tools/upload/can_frame_bits.hpp"

#include <vector>

namespace rths::host {
namespace {

void put(std::vector<int>& bits, std::uint32_t value, int count) {
  for (int i = count - 1; i >= 0; --i) bits.push_back(int((value >> i) & 1u));
}

// The dynamically stuffed part of the frame, most significant bit first; `last_nominal` is the
// index of the last bit sent at the nominal rate (BRS of a CAN FD frame; the end otherwise).
std::vector<int> dynamic_field_bits(const CanFrame& frame, std::size_t& last_nominal) {
  std::vector<int> bits;
  put(bits, 0, 1);  // SOF (dominant)
  if (frame.extended) {
    put(bits, frame.id >> 18, 11);       // base identifier
    put(bits, 1, 1);                     // SRR (recessive)
    put(bits, 1, 1);                     // IDE (recessive: extended)
    put(bits, frame.id & 0x3FFFFu, 18);  // identifier extension
  } else {
    put(bits, frame.id, 11);
  }
  if (frame.fd) {
    if (!frame.extended) put(bits, 0, 1);  // RRS
    if (!frame.extended) put(bits, 0, 1);  // IDE (dominant: standard)
    if (frame.extended) put(bits, 0, 1);   // RRS
    put(bits, 1, 1);                       // FDF (recessive: CAN FD)
    put(bits, 0, 1);                       // res
    put(bits, frame.bit_rate_switch ? 1 : 0, 1);  // BRS
    last_nominal = bits.size() - 1;
    put(bits, 0, 1);  // ESI (error active)
    put(bits, can_dlc_for_length(frame.length), 4);
  } else {
    put(bits, 0, 1);  // RTR (dominant: data frame)
    if (frame.extended) put(bits, 0, 2);  // r1, r0
    else put(bits, 0, 2);                 // IDE (dominant: standard), r0
    put(bits, frame.length, 4);
  }
  for (int i = 0; i < frame.length; ++i) put(bits, frame.data[i], 8);
  if (!frame.fd) {
    // CRC-15 (polynomial 0x4599) over everything so far; stuffed like the rest.
    std::uint32_t crc = 0;
    for (int bit : bits) {
      const std::uint32_t next = std::uint32_t(bit) ^ ((crc >> 14) & 1u);
      crc = (crc << 1) & 0x7FFFu;
      if (next) crc ^= 0x4599u;
    }
    put(bits, crc, 15);
    last_nominal = bits.size() - 1;
  }
  return bits;
}

}  // namespace

CanFrameBits count_can_frame_bits(const CanFrame& frame) {
  std::size_t last_nominal = 0;
  const std::vector<int> bits = dynamic_field_bits(frame, last_nominal);
  CanFrameBits count;
  int stuff_nominal = 0, stuff_data = 0, run = 0, last = -1;
  for (std::size_t i = 0; i < bits.size(); ++i) {
    if (bits[i] == last) {
      ++run;
    } else {
      last = bits[i];
      run = 1;
    }
    if (run == 5) {
      ++(i < last_nominal ? stuff_nominal : stuff_data);  // sent right after bit i
      last = 1 - bits[i];  // the stuff bit starts the next run
      run = 1;
    }
  }
  const int tail = 1 + 1 + 1 + 7 + 3;  // CRC delimiter, ACK slot, ACK delimiter, EOF, IFS
  const int nominal_field = int(last_nominal) + 1 + stuff_nominal;
  int data_field = int(bits.size() - last_nominal - 1) + stuff_data;
  if (frame.fd) {
    const int crc_bits = frame.length <= 16 ? 17 : 21;
    const int fixed_stuff = crc_bits == 17 ? 6 : 7;
    data_field += 4 + crc_bits + fixed_stuff;  // stuff count, CRC, fixed stuff bits
  }
  if (frame.fd && frame.bit_rate_switch) {
    count.nominal = nominal_field + tail;
    count.data = data_field;
    count.stuff_nominal = stuff_nominal;
    count.stuff_data = stuff_data;
  } else {
    count.nominal = nominal_field + data_field + tail;
    count.stuff_nominal = stuff_nominal + stuff_data;
  }
  return count;
}

}  // namespace rths::host
