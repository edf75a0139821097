// The smooth stop of a moving reference (firmware/app/braking_offset.hpp): the quintic meets
// the old reference's velocity and acceleration at its start and is at rest at its end, its
// deceleration stays within the segment acceleration; hold, land and a lost link from a moving
// helix continue the reference without a step in position or velocity.
#include <gtest/gtest.h>

#include <cmath>

#include "firmware/app/braking_offset.hpp"
#include "tests/unit/flight_mode_test_support.hpp"

namespace fc::app {
namespace {

using mode_test::Harness;

TEST(BrakingOffset, StartsWithTheGivenMotionAndEndsAtRestAtTheFinalOffset) {
  const Vec3<double> v0(0.5, -0.2, -0.1), a0(0.25, 0.1, 0.0);
  const auto b = BrakingOffset<double>::from(v0, a0, 0.5, 1.0);
  EXPECT_NEAR(b.duration_s(), 2.5 * v0.norm() / 0.5, 1e-12);
  const PositionReference<double> s = b.at(0.0);
  EXPECT_LT(s.position_m.norm(), 1e-15);
  EXPECT_LT((s.velocity_m_s - v0).norm(), 1e-12);
  EXPECT_LT((s.accel_m_s2 - a0).norm(), 1e-12);
  const PositionReference<double> e = b.at(b.duration_s() * (1.0 - 1e-9));
  EXPECT_LT((e.position_m - b.final_offset_m()).norm(), 1e-9);
  EXPECT_LT(e.velocity_m_s.norm(), 1e-8);
  EXPECT_LT(e.accel_m_s2.norm(), 1e-6);
  const Vec3<double> d = v0 * (b.duration_s() / 2) + a0 * (b.duration_s() * b.duration_s() / 12);
  EXPECT_LT((b.final_offset_m() - d).norm(), 1e-12);
  EXPECT_EQ(b.at(b.duration_s() + 1.0).velocity_m_s.norm(), 0.0);
}

TEST(BrakingOffset, DecelerationWithoutInitialAccelerationIsSixTenthsOfTheLimit) {
  // a0 = 0: v = v0 (1 - 3u^2 + 2u^3), peak 1.5 |v0| / T; with T = 2.5 |v0| / a_max: 0.6 a_max.
  const auto b = BrakingOffset<double>::from(Vec3<double>(1.2, 0.0, 0.0), Vec3<double>::Zero(), 0.5, 1.0);
  double peak = 0.0;
  for (int i = 0; i <= 10000; ++i) peak = std::fmax(peak, b.at(b.duration_s() * i / 10000.0).accel_m_s2.norm());
  EXPECT_NEAR(peak, 0.6 * 0.5, 1e-4);
}

// From a moving helix, each way out continues the reference: no step in position or velocity.
void expect_continuous(CommandKind kind, FlightMode expected) {
  Harness<double> h;
  h.reach(FlightMode::kTrajectory);
  ASSERT_EQ(h.machine.mode(), FlightMode::kTrajectory);
  h.run_for(10.0);  // well past the helix's start ramp: moving at R w
  PositionReference<double> before = h.last.reference;
  ASSERT_GT(before.velocity_m_s.norm(), 0.3);
  FlightModeOutput<double> out;
  if (kind == CommandKind::kNone) {  // the link is lost: the reference of the tick before the failsafe
    h.link_alive = false;
    for (int i = 0; i < 2000 && h.last.mode != expected; ++i) {
      before = h.last.reference;
      h.tick();
    }
    out = h.last;
  } else {
    out = h.tick(mode_test::command<double>(kind));
  }
  ASSERT_EQ(out.mode, expected);
  // One tick of motion at most between the two references (1 ms at < 1 m/s, < 2 m/s^2).
  EXPECT_LT((out.reference.position_m - before.position_m).norm(), 2e-3);
  EXPECT_LT((out.reference.velocity_m_s - before.velocity_m_s).norm(), 3e-3);
  // And it comes to rest within its duration (hold: at the point it announced).
  h.run_for(6.0);
  if (expected != FlightMode::kLand) {
    EXPECT_LT(h.last.reference.velocity_m_s.norm(), 1e-9);
    EXPECT_LT((h.last.reference.position_m - h.machine.hover_point_m()).norm(), 1e-9);
  }
}

TEST(FlightModeBrake, HoldFromAMovingHelixStopsSmoothly) { expect_continuous(CommandKind::kHold, FlightMode::kHover); }
TEST(FlightModeBrake, LandFromAMovingHelixStopsSmoothly) { expect_continuous(CommandKind::kLand, FlightMode::kLand); }
TEST(FlightModeBrake, LinkLossFromAMovingHelixStopsSmoothly) {
  expect_continuous(CommandKind::kNone, FlightMode::kFailsafeHold);
}

TEST(FlightModeBrake, GoToWaitsUntilTheStopIsOver) {
  Harness<double> h;
  h.reach(FlightMode::kTrajectory);
  h.run_for(10.0);
  ASSERT_EQ(h.tick(mode_test::command<double>(CommandKind::kHold)).mode, FlightMode::kHover);
  h.tick();
  const Vec3<double> target = h.machine.hover_point_m() + Vec3<double>(0.5, 0.0, 0.0);
  EXPECT_EQ(h.tick(mode_test::go_to(target)).command_result, CommandResult::kNotSettled);
  h.run_for(6.0);
  EXPECT_EQ(h.tick(mode_test::go_to(target)).command_result, CommandResult::kAccepted);
}

}  // namespace
}  // namespace fc::app
