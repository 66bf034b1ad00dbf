#include "host-tools/upload/can_bus_time.hpp"

#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <memory>
#include <sstream>
#include <stdexcept>

#include "firmware/xcp/xcp_protocol.hpp"
#include "host-tools/upload/can_options.hpp"

namespace rths::host {
namespace {

// The stuffed part of the frame (SOF .. CRC sequence) as bits, most significant first.
std::vector<int> stuffed_field_bits(const CanFrame& frame) {
  std::vector<int> bits;
  auto put = [&bits](std::uint32_t value, int count) {
    for (int i = count - 1; i >= 0; --i) bits.push_back(int((value >> i) & 1u));
  };
  put(0, 1);  // SOF (dominant)
  if (frame.extended) {
    put(frame.id >> 18, 11);       // base identifier
    put(1, 1);                     // SRR (recessive)
    put(1, 1);                     // IDE (recessive: extended)
    put(frame.id & 0x3FFFFu, 18);  // identifier extension
    put(0, 1);                     // RTR (dominant: data frame)
    put(0, 2);                     // r1, r0
  } else {
    put(frame.id, 11);
    put(0, 1);  // RTR
    put(0, 1);  // IDE (dominant: standard)
    put(0, 1);  // r0
  }
  put(frame.length, 4);
  for (int i = 0; i < frame.length; ++i) put(frame.data[i], 8);
  // CRC-15 (polynomial 0x4599) over everything so far.
  std::uint32_t crc = 0;
  for (int bit : bits) {
    const std::uint32_t next = std::uint32_t(bit) ^ ((crc >> 14) & 1u);
    crc = (crc << 1) & 0x7FFFu;
    if (next) crc ^= 0x4599u;
  }
  put(crc, 15);
  return bits;
}

}  // namespace

int can_frame_stuff_bits(const CanFrame& frame) {
  int stuff = 0, run = 0, last = -1;
  for (int bit : stuffed_field_bits(frame)) {
    if (bit == last) {
      ++run;
    } else {
      last = bit;
      run = 1;
    }
    if (run == 5) {
      ++stuff;
      last = 1 - bit;  // the stuff bit starts the next run
      run = 1;
    }
  }
  return stuff;
}

int can_frame_bits(const CanFrame& frame) {
  const int fixed_tail = 1 + 1 + 1 + 7 + 3;  // CRC delimiter, ACK slot, ACK delimiter, EOF, IFS
  return int(stuffed_field_bits(frame).size()) + can_frame_stuff_bits(frame) + fixed_tail;
}

std::vector<LoggedCanFrame> read_candump_log(std::istream& log, const std::string& name) {
  std::vector<LoggedCanFrame> frames;
  std::string line;
  int number = 0;
  while (std::getline(log, line)) {
    ++number;
    if (line.empty()) continue;
    auto bad = [&](const std::string& why) {
      return std::runtime_error(name + ":" + std::to_string(number) + ": " + why + ": '" + line + "'");
    };
    std::istringstream fields(line);
    std::string stamp, interface, body;
    if (!(fields >> stamp >> interface >> body) || stamp.size() < 3 || stamp.front() != '(' || stamp.back() != ')')
      throw bad("not a candump -L line");
    LoggedCanFrame entry;
    entry.time_s = std::stod(stamp.substr(1, stamp.size() - 2));
    entry.interface = interface;
    const std::size_t hash = body.find('#');
    if (hash == std::string::npos || (hash != 3 && hash != 8)) throw bad("identifier must have 3 or 8 hex digits");
    entry.frame.extended = hash == 8;
    entry.frame.id = std::uint32_t(std::stoul(body.substr(0, hash), nullptr, 16));
    const std::string data = body.substr(hash + 1);
    if (!data.empty() && (data[0] == 'R' || data[0] == '#')) throw bad("remote and CAN FD frames are not counted here");
    if (data.size() % 2 != 0 || data.size() > 16) throw bad("data must be 0 to 8 bytes in hex");
    entry.frame.length = std::uint8_t(data.size() / 2);
    for (std::size_t i = 0; i < entry.frame.length; ++i)
      entry.frame.data[i] = std::uint8_t(std::stoul(data.substr(2 * i, 2), nullptr, 16));
    frames.push_back(entry);
  }
  return frames;
}

BusTimeReport bus_time(const std::vector<LoggedCanFrame>& frames) {
  BusTimeReport report;
  for (const LoggedCanFrame& logged : frames) {
    ++report.frames;
    report.data_bytes += logged.frame.length;
    report.bits += can_frame_bits(logged.frame);
    report.stuff_bits += can_frame_stuff_bits(logged.frame);
  }
  return report;
}

namespace {

struct BusTimeArguments {
  std::string path;
  double bitrate = 1e6;
  long payload = 0;
  std::string command_id = "0x7F0";
  bool json = false;
};

int report_bus_time(const BusTimeArguments& arguments);

}  // namespace

SubcommandAction add_bus_time_subcommand(CLI::App& rths) {
  auto arguments = std::make_shared<BusTimeArguments>();
  CLI::App* bus_time_app = rths.add_subcommand("bus-time", "frames and bus time of a logged CAN session (candump -L log)");
  bus_time_app->add_option("CANDUMP_LOG", arguments->path, "the log (candump -L format)")->required();
  bus_time_app->add_option("--bitrate", arguments->bitrate, "the bus bit rate (bit/s)")->check(CLI::PositiveNumber);
  bus_time_app->add_option("--payload", arguments->payload, "bytes the session moved: efficiency against the physical limit (0: none)")
      ->check(CLI::NonNegativeNumber);
  bus_time_app->add_option("--command-id", arguments->command_id, "the XCP command identifier (master -> node)");
  bus_time_app->add_flag("--json", arguments->json, "print the totals and the share of each XCP command as JSON (for scripts)");
  return [arguments] { return report_bus_time(*arguments); };
}

int bus_time_command(const std::vector<std::string>& arguments) { return run_single_subcommand(add_bus_time_subcommand, arguments); }

namespace {

int report_bus_time(const BusTimeArguments& arguments) {
  const std::string& path = arguments.path;
  const double bitrate = arguments.bitrate;
  const long payload = arguments.payload;
  const std::uint32_t command_id = parse_can_identifier("--command-id", arguments.command_id, true);
  // With --json, stdout holds the JSON alone and the text goes to stderr.
  std::FILE* const text = arguments.json ? stderr : stdout;
  std::ifstream log(path);
  if (!log) throw std::runtime_error(path + ": cannot open the log");
  const std::vector<LoggedCanFrame> frames = read_candump_log(log, path);
  std::map<std::uint32_t, std::vector<LoggedCanFrame>> by_id;
  for (const LoggedCanFrame& f : frames) by_id[f.frame.id].push_back(f);
  const BusTimeReport total = bus_time(frames);
  std::fprintf(text, "frames: %d, data bytes: %d, bits: %ld (of which stuff bits: %ld)\n", total.frames, total.data_bytes,
              total.bits, total.stuff_bits);
  for (const auto& [id, list] : by_id) {
    const BusTimeReport part = bus_time(list);
    std::fprintf(text, "  id 0x%X: %d frames, %d data bytes, %ld bits\n", id, part.frames, part.data_bytes, part.bits);
  }
  std::fprintf(text, "bus time at %.0f bit/s: %.3f ms\n", bitrate, 1e3 * double(total.bits) / bitrate);

  // Per XCP command: its frames and its answers. SET_MTA is charged to the command it prepares
  // (the next one), so that "DOWNLOAD" below is the whole cost of moving the bytes.
  struct Share {
    int commands = 0, responses = 0;
    long bits = 0;
  };
  std::map<std::string, Share> shares;
  std::vector<const LoggedCanFrame*> pending_set_mta;
  std::string last_command = "(before any command)";
  for (const LoggedCanFrame& f : frames) {
    if (f.frame.id == command_id && f.frame.length > 0) {
      const std::uint8_t code = f.frame.data[0];
      if (code == xcp::SET_MTA) {
        pending_set_mta.push_back(&f);
        continue;
      }
      std::string name = xcp::command_name(code);
      if (code == xcp::DOWNLOAD_NEXT) name = xcp::command_name(xcp::DOWNLOAD);
      Share& share = shares[name];
      for (const LoggedCanFrame* m : pending_set_mta) {
        const bool is_command = m->frame.id == command_id;
        ++(is_command ? share.commands : share.responses);
        share.bits += can_frame_bits(m->frame);
      }
      pending_set_mta.clear();
      ++share.commands;
      share.bits += can_frame_bits(f.frame);
      last_command = name;
    } else if (!pending_set_mta.empty()) {
      pending_set_mta.push_back(&f);  // SET_MTA's answer: charged with it
    } else {
      Share& share = shares[last_command];
      ++share.responses;
      share.bits += can_frame_bits(f.frame);
    }
  }
  std::fprintf(text, "by command (SET_MTA charged to the command it prepares; DOWNLOAD includes DOWNLOAD_NEXT):\n");
  for (const auto& [name, share] : shares)
    std::fprintf(text, "  %-20s %5d commands %5d responses %7ld bits %8.3f ms\n", name.c_str(), share.commands, share.responses,
                share.bits, 1e3 * double(share.bits) / bitrate);
  if (payload > 0 && shares.count("DOWNLOAD")) {
    const Share& download = shares["DOWNLOAD"];
    const long full_frames = (payload + 7) / 8;
    std::fprintf(text, "download phase: %d frames, %.3f ms; %.1f %% of the 8-byte-frame limit without stuffing, %.1f %% of the worst-case limit\n",
                download.commands + download.responses, 1e3 * double(download.bits) / bitrate,
                100.0 * double(full_frames * 111) / double(download.bits), 100.0 * double(full_frames * 135) / double(download.bits));
  }
  if (payload > 0) {
    // The physical limit: the payload alone in full 8-byte frames, back to back.
    const long full_frames = (payload + 7) / 8;
    const double best_ms = 1e3 * double(full_frames * 111) / bitrate;
    const double worst_ms = 1e3 * double(full_frames * 135) / bitrate;
    std::fprintf(text, "payload: %ld bytes; limit in 8-byte frames: %ld frames, %.3f ms (no stuffing) to %.3f ms (worst stuffing)\n",
                payload, full_frames, best_ms, worst_ms);
    std::fprintf(text, "efficiency: %.1f %% of the limit without stuffing, %.1f %% of the worst-case limit; payload bits / bus bits = %.1f %%\n",
                100.0 * best_ms / (1e3 * double(total.bits) / bitrate), 100.0 * worst_ms / (1e3 * double(total.bits) / bitrate),
                100.0 * 8.0 * double(payload) / double(total.bits));
  }
  if (arguments.json) {
    nlohmann::json by_command = nlohmann::json::object();
    for (const auto& [name, share] : shares)
      by_command[name] = {{"commands", share.commands},
                          {"responses", share.responses},
                          {"bits", share.bits},
                          {"ms", 1e3 * double(share.bits) / bitrate}};
    nlohmann::json report{{"log", path},
                          {"bitrate", bitrate},
                          {"frames", total.frames},
                          {"data_bytes", total.data_bytes},
                          {"bits", total.bits},
                          {"stuff_bits", total.stuff_bits},
                          {"bus_time_ms", 1e3 * double(total.bits) / bitrate},
                          {"by_command", by_command}};
    if (payload > 0) {
      const long full_frames = (payload + 7) / 8;
      report["payload_bytes"] = payload;
      report["limit_frames"] = full_frames;
      report["efficiency_without_stuffing"] = double(full_frames * 111) / double(total.bits);
      report["efficiency_worst_stuffing"] = double(full_frames * 135) / double(total.bits);
    }
    std::cout << report.dump(2) << "\n";
  }
  return 0;
}

}  // namespace
}  // namespace rths::host
