#include "bsp/rtos/scripted_xcp_master.hpp"

#include <cstring>
#include <initializer_list>

#include "firmware/xcp/xcp_memory_map.hpp"
#include "firmware/xcp/xcp_protocol.hpp"

namespace rths::rtos {
namespace {

using namespace rths::xcp;

constexpr std::uint8_t kDataPerDownload = 6;  // CAN: 8 bytes less command and count

void put_le32(std::uint8_t* at, std::uint32_t value) {
  for (int i = 0; i < 4; ++i) at[i] = std::uint8_t(value >> (8 * i));
}

void frame_of(CanFrame& frame, std::initializer_list<std::uint8_t> bytes) {
  frame = CanFrame{};
  for (std::uint8_t b : bytes) frame.data[frame.length++] = b;
}

// Malformed frames and the error each must get (kNoAnswer: the transport or the slave drops it).
constexpr std::uint8_t kNoAnswer = 0xFE;
struct Malformed {
  std::uint8_t length;  // what the frame claims; above 8 is an oversized frame
  std::uint8_t bytes[8];
  std::uint8_t expected_error;
};
constexpr Malformed kMalformed[] = {
    {1, {0xC0}, ERR_CMD_UNKNOWN},                                   // no such command
    {3, {SET_MTA, 0, 0}, ERR_CMD_SYNTAX},                           // truncated
    {2, {DOWNLOAD, 0}, ERR_CMD_SYNTAX},                             // zero bytes
    {4, {DOWNLOAD, 6, 1, 2}, ERR_CMD_SYNTAX},                       // fewer bytes than it says
    {8, {SHORT_UPLOAD, 0, 0, 0, 0, 0, 2, 0}, ERR_OUT_OF_RANGE},     // zero bytes
    {4, {SET_CAL_PAGE, 0x00, 0, 1}, ERR_MODE_NOT_VALID},            // no mode
    {4, {SET_CAL_PAGE, 0x01, 0, 7}, ERR_PAGE_NOT_VALID},            // no such page
    {4, {SET_CAL_PAGE, 0x01, 3, 1}, ERR_SEGMENT_NOT_VALID},         // no such segment
    {9, {SHORT_UPLOAD, 4, 0, 0, 0, 0, 2, 0}, kNoAnswer},            // oversized: 9 bytes
    {64, {SET_CAL_PAGE, 0x01, 0, 1}, kNoAnswer},                    // oversized: an FD length
    {255, {CONNECT, 0}, kNoAnswer},                                 // oversized: nonsense length
    {0, {}, kNoAnswer},                                             // empty: the slave ignores it
};
constexpr std::uint32_t kMalformedCount = sizeof(kMalformed) / sizeof(kMalformed[0]);

}  // namespace

void make_alternating_sets(const CoefficientImage& image, CoefficientImage& set_a, CoefficientImage& set_b) {
  set_a = image;
  set_a.flags |= kFlagBumpless;
  set_b = set_a;
  set_a.design_id = 0xA5E7000Au;
  set_b.design_id = 0xA5E7000Bu;
  seal_coefficient_image(set_a);
  seal_coefficient_image(set_b);
}

void ScriptedXcpMaster::start(MasterScript script) {
  script_ = script;
  step_ = Step::connect;
  awaiting_ = false;
  finishing_ = false;
  cycle_ = 0;
  malformed_index_ = 0;
  counters_ = MasterCounters{};
}

// A and B in turn, by accepted activations, so that each published set differs from the one
// before; a corrupted cycle carries a broken copy of the set that would come next.
const CoefficientImage& ScriptedXcpMaster::next_set() const {
  return counters_.activations_accepted % 2 == 0 ? set_a_ : set_b_;
}

const CoefficientImage& ScriptedXcpMaster::cycle_image() const { return cycle_ % 4 == 3 ? corrupted_ : next_set(); }

void ScriptedXcpMaster::start_cycle() {
  offset_ = 0;
  if (cycle_ % 4 == 3) {
    corrupted_ = next_set();
    reinterpret_cast<std::uint8_t*>(&corrupted_)[100] ^= 0x10;  // after sealing: the CRC no longer fits
  }
  step_ = Step::set_mta;
}

void ScriptedXcpMaster::after_cycle() {
  ++cycle_;
  malformed_index_ = 0;
  step_ = finishing_ ? Step::done : Step::malformed;
}

bool ScriptedXcpMaster::next_frame(CanFrame& frame) {
  if (awaiting_ || step_ == Step::done) return false;
  awaiting_ = true;
  expect_ok();
  switch (step_) {
    case Step::connect:
      frame_of(frame, {CONNECT, 0});
      break;
    case Step::select_staged:  // XCP access to the staged page: downloads land there
      frame_of(frame, {SET_CAL_PAGE, kPageModeXcp, 0, kStagedPage});
      break;
    case Step::set_mta:
      frame_of(frame, {SET_MTA, 0, 0, 0, 0, 0, 0, 0});
      put_le32(&frame.data[4], kCalibrationSegmentAddress);
      break;
    case Step::download: {
      const std::uint32_t left = sizeof(CoefficientImage) - offset_;
      last_chunk_ = std::uint8_t(left < kDataPerDownload ? left : kDataPerDownload);
      frame_of(frame, {DOWNLOAD, last_chunk_});
      std::memcpy(&frame.data[2], reinterpret_cast<const std::uint8_t*>(&cycle_image()) + offset_, last_chunk_);
      frame.length = std::uint8_t(2 + last_chunk_);
      break;
    }
    case Step::activate:
      frame_of(frame, {SET_CAL_PAGE, kPageModeEcu, 0, kStagedPage});
      if (cycle_ % 4 == 3) expected_error_ = ERR_PAGE_NOT_VALID;
      break;
    case Step::malformed: {
      const Malformed& m = kMalformed[malformed_index_];
      frame = CanFrame{};
      frame.length = m.length;
      std::memcpy(frame.data, m.bytes, sizeof frame.data);
      expected_error_ = m.expected_error;
      if (m.length > kCanMaxDataLength) ++counters_.oversized_sent;
      if (m.expected_error == kNoAnswer) {
        awaiting_ = false;
        if (++malformed_index_ == kMalformedCount) start_cycle();
      }
      break;
    }
    case Step::poll_status:
      frame_of(frame, {GET_STATUS});
      break;
    case Step::poll_upload:
      frame_of(frame, {SHORT_UPLOAD, 4, 0, 0, 0, 0, 0, 0});
      put_le32(&frame.data[4], kNodeStatusAddress);
      break;
    case Step::done:
      return false;
  }
  ++counters_.frames_sent;
  return true;
}

void ScriptedXcpMaster::on_response(const CanFrame& response) {
  ++counters_.responses;
  if (!awaiting_) {
    ++counters_.unexpected_responses;  // an answer to a frame that must get none
    return;
  }
  awaiting_ = false;
  const bool ok = response.length >= 1 && response.data[0] == kPidResponse;
  const std::uint8_t error = response.length >= 2 && response.data[0] == kPidError ? response.data[1] : 0xFF;
  if (step_ == Step::activate && error == ERR_CMD_BUSY) {
    ++counters_.activations_busy;  // the tick has not taken the previous set yet: ask again
    return;
  }
  const bool as_expected = expected_error_ == kExpectOk ? ok : (!ok && error == expected_error_);
  if (!as_expected) ++counters_.unexpected_responses;
  switch (step_) {
    case Step::connect:
      step_ = script_ == MasterScript::poll ? Step::poll_status : Step::select_staged;
      break;
    case Step::select_staged:
      start_cycle();
      break;
    case Step::set_mta:
      step_ = Step::download;
      break;
    case Step::download:
      offset_ += last_chunk_;
      if (offset_ == sizeof(CoefficientImage)) step_ = Step::activate;
      break;
    case Step::activate:
      if (cycle_ % 4 == 3) {
        if (as_expected) ++counters_.corrupted_sets_refused;
      } else if (ok) {
        ++counters_.activations_accepted;
      }
      after_cycle();
      break;
    case Step::malformed:
      if (as_expected) ++counters_.malformed_refused;
      if (++malformed_index_ == kMalformedCount) start_cycle();
      break;
    case Step::poll_status:
      step_ = Step::poll_upload;
      break;
    case Step::poll_upload:
      step_ = finishing_ ? Step::done : Step::poll_status;
      break;
    case Step::done:
      break;
  }
}

}  // namespace rths::rtos
