// Why the part last reset, from the sticky RCC_CSR flags (RM0090 7.3.21), which are then
// cleared so the next boot sees only its own cause; and the watchdog resets not yet
// acknowledged, which outlive that clearing (watchdog_reset_latch.hpp).
#pragma once

#include <cstdint>

namespace fc::hal::stm32f405 {

struct ResetCause {
  bool power_on = false;   ///< POR/PDR (BOR is also set then)
  bool brown_out = false;
  bool pin = false;        ///< NRST (set with every other cause too)
  bool software = false;   ///< SYSRESETREQ: a recorded fault, or a debugger
  bool independent_watchdog = false;
  bool window_watchdog = false;
  bool low_power = false;
  /// Watchdog resets (IWDG or WWDG) since the last acknowledge, this boot's included: a
  /// later pin or software reset does not clear them, an acknowledge or a power cycle does.
  std::uint32_t watchdog_resets_unacknowledged = 0;
};

/// Reads and clears the flags, and counts a watchdog reset into the latch. Thread mode, once,
/// at boot.
ResetCause take_reset_cause();

/// The operator read the watchdog reset: the latch's count back to 0 (the flight image calls
/// it on an accepted acknowledge-faults command, from the 1 kHz interrupt; nothing else
/// writes the latch after boot).
void acknowledge_watchdog_resets();

/// A system reset through AIRCR.SYSRESETREQ (PM0214 4.4.4), .noinit RAM kept: the next boot
/// sees SFTRSTF. Thread mode.
[[noreturn]] void system_reset();

}  // namespace fc::hal::stm32f405
