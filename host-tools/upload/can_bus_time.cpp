#include "host-tools/upload/can_bus_time.hpp"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <algorithm>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <stdexcept>

#include "firmware/xcp/xcp_memory_map.hpp"
#include "firmware/xcp/xcp_protocol.hpp"
#include "host-tools/upload/can_options.hpp"

namespace rths::host {
namespace {

// Bounded so that the frame and bit counts cannot overflow (a coefficient image is a few KiB,
// a whole flash image 4 MiB; 2^63 - 1 was a signed overflow).
constexpr long kMostPayloadBytes = 16L << 20;

double data_rate(const BusTimeOptions& options) {
  return options.data_bit_rate > 0 ? options.data_bit_rate : options.nominal_bit_rate;
}

double frame_seconds(const CanFrame& frame, const BusTimeOptions& options, bool without_stuff) {
  return count_can_frame_bits(frame).seconds(options.nominal_bit_rate, data_rate(options), without_stuff);
}

// The frames of each XCP command and its answers. SET_MTA is charged to the command it prepares
// (the next one), so that "DOWNLOAD" is the whole cost of moving the bytes; DOWNLOAD_NEXT is
// charged to DOWNLOAD.
std::map<std::string, std::vector<const LoggedCanFrame*>> frames_by_command(const std::vector<LoggedCanFrame>& frames,
                                                                            std::uint32_t command_id) {
  std::map<std::string, std::vector<const LoggedCanFrame*>> shares;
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
      auto& share = shares[name];
      share.insert(share.end(), pending_set_mta.begin(), pending_set_mta.end());
      pending_set_mta.clear();
      share.push_back(&f);
      last_command = name;
    } else if (!pending_set_mta.empty()) {
      pending_set_mta.push_back(&f);  // SET_MTA's answer: charged with it
    } else {
      shares[last_command].push_back(&f);
    }
  }
  return shares;
}

CanFrame make_frame(std::uint32_t id, bool fd, bool brs, const std::vector<std::uint8_t>& bytes) {
  CanFrame frame;
  frame.id = id;
  frame.fd = fd;
  frame.bit_rate_switch = fd && brs;
  frame.length = std::uint8_t(fd ? can_fd_length_at_least(bytes.size()) : bytes.size());
  std::copy(bytes.begin(), bytes.end(), frame.data);  // CAN FD padding stays 0
  return frame;
}

// The answer to the first `command` in the log, if any.
const CanFrame* answer_to(const std::vector<LoggedCanFrame>& frames, std::uint8_t command, const BusTimeOptions& options) {
  for (std::size_t i = 0; i < frames.size(); ++i) {
    if (frames[i].frame.id != options.command_id || frames[i].frame.length == 0 || frames[i].frame.data[0] != command) continue;
    for (std::size_t j = i + 1; j < frames.size(); ++j)
      if (frames[j].frame.id == options.response_id && frames[j].frame.length > 0 && frames[j].frame.data[0] == xcp::kPidResponse)
        return &frames[j].frame;
    return nullptr;
  }
  return nullptr;
}

}  // namespace

BusTimeReport bus_time(const std::vector<LoggedCanFrame>& frames, const BusTimeOptions& options) {
  BusTimeReport report;
  for (const LoggedCanFrame& logged : frames) {
    const CanFrameBits bits = count_can_frame_bits(logged.frame);
    ++report.frames;
    report.data_bytes += logged.frame.length;
    report.bits += bits.total();
    report.stuff_bits += bits.dynamic_stuff();
    report.seconds += bits.seconds(options.nominal_bit_rate, data_rate(options));
  }
  return report;
}

