// When a received CAN frame arrived, from what the receive interrupt can afford to note.
//
// The interrupt stamps each frame with the low 32 bits of the tick count (one load,
// TickTimer::tick_count_low()) instead of the microsecond time (TickTimer::now_us(): a masked
// 64-bit read and a multiply, about 40 instructions, for each of up to 8 frames per 1 ms).
// The 1 kHz side takes the frame within a few ticks; it widens the stamp against its own
// 64-bit count, read once per drain, and gives the frame the start of the tick period it
// arrived in: never later than the arrival, at most one period earlier (plus TIM2's entry
// latency, for a frame that came between CNT's wrap and the tick's count): a frame looks at
// most about 1 ms older than it is, never younger. The state freshness (50 ms), the link
// (1 s), the ESC status (500 ms) and the transfer-ID timeouts (16 ms, 1 s) move by that
// much. The state transfer's 1 ms reassembly timeout (`> 1000 us` between its first and
// latest frame) now drops a transfer whose frames are stamped two ticks apart and keeps one
// stamped a tick apart: it acts somewhere between 1 and 2 ms of true span instead of at 1 ms;
// a transfer kept is still whole (same transfer ID, toggles, CRC), only up to 1 ms older
// (docs/target.md "The receive interrupt").
#pragma once

#include <cstdint>
#include <limits>

namespace fc::hal::stm32f405 {

/// The tick count at one drain, and the arrival times of the frames it takes.
class ArrivalClock {
 public:
  /// `ticks_now`: the tick count now (at or after every stamp it will be asked about, by
  /// less than 2^32 ticks, 49.7 days); `period_us` > 0.
  constexpr ArrivalClock(std::uint64_t ticks_now, std::uint32_t period_us)
      : ticks_now_(ticks_now),
        now_start_us_(ticks_now * period_us),
        period_us_(period_us),
        short_wait_ticks_(period_us == 0U ? 0U : std::numeric_limits<std::uint32_t>::max() / period_us) {}

  /// The start [us] of the tick period in which a frame stamped `arrival_tick_low` arrived:
  /// (ticks_now - ticks since the stamp) * period, the ticks since in 32 bits across the
  /// stamp's wrap.
  constexpr std::uint64_t period_start_us(std::uint32_t arrival_tick_low) const {
    const std::uint32_t ticks_since = static_cast<std::uint32_t>(ticks_now_) - arrival_tick_low;
    // Every frame of a drain that runs each tick (the ring holds 16): a 32-bit product
    // (written as the 64-bit one, GCC redoes the 64-bit multiply for each frame: +17).
    if (ticks_since <= short_wait_ticks_) {
      const std::uint32_t back_us = ticks_since * period_us_;  // fits: ticks_since <= short_wait_ticks_
      return now_start_us_ - back_us;
    }
    return (ticks_now_ - ticks_since) * period_us_;
  }

 private:
  std::uint64_t ticks_now_;
  std::uint64_t now_start_us_;
  std::uint32_t period_us_;
  std::uint32_t short_wait_ticks_;  ///< the longest wait whose microseconds fit 32 bits
};

}  // namespace fc::hal::stm32f405
