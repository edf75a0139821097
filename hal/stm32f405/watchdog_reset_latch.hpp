// The count of watchdog resets no person has acknowledged yet, kept across resets.
//
// RCC_CSR's reset flags tell only why the part reset this time, and take_reset_cause()
// clears them so the next boot sees its own cause. A watchdog reset followed by a press of
// NRST would then look like a clean boot. The pre-arm rule is "no watchdog reset since the
// last acknowledge" (firmware/app/flight_mode_machine.hpp HealthInputs), so the count lives
// in .noinit RAM, which start-up does not clear and a system reset does not touch. After a
// power-up the RAM is random; the magic and its complement tell a latch from noise, and
// noise starts the count at 0 (a power cycle is a new start, as for the fault record).
//
// Platform-free (no registers): the rules are tested on the host
// (tests/unit/watchdog_reset_latch_test.cpp); reset_cause.cpp keeps the one instance.
#pragma once

#include <cstdint>

namespace fc::hal::stm32f405 {

struct WatchdogResetLatch {
  std::uint32_t magic;             ///< kWatchdogLatchMagic, or garbage after power-up
  std::uint32_t magic_complement;  ///< ~magic
  std::uint32_t unacknowledged;    ///< watchdog resets since the last acknowledge
};

inline constexpr std::uint32_t kWatchdogLatchMagic = 0x3D06A7C4U;

constexpr bool latch_valid(const WatchdogResetLatch& l) {
  return l.magic == kWatchdogLatchMagic && l.magic_complement == ~kWatchdogLatchMagic;
}

/// At boot: starts a garbage latch at 0, then counts this boot's watchdog reset (saturating,
/// never wrapping back to "none"). Returns the count after this boot.
constexpr std::uint32_t note_boot(WatchdogResetLatch& l, bool watchdog_reset) {
  if (!latch_valid(l)) l = WatchdogResetLatch{kWatchdogLatchMagic, ~kWatchdogLatchMagic, 0U};
  if (watchdog_reset && l.unacknowledged != ~std::uint32_t{0}) ++l.unacknowledged;
  return l.unacknowledged;
}

/// The operator's acknowledge: no watchdog reset outstanding from now on.
constexpr void acknowledge_latch(WatchdogResetLatch& l) {
  l = WatchdogResetLatch{kWatchdogLatchMagic, ~kWatchdogLatchMagic, 0U};
}

}  // namespace fc::hal::stm32f405
