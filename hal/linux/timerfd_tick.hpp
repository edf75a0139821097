// A periodic tick from a Linux timerfd (CLOCK_MONOTONIC), e.g. 1 kHz for the real-time
// SIL. wait() blocks until the next expiration and returns how many periods elapsed since
// the last wait (more than 1: missed expirations, counted in missed()).
//
// Satisfies fc::hal::TickSource. On Linux the node's loop is single-threaded: the
// "deferred" work the tick requests runs after the tick in the same loop (the owner asks
// take_deferred() after each tick), so it never preempts nor is preempted.
#pragma once

#include <cstdint>

#include "hal/interfaces/tick_source.hpp"

namespace fc::hal::linux_host {

class TimerfdTick {
 public:
  TimerfdTick() = default;
  ~TimerfdTick();
  TimerfdTick(const TimerfdTick&) = delete;
  TimerfdTick& operator=(const TimerfdTick&) = delete;
  TimerfdTick(TimerfdTick&&) = delete;  // owns a file descriptor: one owner, never moved
  TimerfdTick& operator=(TimerfdTick&&) = delete;

  /// Arms the timer: first expiration one period from now. False on failure.
  bool start(std::uint32_t period_us);
  void stop();

  /// Blocks until the timer expires; returns the expirations since the last wait (>= 1),
  /// 0 on error. The tick index advances by that count.
  std::uint64_t wait();

  // --- fc::hal::TickSource
  std::uint64_t tick_count() const { return ticks_; }
  std::uint32_t period_us() const { return period_us_; }
  void request_deferred() { deferred_ = true; }
  bool deferred_busy() const { return deferred_; }
  /// The owner's loop: true once per request (clears it).
  bool take_deferred() {
    const bool d = deferred_;
    deferred_ = false;
    return d;
  }

  std::uint64_t missed() const { return missed_; }       ///< expirations beyond 1 per wait
  std::uint64_t syscalls() const { return syscalls_; }

 private:
  int fd_ = -1;
  std::uint32_t period_us_ = 0;
  std::uint64_t ticks_ = 0;
  std::uint64_t missed_ = 0;
  std::uint64_t syscalls_ = 0;
  bool deferred_ = false;
};

static_assert(fc::hal::TickSource<TimerfdTick>);

}  // namespace fc::hal::linux_host
