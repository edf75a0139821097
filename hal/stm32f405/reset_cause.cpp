#include "hal/stm32f405/reset_cause.hpp"

#include "hal/stm32f405/registers/mmio.hpp"
#include "hal/stm32f405/registers/rcc.hpp"
#include "hal/stm32f405/system_reset_request.hpp"
#include "hal/stm32f405/watchdog_reset_latch.hpp"

namespace fc::hal::stm32f405 {
namespace {
__attribute__((section(".noinit"))) WatchdogResetLatch g_watchdog_latch;
}  // namespace

ResetCause take_reset_cause() {
  const std::uint32_t csr = reg32(rcc::kCsr);
  ResetCause c;
  c.power_on = (csr & rcc::kCsrPorRstf) != 0U;
  c.brown_out = (csr & rcc::kCsrBorRstf) != 0U;
  c.pin = (csr & rcc::kCsrPinRstf) != 0U;
  c.software = (csr & rcc::kCsrSftRstf) != 0U;
  c.independent_watchdog = (csr & rcc::kCsrIwdgRstf) != 0U;
  c.window_watchdog = (csr & rcc::kCsrWwdgRstf) != 0U;
  c.low_power = (csr & rcc::kCsrLpwrRstf) != 0U;
  set_bits(rcc::kCsr, rcc::kCsrRmvf);
  c.watchdog_resets_unacknowledged = note_boot(g_watchdog_latch, c.independent_watchdog || c.window_watchdog);
  return c;
}

void acknowledge_watchdog_resets() { acknowledge_latch(g_watchdog_latch); }

void system_reset() { request_system_reset(); }  // the latches' stores reach SRAM first

}  // namespace fc::hal::stm32f405
