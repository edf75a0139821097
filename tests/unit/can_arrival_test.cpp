// The receive interrupt's tick stamp widened back to a time (hal/stm32f405/can_arrival.hpp):
// the start of the arrival's tick period, across the stamp's 32-bit wrap.
#include "hal/stm32f405/can_arrival.hpp"

#include <gtest/gtest.h>

#include <cstdint>

namespace {

using fc::hal::stm32f405::ArrivalClock;
constexpr std::uint32_t kPeriodUs = 1000;

std::uint64_t arrival_period_start_us(std::uint32_t stamp, std::uint64_t ticks_now, std::uint32_t period_us) {
  return ArrivalClock(ticks_now, period_us).period_start_us(stamp);
}

TEST(CanArrival, TheCurrentTicksStart) {
  EXPECT_EQ(arrival_period_start_us(7U, 7U, kPeriodUs), 7'000U);
  EXPECT_EQ(arrival_period_start_us(0U, 0U, kPeriodUs), 0U);
}

TEST(CanArrival, FramesThatWaitedInTheRingKeepTheirTick) {
  // The drain caps at 8 frames per tick; the rest are taken one or more ticks later.
  EXPECT_EQ(arrival_period_start_us(5U, 7U, kPeriodUs), 5'000U);
  EXPECT_EQ(arrival_period_start_us(0U, 1U, kPeriodUs), 0U);
}

TEST(CanArrival, AcrossTheStampsWrap) {
  constexpr std::uint64_t kWrap = std::uint64_t{1} << 32U;  // 49.7 days of flight time
  // Stamped at the last tick before the wrap, taken two ticks after it.
  EXPECT_EQ(arrival_period_start_us(0xFFFF'FFFFU, kWrap + 1U, kPeriodUs), (kWrap - 1U) * kPeriodUs);
  // Stamped after the wrap, in the third 2^32 ticks.
  EXPECT_EQ(arrival_period_start_us(3U, 2U * kWrap + 4U, kPeriodUs), (2U * kWrap + 3U) * kPeriodUs);
}

TEST(CanArrival, NeverLaterThanTheTickOfTheCount) {
  // Whatever the stamp's age (below 2^32 ticks), the time is at or before the current tick's start.
  for (const std::uint64_t now : {std::uint64_t{0}, std::uint64_t{999}, (std::uint64_t{1} << 32U) + 5U}) {
    for (const std::uint32_t age : {0U, 1U, 8U, 1000U}) {
      if (age > now) continue;
      const auto stamp = static_cast<std::uint32_t>(now - age);
      EXPECT_EQ(arrival_period_start_us(stamp, now, kPeriodUs), (now - age) * kPeriodUs);
      EXPECT_LE(arrival_period_start_us(stamp, now, kPeriodUs), now * kPeriodUs);
    }
  }
}

TEST(CanArrival, WaitsTooLongForThirtyTwoBitMicroseconds) {
  // 2^22 ticks (70 min) and more: the exact 64-bit path (a drain that runs each tick never
  // needs it).
  const std::uint64_t now = (std::uint64_t{1} << 33U) + 17U;
  for (const std::uint32_t age : {4'294'967U, 4'294'968U, 1U << 22U, 0xFFFF'FFFFU}) {
    const auto stamp = static_cast<std::uint32_t>(now - age);
    EXPECT_EQ(arrival_period_start_us(stamp, now, kPeriodUs), (now - age) * kPeriodUs) << age;
  }
}

}  // namespace
