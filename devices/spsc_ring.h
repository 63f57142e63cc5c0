// A bounded lock-free queue for exactly one producer thread and one consumer thread: how the
// servo loop talks to the UI (snapshots out, commands in) and feeds the recorder without locks.
//
// Wait-free on both sides: Push fails when full and Pop fails when empty, neither ever blocks or
// allocates (the storage is allocated once, in the constructor). Copying a T must not allocate
// either, so keep T a plain struct. Indices grow without wrapping (64-bit) and are masked into
// a power-of-two array; each side keeps a cached copy of the other's index so that the common
// case touches only its own cache line.
#pragma once

#include <atomic>
#include <cstddef>
#include <memory>
#include <new>

namespace hst::dev {

template <typename T>
class SpscRing {
 public:
  // room for at least `capacity` items (rounded up to a power of two, at least 2)
  explicit SpscRing(std::size_t capacity) {
    std::size_t size = 2;
    while (size < capacity) size *= 2;
    slots_ = std::make_unique<T[]>(size);
    mask_ = size - 1;
  }
  SpscRing(const SpscRing&) = delete;
  SpscRing& operator=(const SpscRing&) = delete;

  std::size_t capacity() const { return mask_ + 1; }

  // producer side: append a copy of item; false when the ring is full (nothing changes)
  bool Push(const T& item) {
    const std::size_t head = head_.load(std::memory_order_relaxed);
    if (head - cached_tail_ > mask_) {
      cached_tail_ = tail_.load(std::memory_order_acquire);
      if (head - cached_tail_ > mask_) return false;
    }
    slots_[head & mask_] = item;
    head_.store(head + 1, std::memory_order_release);
    return true;
  }

  // consumer side: take the oldest item; false when the ring is empty
  bool Pop(T* item) {
    const std::size_t tail = tail_.load(std::memory_order_relaxed);
    if (tail == cached_head_) {
      cached_head_ = head_.load(std::memory_order_acquire);
      if (tail == cached_head_) return false;
    }
    *item = slots_[tail & mask_];
    tail_.store(tail + 1, std::memory_order_release);
    return true;
  }

  // items waiting, as seen from either side at this instant (exact only when both are quiet)
  std::size_t SizeApprox() const {
    return head_.load(std::memory_order_acquire) - tail_.load(std::memory_order_acquire);
  }

 private:
  static constexpr std::size_t kLine = 64;  // cache line: keep the two sides' indices apart

  std::unique_ptr<T[]> slots_;
  std::size_t mask_ = 0;
  alignas(kLine) std::atomic<std::size_t> head_{0};  // next slot to write (producer owns)
  std::size_t cached_tail_ = 0;                       // producer's last view of tail_
  alignas(kLine) std::atomic<std::size_t> tail_{0};  // next slot to read (consumer owns)
  std::size_t cached_head_ = 0;                       // consumer's last view of head_
};

}  // namespace hst::dev