DownloadAnalysis analyze_download(const std::vector<LoggedCanFrame>& frames, const BusTimeOptions& options) {
  auto shares = frames_by_command(frames, options.command_id);
  const std::vector<const LoggedCanFrame*>& download = shares["DOWNLOAD"];
  DownloadAnalysis analysis;
  // The payload as it went out (the data of DOWNLOAD and DOWNLOAD_NEXT, in order), and the
  // address of the first SET_MTA.
  std::vector<std::uint8_t> payload;
  std::uint32_t address = xcp::kCalibrationSegmentAddress;
  bool have_address = false;
  for (const LoggedCanFrame* f : download) {
    if (f->frame.id != options.command_id) continue;
    const std::uint8_t code = f->frame.data[0];
    if (code == xcp::SET_MTA && f->frame.length >= 8 && !have_address) {
      address = std::uint32_t(f->frame.data[4]) | (std::uint32_t(f->frame.data[5]) << 8) |
                (std::uint32_t(f->frame.data[6]) << 16) | (std::uint32_t(f->frame.data[7]) << 24);
      have_address = true;
    }
    if ((code == xcp::DOWNLOAD || code == xcp::DOWNLOAD_NEXT) && f->frame.length >= 2) {
      analysis.fd = analysis.fd || f->frame.fd;
      analysis.bit_rate_switch = analysis.bit_rate_switch || f->frame.bit_rate_switch;
      const std::size_t chunk = std::min<std::size_t>(f->frame.data[1], f->frame.length - 2u);
      payload.insert(payload.end(), f->frame.data + 2, f->frame.data + 2 + chunk);
    }
  }
  if (options.payload <= 0 || payload.size() < std::size_t(options.payload))
    throw std::runtime_error("the log's DOWNLOAD frames carry " + std::to_string(payload.size()) + " bytes, fewer than the payload of " +
                             std::to_string(options.payload));
  payload.resize(std::size_t(options.payload));
  analysis.max_cto = analysis.fd ? kCanFdMaxDataLength : kCanMaxDataLength;
  if (const CanFrame* connect = answer_to(frames, xcp::CONNECT, options); connect != nullptr && connect->length >= 4)
    analysis.max_cto = connect->data[3];
  if (const CanFrame* info = answer_to(frames, xcp::GET_COMM_MODE_INFO, options); info != nullptr && info->length >= 5)
    analysis.max_block_size = info->data[4];
  analysis.frames = int(download.size());

  // The payload in full frames on the command identifier, back to back.
  const std::size_t full = analysis.fd ? kCanFdMaxDataLength : kCanMaxDataLength;
  std::vector<CanFrame> full_frames;
  for (std::size_t offset = 0; offset < payload.size(); offset += full)
    full_frames.push_back(make_frame(options.command_id, analysis.fd, analysis.bit_rate_switch,
                                     {payload.begin() + long(offset), payload.begin() + long(std::min(payload.size(), offset + full))}));
  // The best XCP session: one SET_MTA and its answer, then blocks of MAX_BS packets (at most 255
  // bytes, DOWNLOAD's n being a byte), one answer each.
  const std::size_t per_packet = std::size_t(analysis.max_cto) - 2;
  const std::size_t block = std::min(255 / per_packet * per_packet, per_packet * std::size_t(std::max(1, analysis.max_block_size)));
  std::vector<CanFrame> ceiling;
  const bool fd = analysis.fd, brs = analysis.bit_rate_switch;
  ceiling.push_back(make_frame(options.command_id, fd, brs,
                               {xcp::SET_MTA, 0, 0, 0, std::uint8_t(address), std::uint8_t(address >> 8),
                                std::uint8_t(address >> 16), std::uint8_t(address >> 24)}));
  ceiling.push_back(make_frame(options.response_id, fd, brs, {xcp::kPidResponse}));
  for (std::size_t start = 0; start < payload.size(); start += block) {
    const std::size_t end = std::min(payload.size(), start + block);
    for (std::size_t offset = start; offset < end; offset += per_packet) {
      std::vector<std::uint8_t> packet{std::uint8_t(offset == start ? xcp::DOWNLOAD : xcp::DOWNLOAD_NEXT),
                                       std::uint8_t(end - offset)};
      packet.insert(packet.end(), payload.begin() + long(offset), payload.begin() + long(std::min(end, offset + per_packet)));
      ceiling.push_back(make_frame(options.command_id, fd, brs, packet));
    }
    ceiling.push_back(make_frame(options.response_id, fd, brs, {xcp::kPidResponse}));
  }
  for (const bool without_stuff : {false, true}) {
    DownloadEfficiency& e = without_stuff ? analysis.unstuffed : analysis.stuffed;
    for (const LoggedCanFrame* f : download) e.session_seconds += frame_seconds(f->frame, options, without_stuff);
    for (const CanFrame& f : full_frames) e.full_frames_seconds += frame_seconds(f, options, without_stuff);
    for (const CanFrame& f : ceiling) e.ceiling_seconds += frame_seconds(f, options, without_stuff);
  }
  std::vector<CanFrame> classic_frames;
  for (std::size_t offset = 0; offset < payload.size(); offset += kCanMaxDataLength)
    classic_frames.push_back(make_frame(options.command_id, false, false,
                                        {payload.begin() + long(offset),
                                         payload.begin() + long(std::min(payload.size(), offset + kCanMaxDataLength))}));
  for (const bool without_stuff : {false, true}) {
    DownloadAnalysis::Rate& rate = without_stuff ? analysis.rate_unstuffed : analysis.rate_stuffed;
    double classic_seconds = 0;
    for (const CanFrame& f : classic_frames) classic_seconds += frame_seconds(f, options, without_stuff);
    rate.classic_limit_bytes_per_s = double(payload.size()) / classic_seconds;
    rate.payload_bytes_per_s =
        double(payload.size()) / (without_stuff ? analysis.unstuffed.session_seconds : analysis.stuffed.session_seconds);
  }
  return analysis;
}

