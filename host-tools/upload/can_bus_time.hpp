#pragma once
#include "host-tools/command_line/subcommand.hpp"
#include <cstdint>
#include <string>
#include <vector>

#include "host-tools/upload/can_frame_bits.hpp"
#include "host-tools/upload/candump_log.hpp"
// `rths bus-time LOG`: frames and bus time of a logged CAN session, and how efficiently its XCP
// download moved the payload.
//
// The efficiency is like for like: payload bytes sent / payload bytes that full frames (8 data
// bytes classic, 64 CAN FD, on the command identifier, back to back, same bit rates) carry in
// the same bus time, with the bits of both counted the same way: each frame's actual stuff bits
// (the full frames built from the payload bytes themselves, taken from the log), or neither's.
// Beside it the XCP ceiling: the same ratio for the best session XCP allows with the node's
// MAX_CTO and MAX_BS (one SET_MTA, every block MAX_BS packets and one answer). On classic CAN a
// DOWNLOAD_NEXT carries 6 of its 8 bytes, so no XCP master can pass 75 %.
namespace rths::host {

struct BusTimeOptions {
  double nominal_bit_rate = 1e6;
  double data_bit_rate = 0;  // CAN FD data phase; 0: the nominal rate
  std::uint32_t command_id = 0x7F0;
  std::uint32_t response_id = 0x7F1;
  long payload = 0;  // bytes of the upload (the image size); 0: no efficiency
};

struct BusTimeReport {
  int frames = 0;
  int data_bytes = 0;
  long bits = 0;
  long stuff_bits = 0;
  double seconds = 0;
};

BusTimeReport bus_time(const std::vector<LoggedCanFrame>& frames, const BusTimeOptions& options);

// One stuffing convention's view of the download.
struct DownloadEfficiency {
  double session_seconds = 0;      // the download phase: SET_MTA, DOWNLOAD, DOWNLOAD_NEXT, their answers
  double full_frames_seconds = 0;  // the payload in full frames
  double ceiling_seconds = 0;      // the best XCP session for the payload
  double efficiency() const { return full_frames_seconds / session_seconds; }
  double ceiling() const { return full_frames_seconds / ceiling_seconds; }
};

struct DownloadAnalysis {
  bool fd = false, bit_rate_switch = false;
  int max_cto = 8;
  int max_block_size = 42;  // MAX_BS, from the node's GET_COMM_MODE_INFO answer in the log
  int frames = 0;           // of the download phase
  DownloadEfficiency stuffed;    // every frame with its actual stuff bits
  DownloadEfficiency unstuffed;  // no dynamic stuff bits on either side
  // The payload rate of the download phase against the classic 8-byte-frame limit at the
  // nominal rate, like for like: the payload in full classic 8-byte frames, stuff bits counted
  // the same way in both (each frame's own, or none: 8 bytes per 111 bits).
  struct Rate {
    double payload_bytes_per_s = 0;
    double classic_limit_bytes_per_s = 0;
    double ratio() const { return payload_bytes_per_s / classic_limit_bytes_per_s; }
  };
  Rate rate_stuffed, rate_unstuffed;
};

// Throws std::runtime_error when the log holds no download of `options.payload` bytes.
DownloadAnalysis analyze_download(const std::vector<LoggedCanFrame>& frames, const BusTimeOptions& options);

// `rths bus-time LOG [--payload BYTES] [--bitrate BPS] [--data-bitrate BPS] ...`: the report.
SubcommandAction add_bus_time_subcommand(CLI::App& rths);
int bus_time_command(const std::vector<std::string>& arguments);  // the same, in-process (usage errors return 2)

}  // namespace rths::host
