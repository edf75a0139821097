// Lock-free hand-off of the newest value from a writer that may interrupt the reader:
// the 1 kHz attitude interrupt (writer) gives the 200 Hz position interrupt (reader,
// lower priority) the state snapshot of the tick that requested it. Platform-free.
//
// fc::LatestValue (firmware/app/latest_value.hpp) is correct when the reader cannot be
// preempted by the writer; here it can, and with two slots a reader held off for two
// writes would read a slot being overwritten. Three slots and an atomic exchange make
// both sides wait-free with no such window: the writer fills its private back slot and
// swaps it with the shared middle slot; the reader swaps its private front slot with the
// middle only when the middle holds something new. No slot is ever owned by both.
#pragma once

#include <atomic>
#include <cstdint>

namespace fc::app {

template <typename V>
class TripleBuffer {
  static_assert(std::atomic<std::uint32_t>::is_always_lock_free);

 public:
  /// Writer side.
  void publish(const V& value) {
    slots_[back_] = value;
    const std::uint32_t previous = middle_.exchange(back_ | kFresh, std::memory_order_acq_rel);
    back_ = previous & kIndexMask;
  }

  /// Writer side, in place (no copy on the writer's stack): fill back(), then publish_back().
  V& back() { return slots_[back_]; }
  void publish_back() {
    const std::uint32_t previous = middle_.exchange(back_ | kFresh, std::memory_order_acq_rel);
    back_ = previous & kIndexMask;
  }

  /// Reader side, in place: the newest value published since the last read, valid until the
  /// reader's next read; nullptr when nothing new was published.
  const V* read_fresh() {
    if ((middle_.load(std::memory_order_relaxed) & kFresh) == 0U) return nullptr;
    const std::uint32_t previous = middle_.exchange(front_, std::memory_order_acq_rel);
    front_ = previous & kIndexMask;
    return &slots_[front_];
  }

  /// Reader side: the newest value published since the last successful read; false
  /// (out untouched) when nothing new was published.
  bool read_fresh(V& out) {
    if ((middle_.load(std::memory_order_relaxed) & kFresh) == 0U) return false;
    const std::uint32_t previous = middle_.exchange(front_, std::memory_order_acq_rel);
    front_ = previous & kIndexMask;
    out = slots_[front_];
    return true;
  }

 private:
  static constexpr std::uint32_t kIndexMask = 0x3U;
  static constexpr std::uint32_t kFresh = 0x4U;
  V slots_[3]{};
  std::uint32_t back_ = 0;   // writer's
  std::uint32_t front_ = 2;  // reader's
  std::atomic<std::uint32_t> middle_{1};
};

}  // namespace fc::app