namespace {

struct BusTimeArguments {
  std::string path;
  BusTimeOptions options;
  std::string command_id = "0x7F0", response_id = "0x7F1";
  bool json = false;
};

int report_bus_time(BusTimeArguments arguments);

}  // namespace

SubcommandAction add_bus_time_subcommand(CLI::App& rths) {
  auto arguments = std::make_shared<BusTimeArguments>();
  CLI::App* bus_time_app =
      rths.add_subcommand("bus-time", "frames, bus time and download efficiency of a logged CAN session (candump -L log)");
  bus_time_app->add_option("CANDUMP_LOG", arguments->path, "the log (candump -L format, classic and CAN FD frames)")->required();
  bus_time_app->add_option("--bitrate", arguments->options.nominal_bit_rate, "the nominal (arbitration) bit rate (bit/s)")
      ->check(CLI::Range(1e3, 1e7));
  bus_time_app->add_option("--data-bitrate", arguments->options.data_bit_rate,
                           "CAN FD with BRS: the data-phase bit rate (bit/s; default: the nominal rate)")
      ->check(CLI::Range(1e3, 1e7));
  bus_time_app->add_option("--payload", arguments->options.payload,
                           "bytes the session downloaded: its efficiency like for like and the XCP ceiling (0: none)")
      ->check(CLI::Range(0L, kMostPayloadBytes));
  bus_time_app->add_option("--command-id", arguments->command_id, "the XCP command identifier (master -> node)");
  bus_time_app->add_option("--response-id", arguments->response_id, "the XCP response identifier (node -> master)");
  bus_time_app->add_flag("--json", arguments->json, "print the totals, each XCP command's share and the efficiency as JSON (for scripts)");
  return [arguments] { return report_bus_time(*arguments); };
}

int bus_time_command(const std::vector<std::string>& arguments) { return run_single_subcommand(add_bus_time_subcommand, arguments); }

