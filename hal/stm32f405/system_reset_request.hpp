// The system reset request (PM0214 4.4.4, AIRCR.SYSRESETREQ) that both resets share:
// system_reset() (reset_cause.cpp) and the fault recorder (fault.cpp).
#pragma once

#include <cstdint>

#include "hal/stm32f405/registers/mmio.hpp"
#include "hal/stm32f405/registers/nvic.hpp"

namespace fc::hal::stm32f405 {

/// Every earlier store reaches SRAM first (PM0214 4.4.4 recommends the DSB), then the request,
/// PRIGROUP kept; waits for the reset. Forced inline: the fault recorder runs on its own
/// 256-byte stack in a fault handler, and this adds no call and no stack to it.
[[noreturn, gnu::always_inline]] inline void request_system_reset() {
  asm volatile("dsb" ::: "memory");
  reg32(scb::kAircr) = scb::kAircrVectKey | (reg32(scb::kAircr) & scb::kAircrPrigroupMask) | scb::kAircrSysResetReq;
  asm volatile("dsb" ::: "memory");
  for (;;) {
  }
}

}  // namespace fc::hal::stm32f405
