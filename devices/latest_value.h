// The newest value from one producer thread to one consumer thread, lock-free (a triple buffer):
// the producer never waits and never overwrites what the consumer is reading, and the consumer
// always gets the most recent complete value. The servo loop publishes its snapshot through one,
// so a UI that looks only now and then still sees the current tick, not a backlog.
#pragma once

#include <atomic>
#include <cstdint>

namespace hst::dev {

template <typename T>
class LatestValue {
 public:
  // producer: the slot to fill, then Publish()
  T& back() { return slots_[back_]; }
  void Publish() {
    const std::uint8_t previous = middle_.exchange(static_cast<std::uint8_t>(back_ | kFresh), std::memory_order_acq_rel);
    back_ = previous & kIndex;
  }

  // consumer: true and *value set when something new was published since the last call
  bool Take(T* value) {
    if ((middle_.load(std::memory_order_acquire) & kFresh) == 0) return false;
    const std::uint8_t previous = middle_.exchange(front_, std::memory_order_acq_rel);
    front_ = previous & kIndex;
    *value = slots_[front_];
    return true;
  }

 private:
  static constexpr std::uint8_t kIndex = 0x3;
  static constexpr std::uint8_t kFresh = 0x4;

  T slots_[3];
  std::uint8_t back_ = 0;                   // producer's slot
  std::atomic<std::uint8_t> middle_{1};     // the exchanged slot, with the fresh bit
  std::uint8_t front_ = 2;                  // consumer's slot
};

}  // namespace hst::dev
