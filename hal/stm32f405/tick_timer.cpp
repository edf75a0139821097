#include "hal/stm32f405/tick_timer.hpp"

#include "hal/interfaces/monotonic_clock.hpp"
#include "hal/interfaces/tick_source.hpp"
#include "hal/stm32f405/interrupt_mask.hpp"
#include "hal/stm32f405/interrupt_priorities.hpp"
#include "hal/stm32f405/nvic.hpp"
#include "hal/stm32f405/registers/dbgmcu.hpp"
#include "hal/stm32f405/registers/mmio.hpp"
#include "hal/stm32f405/registers/rcc.hpp"
#include "hal/stm32f405/registers/tim2.hpp"

namespace fc::hal::stm32f405 {

static_assert(fc::hal::TickSource<TickTimer>);
static_assert(fc::hal::MonotonicClock<TickTimer>);

namespace {
TickTimer g_tick_timer;
}  // namespace

TickTimer& tick_timer() { return g_tick_timer; }

TickTimerResult TickTimer::start(std::uint32_t timer_clock_hz) {
  if (timer_clock_hz < kCounterHz || timer_clock_hz % kCounterHz != 0U) return TickTimerResult::kBadTimerClock;

  set_bits(rcc::kApb1enr, rcc::kApb1enrTim2);
  read_back(rcc::kApb1enr);  // ES0182 "delay after an RCC peripheral clock enabling"
  // A core halted by the debugger stops the tick too (no burst of catch-up loops).
  set_bits(dbgmcu::kApb1Freeze, dbgmcu::kApb1FreezeTim2);

  reg32(tim2::kCr1) = 0;
  reg32(tim2::kPsc) = prescaler_for(timer_clock_hz);
  reg32(tim2::kArr) = kAutoReload;
  reg32(tim2::kCnt) = 0;
  // URS: the UG below loads PSC without raising an update interrupt; ARPE: ARR buffered.
  reg32(tim2::kCr1) = tim2::kCr1UpdateRequestSource | tim2::kCr1AutoReloadPreload;
  reg32(tim2::kEgr) = tim2::kEgrUpdate;
  reg32(tim2::kSr) = 0;
  reg32(tim2::kDier) = tim2::kDierUpdateInterrupt;

  nvic_set_priority(nvic::kIrqTim2, kPriorityAttitudeTick);
  nvic_set_priority(nvic::kIrqExti0, kPriorityPositionLoop);
  nvic_enable(nvic::kIrqTim2);
  nvic_enable(nvic::kIrqExti0);
  set_bits(tim2::kCr1, tim2::kCr1CounterEnable);
  return TickTimerResult::kOk;
}

std::uint64_t TickTimer::tick_count() const {
  const InterruptMask mask;  // 64 bits are two loads; the update interrupt writes both
  return tick_count_;
}

void TickTimer::request_deferred() { nvic_set_pending(nvic::kIrqExti0); }

bool TickTimer::deferred_busy() const { return nvic_pending(nvic::kIrqExti0) || nvic_active(nvic::kIrqExti0); }

std::uint64_t TickTimer::now_us() const {
  // Masked so that the count, CNT and the update flag are one consistent picture from
  // any priority, including the CAN interrupt that preempts the tick interrupt. A set
  // UIF means CNT wrapped and the interrupt has not counted it yet: count it here and
  // re-read CNT, which is then certainly past the wrap.
  const InterruptMask mask;
  std::uint64_t ticks = tick_count_;
  std::uint32_t counts = reg32(tim2::kCnt);
  if ((reg32(tim2::kSr) & tim2::kSrUpdate) != 0U) {
    counts = reg32(tim2::kCnt);
    ++ticks;
  }
  // CNT never exceeds ARR on the part; the clamp keeps now_us() below the next tick's
  // start whatever CNT reads. (QEMU 7.2's TIM2 model does not wrap CNT at ARR: measured,
  // it reads a free-running count there.)
  if (counts > kAutoReload) counts = kAutoReload;
  return ticks * kPeriodUs + counts;
}

void TickTimer::on_update_interrupt() {
  std::uint64_t index = 0;
  {
    // Counting and clearing UIF together keep now_us() exact: it never sees the flag
    // cleared without the count, or the count without the flag cleared.
    const InterruptMask mask;
    if ((reg32(tim2::kSr) & tim2::kSrUpdate) == 0U) {
      ++spurious_interrupts_;
      return;
    }
    index = tick_count_;
    tick_count_ = index + 1U;
    tick_count_low_.store(static_cast<std::uint32_t>(index + 1U), std::memory_order_relaxed);
    reg32(tim2::kSr) = ~tim2::kSrUpdate;  // rc_w0: only UIF is cleared
    read_back(tim2::kSr);  // the clear reaches TIM2 before the mask drops and before return
  }
  fc::hal::on_tick(index);
}

}  // namespace fc::hal::stm32f405

extern "C" void TIM2_IRQHandler() { fc::hal::stm32f405::tick_timer().on_update_interrupt(); }
extern "C" void EXTI0_IRQHandler() { fc::hal::on_deferred_tick(); }
