#pragma once
#include <cstdint>

#include "drivers/can/can_frame.hpp"
#include "firmware/coefficients/coefficient_image.hpp"
// The far end of the RTOS images' test transport: a calibration master scripted into the image,
// speaking XCP on CAN frames to the node's communication task the way `rths upload` does over
// a real bus (CONNECT, SET_CAL_PAGE to the staged page, SET_MTA, DOWNLOAD of 6 bytes a frame,
// SET_CAL_PAGE ECU to activate). Portable and OS-free: the image's peer task moves its frames
// through the transport's queues; tests/rtos drives it against the XcpSlave on the host.
//
// Scripts:
//  - poll: CONNECT, then GET_STATUS and a SHORT_UPLOAD of the node's status block, for ever
//    (keeps the communication path busy; the coefficients never change);
//  - stress: activation cycles of two bumpless sets A and B in turn (the same coefficients,
//    different design_id, so the control law is the same but every activation is a real switch);
//    every fourth cycle downloads a copy of the next set with one byte flipped after sealing,
//    which the node must refuse (ERR_PAGE_NOT_VALID) and never publish; between cycles a
//    batch of malformed frames (each with the error it must get) and oversized frames (length
//    above 8, which the transport must refuse before the slave sees them; no answer).
// Every response is checked against what the step expects; anything else is counted in
// `unexpected_responses` (the tests require 0).
namespace rths::rtos {

enum class MasterScript : std::uint8_t { poll, stress };

struct MasterCounters {
  std::uint32_t frames_sent = 0;
  std::uint32_t responses = 0;
  std::uint32_t activations_accepted = 0;  // RES to SET_CAL_PAGE ECU
  std::uint32_t activations_busy = 0;      // ERR_CMD_BUSY: the tick had not taken the previous one
  std::uint32_t corrupted_sets_refused = 0;
  std::uint32_t malformed_refused = 0;     // malformed frames answered with their expected error
  std::uint32_t oversized_sent = 0;        // frames longer than 8 (the transport must drop them)
  std::uint32_t unexpected_responses = 0;
};

class ScriptedXcpMaster {
 public:
  // `set_a` and `set_b`: sealed, bumpless images (make_alternating_sets()).
  ScriptedXcpMaster(const CoefficientImage& set_a, const CoefficientImage& set_b) : set_a_(set_a), set_b_(set_b) {}
  // Starts (or restarts) a script from its CONNECT.
  void start(MasterScript script);

  // The next frame to send. Returns false when the master waits for a response first.
  bool next_frame(CanFrame& frame);
  // Whether the frame just given by next_frame() is answered (false: oversized frames and the
  // empty one, which get no response).
  bool expects_response() const { return awaiting_; }
  void on_response(const CanFrame& response);

  const MasterCounters& counters() const { return counters_; }
  // Stops after the current activation cycle (stress) or poll (poll); done() then.
  void finish() { finishing_ = true; }
  bool done() const { return step_ == Step::done; }

 private:
  enum class Step : std::uint8_t { connect, select_staged, set_mta, download, activate, malformed, poll_status, poll_upload, done };

  void start_cycle();
  const CoefficientImage& next_set() const;
  const CoefficientImage& cycle_image() const;
  void expect_ok() { expected_error_ = kExpectOk; }
  void after_cycle();

  static constexpr std::uint8_t kExpectOk = 0xFF;

  MasterScript script_ = MasterScript::poll;
  const CoefficientImage& set_a_;
  const CoefficientImage& set_b_;
  CoefficientImage corrupted_{};
  Step step_ = Step::done;
  bool awaiting_ = false;
  bool finishing_ = false;
  std::uint8_t expected_error_ = kExpectOk;
  std::uint32_t cycle_ = 0;
  std::uint32_t offset_ = 0;       // bytes of the image downloaded in this cycle
  std::uint8_t last_chunk_ = 0;
  std::uint32_t malformed_index_ = 0;
  MasterCounters counters_;
};

// Sets A and B for the stress script: `image` with kFlagBumpless and design_id 0xA5E7000A /
// 0xA5E7000B, resealed.
void make_alternating_sets(const CoefficientImage& image, CoefficientImage& set_a, CoefficientImage& set_b);

}  // namespace rths::rtos
