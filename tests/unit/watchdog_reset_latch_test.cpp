// The watchdog-reset latch of the STM32F405 image (hal/stm32f405/watchdog_reset_latch.hpp):
// "no watchdog reset since the last acknowledge" across any sequence of resets.
#include <gtest/gtest.h>

#include <cstdint>

#include "hal/stm32f405/watchdog_reset_latch.hpp"

namespace fc::hal::stm32f405 {
namespace {

WatchdogResetLatch garbage() { return WatchdogResetLatch{0xDEADBEEFU, 0x12345678U, 7U}; }

TEST(WatchdogResetLatch, PowerUpGarbageStartsAtNone) {
  WatchdogResetLatch l = garbage();
  EXPECT_EQ(note_boot(l, false), 0U);
  EXPECT_TRUE(latch_valid(l));
  // The magic alone, with a wrong complement, is still garbage.
  WatchdogResetLatch half{kWatchdogLatchMagic, kWatchdogLatchMagic, 5U};
  EXPECT_EQ(note_boot(half, false), 0U);
}

TEST(WatchdogResetLatch, AWatchdogResetOnTheFirstBootAfterPowerUpCounts) {
  WatchdogResetLatch l = garbage();
  EXPECT_EQ(note_boot(l, true), 1U);
}

TEST(WatchdogResetLatch, LaterCleanResetsDoNotClearIt) {
  WatchdogResetLatch l = garbage();
  (void)note_boot(l, false);
  EXPECT_EQ(note_boot(l, true), 1U);   // the watchdog bit
  EXPECT_EQ(note_boot(l, false), 1U);  // then NRST: still outstanding
  EXPECT_EQ(note_boot(l, false), 1U);  // then a software reset
  EXPECT_EQ(note_boot(l, true), 2U);   // another watchdog reset adds
}

TEST(WatchdogResetLatch, AnAcknowledgeClearsItUntilTheNextWatchdogReset) {
  WatchdogResetLatch l = garbage();
  (void)note_boot(l, true);
  acknowledge_latch(l);
  EXPECT_TRUE(latch_valid(l));
  EXPECT_EQ(note_boot(l, false), 0U);
  EXPECT_EQ(note_boot(l, true), 1U);
}

TEST(WatchdogResetLatch, TheCountSaturatesInsteadOfWrappingToNone) {
  WatchdogResetLatch l{kWatchdogLatchMagic, ~kWatchdogLatchMagic, ~std::uint32_t{0} - 1U};
  EXPECT_EQ(note_boot(l, true), ~std::uint32_t{0});
  EXPECT_EQ(note_boot(l, true), ~std::uint32_t{0});
}

}  // namespace
}  // namespace fc::hal::stm32f405
