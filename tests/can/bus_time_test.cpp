// The download efficiency of `rths bus-time` on made-up logs whose bus time is known in closed
// form: the best XCP session (one SET_MTA, blocks of MAX_BS packets) reaches its own ceiling,
// a session with a SET_MTA before every block does not, and the numbers equal the bit counts
// worked out by hand (no stuff bits: 111 bits an 8-byte frame, 47 + 8n for n bytes).
#include <gtest/gtest.h>

#include <algorithm>

#include "firmware/xcp/xcp_protocol.hpp"
#include "host-tools/upload/can_bus_time.hpp"

namespace rths {
namespace {

using Bytes = std::vector<std::uint8_t>;

struct LogBuilder {
  std::vector<host::LoggedCanFrame> frames;
  bool fd = false;
  void add(std::uint32_t id, const Bytes& bytes) {
    host::LoggedCanFrame f{double(frames.size()), "vcan0", {}};
    f.frame.id = id;
    f.frame.fd = fd;
    f.frame.length = std::uint8_t(fd ? can_fd_length_at_least(bytes.size()) : bytes.size());
    std::copy(bytes.begin(), bytes.end(), f.frame.data);
    frames.push_back(f);
  }
  // A download of `payload` bytes in blocks of `block` bytes, `per_packet` bytes a packet.
  void download(const Bytes& payload, std::size_t block, std::size_t per_packet, bool set_mta_every_block) {
    add(0x7F0, {xcp::CONNECT, 0});
    add(0x7F1, {0xFF, 0x01, 0xC0, std::uint8_t(per_packet + 2), std::uint8_t(per_packet + 2), 0, 1, 1});
    add(0x7F0, {xcp::GET_COMM_MODE_INFO});
    add(0x7F1, {0xFF, 0, 1, 0, 42, 0, 0, 0x10});
    for (std::size_t start = 0; start < payload.size(); start += block) {
      if (start == 0 || set_mta_every_block) {
        const std::uint32_t address = 0x10000u + std::uint32_t(start);
        add(0x7F0, {xcp::SET_MTA, 0, 0, 0, std::uint8_t(address), std::uint8_t(address >> 8), std::uint8_t(address >> 16), 0});
        add(0x7F1, {0xFF});
      }
      const std::size_t end = std::min(payload.size(), start + block);
      for (std::size_t offset = start; offset < end; offset += per_packet) {
        Bytes packet{std::uint8_t(offset == start ? xcp::DOWNLOAD : xcp::DOWNLOAD_NEXT), std::uint8_t(end - offset)};
        packet.insert(packet.end(), payload.begin() + long(offset), payload.begin() + long(std::min(end, offset + per_packet)));
        add(0x7F0, packet);
      }
      add(0x7F1, {0xFF});
    }
    add(0x7F0, {xcp::DISCONNECT});
    add(0x7F1, {0xFF});
  }
};

Bytes payload_of(std::size_t size) {
  Bytes bytes(size);
  for (std::size_t i = 0; i < size; ++i) bytes[i] = std::uint8_t(i * 37 + 11);
  return bytes;
}

TEST(DownloadEfficiency, BestClassicSessionMatchesTheHandCount) {
  LogBuilder log;
  log.download(payload_of(2664), 252, 6, false);
  host::BusTimeOptions options;
  options.payload = 2664;
  const host::DownloadAnalysis a = host::analyze_download(log.frames, options);
  EXPECT_FALSE(a.fd);
  EXPECT_EQ(a.max_cto, 8);
  EXPECT_EQ(a.max_block_size, 42);
  // By hand, without stuff bits: SET_MTA 111 + its RES 55; 10 blocks of 42 frames of 111 bits and
  // a RES; the last 144 bytes in 24 frames and a RES. Full frames: 333 of 111 bits.
  const double session_bits = 111 + 55 + 10 * (42 * 111 + 55) + (24 * 111 + 55);
  const double full_bits = 333 * 111;
  EXPECT_NEAR(a.unstuffed.session_seconds, session_bits / 1e6, 1e-12);
  EXPECT_NEAR(a.unstuffed.full_frames_seconds, full_bits / 1e6, 1e-12);
  EXPECT_NEAR(a.unstuffed.efficiency(), full_bits / session_bits, 1e-12);  // 73.8 %
  EXPECT_NEAR(a.unstuffed.efficiency(), 0.7384, 5e-4);
  EXPECT_NEAR(a.unstuffed.ceiling(), a.unstuffed.efficiency(), 1e-12) << "the best session is the ceiling";
  EXPECT_NEAR(a.stuffed.ceiling(), a.stuffed.efficiency(), 1e-12);
  EXPECT_LT(a.stuffed.efficiency(), 0.75) << "6 of 8 bytes a frame";
}

TEST(DownloadEfficiency, ASetMtaBeforeEveryBlockFallsShortOfTheCeiling) {
  LogBuilder log;
  log.download(payload_of(2664), 252, 6, true);
  host::BusTimeOptions options;
  options.payload = 2664;
  const host::DownloadAnalysis a = host::analyze_download(log.frames, options);
  const double session_bits = 11 * (111 + 55) + 10 * (42 * 111 + 55) + (24 * 111 + 55);
  EXPECT_NEAR(a.unstuffed.session_seconds, session_bits / 1e6, 1e-12);
  EXPECT_LT(a.unstuffed.efficiency(), a.unstuffed.ceiling());
  EXPECT_NEAR(a.unstuffed.efficiency(), 333.0 * 111 / session_bits, 1e-12);  // 71.5 %
}

TEST(DownloadEfficiency, CanFdRateAgainstTheClassicLimit) {
  LogBuilder log;
  log.fd = true;
  log.download(payload_of(2664), 248, 62, false);
  host::BusTimeOptions options;
  options.payload = 2664;
  const host::DownloadAnalysis a = host::analyze_download(log.frames, options);
  EXPECT_TRUE(a.fd);
  EXPECT_EQ(a.max_cto, 64);
  // Without stuff bits: a 64-byte FD frame is 67 + 512 = 579 bits, an 8-byte one 62 + 64 = 126,
  // a 1-byte RES 70; 10 blocks of 4 full frames, and the last 184 bytes in 2 full frames and one
  // of 2 + 60 bytes (a 64-byte frame too).
  const double session_bits = 126 + 70 + 10 * (4 * 579 + 70) + (3 * 579 + 70);
  EXPECT_NEAR(a.unstuffed.session_seconds, session_bits / 1e6, 1e-12);
  EXPECT_NEAR(a.rate_unstuffed.classic_limit_bytes_per_s, 8e6 / 111, 1e-6) << "333 frames of 111 bits for 2664 bytes";
  EXPECT_NEAR(a.rate_unstuffed.payload_bytes_per_s, 2664 / (session_bits / 1e6), 1e-6);
  EXPECT_NEAR(a.rate_unstuffed.ratio(), 2664 * 111 / (8 * session_bits), 1e-9);  // 1.43
  EXPECT_GT(a.rate_stuffed.ratio(), 1.3);
  options.data_bit_rate = 4e6;
  const host::DownloadAnalysis switched = host::analyze_download(log.frames, options);
  EXPECT_NEAR(switched.unstuffed.session_seconds, a.unstuffed.session_seconds, 1e-12) << "no BRS frames in this log";
}

TEST(DownloadEfficiency, RefusesALogWithoutTheWholePayload) {
  LogBuilder log;
  log.download(payload_of(100), 252, 6, false);
  host::BusTimeOptions options;
  options.payload = 2664;
  EXPECT_THROW(host::analyze_download(log.frames, options), std::runtime_error);
}

}  // namespace
}  // namespace rths
