#pragma once
#include <atomic>
#include <cstdint>
// A lock-free single-producer, single-consumer ring of fixed capacity, statically allocated.
// Made for a producer that must never wait: the control tick, an interrupt above the RTOS
// kernel that may not call it, writing its records for the telemetry task to drain (and, on a
// board with a CAN controller, an RX interrupt feeding the communication task).
//
// One 32-bit atomic index per side, each written by one side only: the producer stores the
// element, then publishes `head` with release order; the consumer reads up to `head`
// (acquire), then publishes `tail`. A full ring never blocks the producer: the element is
// dropped and counted (`overflows`), so a consumer that falls behind shows up in its counters,
// not in the producer's timing. Capacity is a power of two; indices run freely and wrap at
// 2^32 (their difference stays exact).
namespace rths {

template <class T, std::uint32_t Capacity>
class SpscRing {
  static_assert(Capacity >= 2 && (Capacity & (Capacity - 1)) == 0, "capacity must be a power of two");
  static_assert(std::atomic<std::uint32_t>::is_always_lock_free, "the indices must be single-word atomics");

 public:
  // Producer: false when the ring was full (the element is dropped and counted).
  bool push(const T& element) {
    const std::uint32_t head = head_.load(std::memory_order_relaxed);
    if (head - tail_.load(std::memory_order_acquire) >= Capacity) {
      overflows_.store(overflows_.load(std::memory_order_relaxed) + 1, std::memory_order_relaxed);
      return false;
    }
    slots_[head & (Capacity - 1)] = element;
    head_.store(head + 1, std::memory_order_release);
    return true;
  }

  // Consumer: false when the ring is empty.
  bool pop(T& element) {
    const std::uint32_t tail = tail_.load(std::memory_order_relaxed);
    if (head_.load(std::memory_order_acquire) == tail) return false;
    element = slots_[tail & (Capacity - 1)];
    tail_.store(tail + 1, std::memory_order_release);
    return true;
  }

  // Either side may read these (one word each).
  std::uint32_t overflows() const { return overflows_.load(std::memory_order_relaxed); }
  std::uint32_t pushed() const { return head_.load(std::memory_order_acquire); }
  std::uint32_t size() const { return head_.load(std::memory_order_acquire) - tail_.load(std::memory_order_acquire); }
  static constexpr std::uint32_t capacity() { return Capacity; }

 private:
  T slots_[Capacity];
  std::atomic<std::uint32_t> head_{0};       // written by the producer only
  std::atomic<std::uint32_t> tail_{0};       // written by the consumer only
  std::atomic<std::uint32_t> overflows_{0};  // written by the producer only
};

}  // namespace rths
