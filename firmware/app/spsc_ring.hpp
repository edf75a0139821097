// Fixed-capacity lock-free ring from one producer to one consumer.
//
// The producer pushes, the consumer pops: fc_node's position loop and its log writer
// outside the real-time path; on the STM32F405 the CAN receive interrupt and the 1 kHz
// loop it preempts (hal/stm32f405/bxcan). Platform-free: std::atomic only. Each side owns one index and only reads the other's: the producer publishes a
// filled slot with a release store of head_, the consumer frees a slot with a release
// store of tail_. Neither side waits, allocates or takes a lock. A push into a full ring
// is refused and counted (dropped()): the producer never overwrites what the consumer may
// be reading, and the loss is visible.
//
// Indices run freely over 32 bits (wrapping); Capacity is a power of two so that
// index & (Capacity - 1) is the slot and head - tail the fill level across the wrap.
#pragma once

#include <atomic>
#include <cstddef>
#include <cstdint>

namespace fc {

template <typename V, std::size_t Capacity>
class SpscRing {
 public:
  static_assert(Capacity >= 2 && (Capacity & (Capacity - 1)) == 0, "Capacity must be a power of two");
  static_assert(Capacity <= (std::size_t{1} << 31), "fill level must fit the 32-bit index difference");
  static_assert(std::atomic<std::uint32_t>::is_always_lock_free, "the ring must not take a lock");

  static constexpr std::size_t capacity() { return Capacity; }

  /// Producer side. False (and dropped() + 1) when the ring is full.
  bool push(const V& value) {
    return push_with([&value](V& slot) { slot = value; });
  }

  /// Producer side, in place: fill(slot) writes every field of the free slot, which is then
  /// published (no copy through a temporary: the CAN receive interrupt's frames). False (and
  /// dropped() + 1, fill not called) when the ring is full.
  template <typename Fill>
  bool push_with(const Fill& fill) {
    const std::uint32_t head = head_.load(std::memory_order_relaxed);
    if (head - tail_.load(std::memory_order_acquire) >= Capacity) {
      dropped_.store(dropped_.load(std::memory_order_relaxed) + 1U, std::memory_order_relaxed);
      return false;
    }
    fill(slots_[head & kMask]);
    head_.store(head + 1U, std::memory_order_release);
    return true;
  }

  /// Consumer side. False when the ring is empty.
  bool pop(V& out) {
    const std::uint32_t tail = tail_.load(std::memory_order_relaxed);
    if (head_.load(std::memory_order_acquire) == tail) return false;
    out = slots_[tail & kMask];
    tail_.store(tail + 1U, std::memory_order_release);
    return true;
  }

  /// Records waiting (exact on either side for its own view; a snapshot otherwise).
  std::size_t size() const {
    return head_.load(std::memory_order_acquire) - tail_.load(std::memory_order_acquire);
  }
  /// Pushes refused because the ring was full.
  std::uint32_t dropped() const { return dropped_.load(std::memory_order_relaxed); }

 private:
  static constexpr std::uint32_t kMask = static_cast<std::uint32_t>(Capacity - 1);
  V slots_[Capacity]{};
  std::atomic<std::uint32_t> head_{0};     ///< written by the producer only
  std::atomic<std::uint32_t> tail_{0};     ///< written by the consumer only
  std::atomic<std::uint32_t> dropped_{0};  ///< written by the producer only
};

}  // namespace fc
