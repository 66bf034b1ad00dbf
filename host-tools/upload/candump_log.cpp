#include "host-tools/upload/candump_log.hpp"

#include <cctype>
#include <cmath>
#include <cstdlib>
#include <sstream>
#include <stdexcept>

namespace rths::host {
namespace {

bool all_hex(const std::string& text) {
  for (char c : text)
    if (!std::isxdigit(static_cast<unsigned char>(c))) return false;
  return true;
}

}  // namespace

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
    // The time stamp: seconds, finite, not negative, never going back (candump -L writes them so).
    const std::string seconds = stamp.substr(1, stamp.size() - 2);
    char* end = nullptr;
    entry.time_s = std::strtod(seconds.c_str(), &end);
    if (seconds.empty() || *end != '\0' || !std::isfinite(entry.time_s) || entry.time_s < 0)
      throw bad("the time stamp must be a finite, non-negative number of seconds");
    if (!frames.empty() && entry.time_s < frames.back().time_s) throw bad("the time stamp goes back");
    entry.interface = interface;
    const std::size_t hash = body.find('#');
    if (hash == std::string::npos || (hash != 3 && hash != 8) || !all_hex(body.substr(0, hash)))
      throw bad("identifier must have 3 or 8 hex digits");
    entry.frame.extended = hash == 8;
    entry.frame.id = std::uint32_t(std::stoul(body.substr(0, hash), nullptr, 16));
    if (entry.frame.id > (entry.frame.extended ? 0x1FFFFFFFu : 0x7FFu))
      throw bad(entry.frame.extended ? "an extended identifier has 29 bits (at most 1FFFFFFF)"
                                     : "a standard identifier has 11 bits (at most 7FF)");
    std::string data = body.substr(hash + 1);
    if (!data.empty() && data[0] == 'R') throw bad("remote frames carry no data and are not counted here");
    if (!data.empty() && data[0] == '#') {
      if (data.size() < 2 || !all_hex(data.substr(1, 1))) throw bad("a CAN FD frame needs its flags digit after '##'");
      const unsigned flags = unsigned(std::stoul(data.substr(1, 1), nullptr, 16));
      entry.frame.fd = true;
      entry.frame.bit_rate_switch = (flags & 1u) != 0;
      data = data.substr(2);
    }
    const std::size_t bytes = data.size() / 2;
    const std::size_t most = entry.frame.fd ? kCanFdMaxDataLength : kCanMaxDataLength;
    if (data.size() % 2 != 0 || bytes > most || !all_hex(data))
      throw bad(entry.frame.fd ? "data must be 0 to 64 bytes in hex" : "data must be 0 to 8 bytes in hex");
    if (entry.frame.fd && can_fd_length_at_least(bytes) != bytes) throw bad("a CAN FD frame cannot have " + std::to_string(bytes) + " data bytes");
    entry.frame.length = std::uint8_t(bytes);
    for (std::size_t i = 0; i < bytes; ++i) entry.frame.data[i] = std::uint8_t(std::stoul(data.substr(2 * i, 2), nullptr, 16));
    frames.push_back(entry);
  }
  return frames;
}

}  // namespace rths::host
