#pragma once
#include <cstdint>

#include "FreeRTOS.h"
#include "queue.h"
#include "drivers/can/can_frame.hpp"
// The communication task's transport on the RTOS images: two statically allocated FreeRTOS
// queues of CAN frames, commands in and responses out. The node side is a CanController
// (drivers/can/can_controller.hpp) for XcpOnCan; the far side (a CAN controller's RX
// interrupt on a board that has one, the scripted master's task on the mps2 images) delivers
// and collects frames. A frame longer than a classic CAN frame can be (length above 8) is
// refused here, counted, and never reaches the XCP slave. Board-independent.
namespace rths::rtos {

class QueueCanTransport {
 public:
  static constexpr UBaseType_t kDepth = 16;

  void create() {
    commands_ = xQueueCreateStatic(kDepth, sizeof(CanFrame), command_storage_, &command_queue_);
    responses_ = xQueueCreateStatic(kDepth, sizeof(CanFrame), response_storage_, &response_queue_);
  }

  // Node side (the communication task), non-blocking.
  bool receive(CanFrame& frame) {
    while (xQueueReceive(commands_, &frame, 0) == pdTRUE) {
      if (frame.length <= kCanMaxDataLength) return true;
      ++refused_oversized_;  // not a CAN frame: dropped before the slave
    }
    return false;
  }
  bool send(const CanFrame& frame) { return xQueueSend(responses_, &frame, 0) == pdTRUE; }
  // Blocks the communication task until a command is waiting.
  void wait_for_command() {
    CanFrame frame;
    xQueuePeek(commands_, &frame, portMAX_DELAY);
  }

  // Far side.
  void deliver(const CanFrame& frame) { xQueueSend(commands_, &frame, portMAX_DELAY); }
  bool collect(CanFrame& frame, TickType_t timeout) { return xQueueReceive(responses_, &frame, timeout) == pdTRUE; }

  std::uint32_t refused_oversized() const { return refused_oversized_; }

 private:
  QueueHandle_t commands_ = nullptr;
  QueueHandle_t responses_ = nullptr;
  StaticQueue_t command_queue_{};
  StaticQueue_t response_queue_{};
  std::uint8_t command_storage_[kDepth * sizeof(CanFrame)] = {};
  std::uint8_t response_storage_[kDepth * sizeof(CanFrame)] = {};
  volatile std::uint32_t refused_oversized_ = 0;  // written by the node side only
};

}  // namespace rths::rtos
