// libFuzzer target for the XCP slave's command handler. The input is a stream of command
// packets (first byte of each: its length, 0..8, taken modulo 9) sent to one slave; the first
// input byte chooses whether calibration starts locked. A valid image is staged now and then
// so that activations get exercised too. After every packet the invariants are checked and a
// violation aborts (which libFuzzer reports as a crash):
//   - every response packet is 1..8 bytes and starts with RES or ERR, or is the event
//     EV_SESSION_TERMINATED (a CONNECT during a session);
//   - every set that becomes active passes the activation check (nothing invalid is activated);
//   - the active set changes only on an accepted activation.
#include <cstdint>
#include <cstdlib>
#include <cstring>

#include "firmware/calibration/activation_check.hpp"
#include "firmware/calibration/calibration_pages.hpp"
#include "firmware/tick/rig_configuration.hpp"
#include "firmware/xcp/xcp_slave.hpp"

namespace {

rths::CalibrationPages pages;

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace rths;
  if (size == 0) return 0;
  pages.boot(nullptr, make_inner_loop_only_image(kThesisTickRateHz), kThesisTickRateHz);
  xcp::XcpSlaveConfiguration configuration;
  configuration.tick_rate_hz = kThesisTickRateHz;
  configuration.calibration_protected = (data[0] & 1) != 0;
  configuration.seed_entropy = data[0];
  xcp::XcpSlave slave(pages, configuration);
  if (data[0] & 2) slave.set_test_running(true);
  std::uint32_t activations = pages.activations();
  static CoefficientImage active_before;
  active_before = pages.active();

  std::size_t position = 1;
  while (position < size) {
    const std::size_t length = data[position++] % 9;
    std::uint8_t packet[8] = {};
    const std::size_t available = size - position < length ? size - position : length;
    std::memcpy(packet, data + position, available);
    position += available;
    const int responses = slave.handle(packet, available);
    if (responses < 0 || responses > xcp::kMaxResponsePackets) std::abort();
    for (int i = 0; i < responses; ++i) {
      const xcp::XcpPacket& r = slave.response(i);
      if (r.length < 1 || r.length > 8) std::abort();
      const bool event = r.data[0] == xcp::kPidEvent && r.length == 2 && r.data[1] == xcp::kEventSessionTerminated;
      if (r.data[0] != xcp::kPidResponse && r.data[0] != xcp::kPidError && !event) std::abort();
    }
    // The active set is checked in full whenever it changes; otherwise it must equal the last
    // checked one byte for byte (cheaper than the CRC every packet, and as strict).
    if (pages.activations() != activations) {
      activations = pages.activations();
      if (check_activation(pages.active(), kThesisTickRateHz) != Status::ok) std::abort();
      if (std::memcmp(&pages.active(), &pages.staged(), sizeof(CoefficientImage)) != 0) std::abort();
      active_before = pages.active();
    } else if (std::memcmp(&pages.active(), &active_before, sizeof(CoefficientImage)) != 0) {
      std::abort();
    }
    pages.take_pending();  // the tick
    // Sometimes stage a whole valid set directly, so that SET_CAL_PAGE activations succeed.
    if (packet[0] == 0xEB && (packet[1] & 0x40)) {
      pages.staged() = make_inner_loop_only_image(kThesisTickRateHz);
      pages.staged().design_id = packet[2];
      seal_coefficient_image(pages.staged());
    }
  }
  return 0;
}
