// The flight image's platform-free pieces, on the host: the arming state machine and the
// lock-free hand-offs between its interrupts.
#include <gtest/gtest.h>

#include "firmware/app/latest_value.hpp"
#include "firmware/app/stm32f405/arming.hpp"
#include "firmware/app/stm32f405/triple_buffer.hpp"
#include "firmware/app/spsc_ring.hpp"

namespace fc::app {
namespace {

using Arming = ArmingStateMachine;

ArmingInput fresh(std::uint64_t now_us, bool level = true, bool still = true) {
  return {now_us, true, now_us, level, still};
}

TEST(ArmingStateMachine, ArmsAfterHalfASecondOfValidState) {
  Arming m;
  std::uint64_t t = 0;
  for (; t < Arming::kArmAfterUs; t += 1000) EXPECT_EQ(m.update(fresh(t)), ArmingState::kDisarmed) << t;
  EXPECT_EQ(m.update(fresh(t)), ArmingState::kArmed);
  EXPECT_EQ(m.counters().arms, 1U);
}

TEST(ArmingStateMachine, FailsafeWhenStateIsOlderThanTheTimeout) {
  Arming m;
  std::uint64_t t = 0;
  for (; t <= Arming::kArmAfterUs; t += 1000) m.update(fresh(t));
  ASSERT_EQ(m.state(), ArmingState::kArmed);
  const std::uint64_t last_state_us = t - 1000;
  // The last sample ages; failsafe exactly when it is older than 50 ms.
  for (; t - last_state_us <= Arming::kStateTimeoutUs; t += 1000) {
    EXPECT_EQ(m.update({t, true, last_state_us, true}), ArmingState::kArmed) << t;
  }
  EXPECT_EQ(m.update({t, true, last_state_us, true}), ArmingState::kFailsafe);
  EXPECT_EQ(m.counters().failsafes, 1U);
}

TEST(ArmingStateMachine, RearmsOnlyAfterOneSecondOfValidLevelState) {
  Arming m;
  std::uint64_t t = 0;
  for (; t <= Arming::kArmAfterUs; t += 1000) m.update(fresh(t));
  m.update({t += 1000, false, 0, false});
  ASSERT_EQ(m.state(), ArmingState::kFailsafe);
  // Valid but tilted: stays in failsafe however long.
  for (int n = 0; n < 2000; ++n) EXPECT_EQ(m.update(fresh(t += 1000, false)), ArmingState::kFailsafe);
  const std::uint64_t level_from = t + 1000;
  while (t + 1000 < level_from + Arming::kRearmAfterUs) EXPECT_EQ(m.update(fresh(t += 1000)), ArmingState::kFailsafe);
  EXPECT_EQ(m.update(fresh(t += 1000)), ArmingState::kArmed);
  EXPECT_EQ(m.counters().rearms, 1U);
}

TEST(ArmingStateMachine, ALevelVehicleThatIsNotStillIsNotRearmed) {
  // Rotors stopped, no torque: a falling vehicle stays level while its speed grows.
  Arming m;
  std::uint64_t t = 0;
  while (m.state() != ArmingState::kArmed) m.update(fresh(t += 1000));
  EXPECT_EQ(m.update(ArmingInput{t += 100'000, false, 0, false, false}), ArmingState::kFailsafe);
  for (int i = 0; i < 3000; ++i) EXPECT_EQ(m.update(fresh(t += 1000, true, false)), ArmingState::kFailsafe);
  EXPECT_EQ(m.counters().rearms, 0U);
  // At rest again (on the ground): re-armed after the same second as the level rule's.
  const std::uint64_t still_from = t + 1000;
  while (t + 1000 < still_from + Arming::kRearmAfterUs) EXPECT_EQ(m.update(fresh(t += 1000)), ArmingState::kFailsafe);
  EXPECT_EQ(m.update(fresh(t += 1000)), ArmingState::kArmed);
}

TEST(ArmingStateMachine, StillMeansTheSpeedWithinTheLimitAndFinite) {
  EXPECT_TRUE(Arming::is_still(0.05f, -0.05f, 0.05f));  // 0.087 m/s
  EXPECT_FALSE(Arming::is_still(0.08f, 0.08f, 0.0f));   // 0.113 m/s: each axis within, the speed not
  EXPECT_FALSE(Arming::is_still(0.0f, 0.0f, 0.5f));     // falling
  EXPECT_FALSE(Arming::is_still(-0.2f, 0.0f, 0.0f));
  EXPECT_FALSE(Arming::is_still(0.0f, __builtin_nanf(""), 0.0f));
}

TEST(ArmingStateMachine, NonFiniteAttitudeIsNotLevel) {
  EXPECT_FALSE(Arming::is_level(__builtin_nanf(""), 0.0f));
  EXPECT_TRUE(Arming::is_level(0.1f, -0.1f));
  EXPECT_FALSE(Arming::is_level(0.2f, 0.0f));
}

TEST(Handoff, LatestValueGivesTheNewestPublishedValue) {
  LatestValue<int> v;
  EXPECT_EQ(v.sequence(), 0U);
  v.publish(1);
  v.publish(2);
  EXPECT_EQ(v.read(), 2);
  EXPECT_EQ(v.sequence(), 2U);
}

TEST(Handoff, TripleBufferReportsOnlyFreshValues) {
  TripleBuffer<int> b;
  int out = -1;
  EXPECT_FALSE(b.read_fresh(out));
  EXPECT_EQ(out, -1);
  b.publish(5);
  b.publish(6);
  EXPECT_TRUE(b.read_fresh(out));
  EXPECT_EQ(out, 6);
  EXPECT_FALSE(b.read_fresh(out));
}

TEST(Handoff, TripleBufferInPlaceNeverHandsTheWriterTheReadersSlot) {
  TripleBuffer<int> b;
  EXPECT_EQ(b.read_fresh(), nullptr);
  b.back() = 5;
  b.publish_back();
  const int* r = b.read_fresh();
  ASSERT_NE(r, nullptr);
  EXPECT_EQ(*r, 5);
  // Two writes while the reader holds its slot: neither touches it.
  for (int v : {7, 8}) {
    EXPECT_NE(&b.back(), r);
    b.back() = v;
    b.publish_back();
  }
  EXPECT_EQ(*r, 5);
  const int* newest = b.read_fresh();
  ASSERT_NE(newest, nullptr);
  EXPECT_EQ(*newest, 8);
  EXPECT_EQ(b.read_fresh(), nullptr);
}

TEST(Handoff, SpscRingIsFifoAndCountsOverflowAcrossIndexWrap) {
  fc::SpscRing<int, 4> ring;
  int out = 0;
  for (int round = 0; round < 1000; ++round) {  // wraps the indices' low bits many times
    EXPECT_TRUE(ring.push(round));
    EXPECT_TRUE(ring.pop(out));
    EXPECT_EQ(out, round);
  }
  for (int i = 0; i < 4; ++i) EXPECT_TRUE(ring.push(i));
  EXPECT_FALSE(ring.push(99));
  EXPECT_EQ(ring.dropped(), 1U);
  for (int i = 0; i < 4; ++i) {
    ASSERT_TRUE(ring.pop(out));
    EXPECT_EQ(out, i);
  }
  EXPECT_FALSE(ring.pop(out));
}

TEST(Handoff, SpscRingPushInPlaceFillsTheSlotOrRefusesWithoutCallingFill) {
  fc::SpscRing<int, 4> ring;
  int calls = 0;
  int out = 0;
  for (int i = 0; i < 4; ++i) {
    EXPECT_TRUE(ring.push_with([&](int& slot) {
      ++calls;
      slot = 10 + i;
    }));
  }
  EXPECT_FALSE(ring.push_with([&](int& slot) {
    ++calls;
    slot = 99;
  }));
  EXPECT_EQ(calls, 4);  // a full ring does not hand out a slot the consumer may be reading
  EXPECT_EQ(ring.dropped(), 1U);
  for (int i = 0; i < 4; ++i) {
    ASSERT_TRUE(ring.pop(out));
    EXPECT_EQ(out, 10 + i);
  }
  EXPECT_FALSE(ring.pop(out));
}

}  // namespace
}  // namespace fc::app
