// TIM2 as the 1 kHz tick (the attitude loop's interrupt), the microsecond time base, and
// the trigger of the deferred 200 Hz work (the position loop's interrupt).
//
// TIM2 counts at 1 MHz (prescaler from the APB1 timer clock: 84 MHz / 84) from 0 to 999
// and raises its update interrupt at each wrap: exactly 1 kHz from the crystal, and
// CNT is the microsecond within the current tick. One timer therefore serves as both
// TickSource and MonotonicClock, and the two can never drift apart.
//
// The deferred work runs in the EXTI0 interrupt, pended in software through NVIC_ISPR.
// EXTI0 because no EXTI line is configured in this image, so nothing else can raise it,
// and it is an ordinary NVIC interrupt with the same priority scheme as TIM2. PendSV
// would do as well; it is left free because it is the conventional context-switch
// exception, should an RTOS ever be brought in.
#pragma once

#include <atomic>
#include <cstdint>

namespace fc::hal::stm32f405 {

enum class TickTimerResult : std::uint8_t {
  kOk,
  kBadTimerClock,  ///< the timer clock is not a whole number of MHz: no exact 1 us count
};

class TickTimer {
 public:
  static constexpr std::uint32_t kRateHz = 1000;
  static constexpr std::uint32_t kCounterHz = 1'000'000;  ///< one count per microsecond
  static constexpr std::uint32_t kPeriodUs = kCounterHz / kRateHz;
  static constexpr std::uint32_t kAutoReload = kPeriodUs - 1;  ///< ARR = 999

  static constexpr std::uint32_t prescaler_for(std::uint32_t timer_clock_hz) { return timer_clock_hz / kCounterHz - 1U; }

  /// Configures TIM2, sets both interrupt priorities (interrupt_priorities.hpp), enables
  /// them and starts counting; the first on_tick() comes one period later. Thread mode.
  TickTimerResult start(std::uint32_t timer_clock_hz);

  // TickSource (hal/interfaces/tick_source.hpp).
  std::uint64_t tick_count() const;
  std::uint32_t period_us() const { return kPeriodUs; }
  void request_deferred();
  bool deferred_busy() const;

  // MonotonicClock (hal/interfaces/monotonic_clock.hpp): ticks * 1000 + CNT.
  std::uint64_t now_us() const;

  /// The low 32 bits of tick_count(): one load from any context, no mask. The CAN receive
  /// interrupt stamps each frame with it (about 40 instructions less per frame than
  /// now_us()); can_arrival.hpp turns the stamp back into a time.
  std::uint32_t tick_count_low() const { return tick_count_low_.load(std::memory_order_relaxed); }

  /// Update interrupts that found no update flag (should stay 0).
  std::uint32_t spurious_interrupts() const { return spurious_interrupts_; }

  // Called by TIM2_IRQHandler only.
  void on_update_interrupt();

 private:
  std::uint64_t tick_count_ = 0;  // written only under InterruptMask, read under it
  std::atomic<std::uint32_t> tick_count_low_{0};  // tick_count_'s low word, written with it
  std::uint32_t spurious_interrupts_ = 0;
};

static_assert(TickTimer::prescaler_for(84'000'000) == 83, "84 MHz APB1 timer clock: PSC = 83");

/// The one TIM2.
TickTimer& tick_timer();

}  // namespace fc::hal::stm32f405