namespace {

int report_bus_time(BusTimeArguments arguments) {
  BusTimeOptions& options = arguments.options;
  const std::string& path = arguments.path;
  options.command_id = parse_can_identifier("--command-id", arguments.command_id, true);
  options.response_id = parse_can_identifier("--response-id", arguments.response_id, true);
  // With --json, stdout holds the JSON alone and the text goes to stderr.
  std::FILE* const text = arguments.json ? stderr : stdout;
  nlohmann::json report{{"log", path}, {"nominal_bit_rate", options.nominal_bit_rate}, {"data_bit_rate", 0.0}};
  std::ifstream log(path);
  if (!log) throw std::runtime_error(path + ": cannot open the log");
  const std::vector<LoggedCanFrame> frames = read_candump_log(log, path);
  if (frames.empty()) throw std::runtime_error(path + ": no frames in the log: nothing to time");
  const BusTimeReport total = bus_time(frames, options);
  const double rate = data_rate(options);
  report["data_bit_rate"] = rate;
  report["frames"] = total.frames;
  report["data_bytes"] = total.data_bytes;
  report["bits"] = total.bits;
  report["stuff_bits"] = total.stuff_bits;
  report["bus_time_ms"] = 1e3 * total.seconds;
  report["by_command"] = nlohmann::json::object();
  std::fprintf(text, "frames: %d, data bytes: %d, bits: %ld (of which stuff bits: %ld)\n", total.frames, total.data_bytes,
              total.bits, total.stuff_bits);
  std::map<std::uint32_t, std::vector<LoggedCanFrame>> by_id;
  for (const LoggedCanFrame& f : frames) by_id[f.frame.id].push_back(f);
  for (const auto& [id, list] : by_id) {
    const BusTimeReport part = bus_time(list, options);
    std::fprintf(text, "  id 0x%X: %d frames, %d data bytes, %ld bits\n", id, part.frames, part.data_bytes, part.bits);
  }
  if (rate != options.nominal_bit_rate)
    std::fprintf(text, "bus time at %.0f bit/s nominal, %.0f bit/s data phase (CAN FD with BRS): %.3f ms\n", options.nominal_bit_rate,
                rate, 1e3 * total.seconds);
  else
    std::fprintf(text, "bus time at %.0f bit/s: %.3f ms\n", options.nominal_bit_rate, 1e3 * total.seconds);

  std::fprintf(text, "by command (SET_MTA charged to the command it prepares; DOWNLOAD includes DOWNLOAD_NEXT):\n");
  for (const auto& [name, list] : frames_by_command(frames, options.command_id)) {
    int commands = 0;
    long bits = 0;
    double seconds = 0;
    for (const LoggedCanFrame* f : list) {
      commands += f->frame.id == options.command_id;
      bits += can_frame_bits(f->frame);
      seconds += frame_seconds(f->frame, options, false);
    }
    std::fprintf(text, "  %-20s %5d commands %5d responses %7ld bits %8.3f ms\n", name.c_str(), commands, int(list.size()) - commands,
                bits, 1e3 * seconds);
    report["by_command"][name] = {{"commands", commands}, {"responses", int(list.size()) - commands}, {"bits", bits}, {"ms", 1e3 * seconds}};
  }
  const auto print_json = [&] {
    if (arguments.json) std::cout << report.dump(2) << "\n";
    return 0;
  };
  if (options.payload <= 0) return print_json();
  const DownloadAnalysis a = analyze_download(frames, options);
  const char* kind = a.fd ? (a.bit_rate_switch ? "CAN FD with BRS" : "CAN FD") : "classic";
  std::fprintf(text, "download phase (%s, MAX_CTO %d, MAX_BS %d): %d frames, %.3f ms for %ld payload bytes\n", kind, a.max_cto,
              a.max_block_size, a.frames, 1e3 * a.stuffed.session_seconds, options.payload);
  std::fprintf(text, "efficiency: %.1f %% like for like (the payload in full %d-byte frames takes %.3f ms, each frame with its "
              "actual stuff bits); XCP ceiling %.1f %%: this session reaches %.1f %% of it\n",
              100.0 * a.stuffed.efficiency(), a.fd ? kCanFdMaxDataLength : kCanMaxDataLength,
              1e3 * a.stuffed.full_frames_seconds, 100.0 * a.stuffed.ceiling(),
              100.0 * a.stuffed.efficiency() / a.stuffed.ceiling());
  std::fprintf(text, "  without stuff bits on either side: %.1f %%, XCP ceiling %.1f %% (%.1f %% of it)\n",
              100.0 * a.unstuffed.efficiency(), 100.0 * a.unstuffed.ceiling(),
              100.0 * a.unstuffed.efficiency() / a.unstuffed.ceiling());
  std::fprintf(text, "payload rate: %.1f kB/s = %.2f x the classic 8-byte-frame limit at %.0f bit/s nominal (%.1f kB/s: the "
              "payload in full 8-byte frames, each frame with its actual stuff bits)\n",
              a.rate_stuffed.payload_bytes_per_s / 1e3, a.rate_stuffed.ratio(), options.nominal_bit_rate,
              a.rate_stuffed.classic_limit_bytes_per_s / 1e3);
  std::fprintf(text, "  without stuff bits on either side: %.1f kB/s = %.2f x %.1f kB/s (8 bytes per 111 bits)\n",
              a.rate_unstuffed.payload_bytes_per_s / 1e3, a.rate_unstuffed.ratio(), a.rate_unstuffed.classic_limit_bytes_per_s / 1e3);
  report["download"] = {{"kind", kind},
                        {"max_cto", a.max_cto},
                        {"max_block_size", a.max_block_size},
                        {"frames", a.frames},
                        {"ms", 1e3 * a.stuffed.session_seconds},
                        {"payload_bytes", options.payload},
                        {"efficiency_like_for_like", a.stuffed.efficiency()},
                        {"xcp_ceiling", a.stuffed.ceiling()},
                        {"efficiency_without_stuff_bits", a.unstuffed.efficiency()},
                        {"xcp_ceiling_without_stuff_bits", a.unstuffed.ceiling()},
                        {"payload_bytes_per_s", a.rate_stuffed.payload_bytes_per_s},
                        {"classic_limit_bytes_per_s", a.rate_stuffed.classic_limit_bytes_per_s},
                        {"ratio_to_classic_limit", a.rate_stuffed.ratio()}};
  return print_json();
}

}  // namespace
}  // namespace rths::host
