// fc_node's tick clock in lockstep: the sender's sample times (the plant is the time master),
// kept monotonic when the sender is replaced.
//
// A sample time behind the last tick's is a new source: a plant killed and started again,
// whose sample clock restarts at 0. (The FD receiver refuses a sample time that goes
// backwards inside its transfer-ID window, sample_time_backwards; it takes any sample time
// once 16 ms of receive time have passed without an accepted sample, so such a sample came
// across a gap.) It is counted (new_sources(), fc_node.json `sample_clock_new_sources`) and
// placed one period after the last tick, and every later sample of that source by the same
// offset: the programs' clock never runs backwards, and the old source's state is lost on
// that tick (fc_node.hpp: the programs' state-loss rule, docs/reliability.md). Without a new
// source the offset is 0: the tick time is the sample time, as before.
// The classic state's clock (accepted transfers x 1 ms) never goes backwards: a restarted
// sender is not seen here.
#pragma once

#include <cstdint>

namespace fc::app::linux_node {

class LockstepSampleClock {
 public:
  static constexpr std::uint64_t kPeriodUs = 1000;

  struct Placed {
    std::uint64_t tick_us = 0;  ///< the node's time of the sample
    bool new_source = false;    ///< its sample time was behind the last tick's
  };

  /// The node's time of a sample with the sender's sample_us (valid or rejected for its value).
  Placed place(std::uint64_t sample_us) {
    const std::uint64_t t = sample_us + offset_us_;
    if (!ticked_ || t >= last_tick_us_) return Placed{t, false};
    offset_us_ = last_tick_us_ + kPeriodUs - sample_us;
    ++new_sources_;
    return Placed{last_tick_us_ + kPeriodUs, true};
  }

  /// The node ticked at tick_us (a time place() returned).
  void ticked(std::uint64_t tick_us) {
    last_tick_us_ = tick_us;
    ticked_ = true;
  }

  bool ticked_any() const { return ticked_; }
  std::uint64_t last_tick_us() const { return last_tick_us_; }
  std::uint64_t offset_us() const { return offset_us_; }
  std::uint32_t new_sources() const { return new_sources_; }

 private:
  std::uint64_t offset_us_ = 0;
  std::uint64_t last_tick_us_ = 0;
  bool ticked_ = false;
  std::uint32_t new_sources_ = 0;
};

}  // namespace fc::app::linux_node
