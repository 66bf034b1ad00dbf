#pragma once
#include <cstdint>

#include "FreeRTOS.h"
#include "task.h"
// A FreeRTOS task whose stack and control block are static storage (the images have no heap:
// configSUPPORT_DYNAMIC_ALLOCATION 0). Board-independent.
namespace rths::rtos {

template <std::uint32_t StackWords>
class StaticTask {
 public:
  TaskHandle_t create(TaskFunction_t body, const char* name, UBaseType_t priority, void* argument = nullptr) {
    handle_ = xTaskCreateStatic(body, name, StackWords, argument, priority, stack_, &control_);
    return handle_;
  }
  TaskHandle_t handle() const { return handle_; }
  static constexpr std::uint32_t stack_bytes() { return StackWords * sizeof(StackType_t); }

 private:
  StackType_t stack_[StackWords];
  StaticTask_t control_;
  TaskHandle_t handle_ = nullptr;
};

}  // namespace rths::rtos
