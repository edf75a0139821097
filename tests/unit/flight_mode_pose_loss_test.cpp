// The pose-loss failsafe's logic (docs/flight-modes.md section 3b): when it starts, what it
// commands, how it ends. The vehicle of the harness does not move by itself here (follow off
// after the start): each test sets the estimate the machine sees.
#include <gtest/gtest.h>

#include <cmath>

#include "tests/unit/flight_mode_test_support.hpp"

namespace fc::app {
namespace {

using mode_test::auto_count;
using mode_test::command;
using mode_test::Harness;

template <typename T>
class FlightModePoseLoss : public ::testing::Test {};
using Scalars = ::testing::Types<float, double>;
TYPED_TEST_SUITE(FlightModePoseLoss, Scalars);

/// Hovering, the vehicle then left where each test puts it and the position dead-reckoned for
/// 2 s, beyond pose_loss_timeout_s: the next tick starts the attitude-held descent.
template <typename T>
void lose_the_pose_in_hover(Harness<T>& h) {
  h.reach(FlightMode::kHover);
  h.follow = false;
  h.position_dead_reckoned_us = 2000000;
}

TYPED_TEST(FlightModePoseLoss, DeadReckonedBeyondTheTimeoutStartsTheAttitudeHeldDescent) {
  using T = TypeParam;
  for (const FlightMode mode : mode_test::kFlyingModes) {
    Harness<T> h;
    h.reach(mode);
    const auto timeout_us = static_cast<std::uint64_t>(std::llround(static_cast<double>(h.machine.config().pose_loss_timeout_s) * 1e6));
    h.position_dead_reckoned_us = timeout_us;  // exactly pose_loss_timeout_s: still flown on
    h.tick();
    EXPECT_EQ(h.machine.mode(), mode) << flight_mode_name(mode);
    h.position_dead_reckoned_us = timeout_us + 1;
    const FlightModeOutput<T> out = h.tick();
    EXPECT_EQ(out.mode, FlightMode::kFailsafeDescent) << flight_mode_name(mode);
    EXPECT_EQ(out.drive, RotorDrive::kAttitudeHeld);
    EXPECT_EQ(auto_count(h, AutoTransition::kPoseLost), 1U);
    EXPECT_EQ(auto_count(h, AutoTransition::kStateLost), 0U);
  }
}

TYPED_TEST(FlightModePoseLoss, NoArmingAndNoIdleOnADeadReckonedPosition) {
  using T = TypeParam;
  Harness<T> h;
  h.run_for(0.1);
  h.position_dead_reckoned_us = 2000000;
  EXPECT_EQ(h.tick(command<T>(CommandKind::kArm)).command_result, CommandResult::kStateStale);
  h.position_dead_reckoned_us = 0;
  h.arm();
  h.position_dead_reckoned_us = 2000000;
  EXPECT_EQ(h.tick().mode, FlightMode::kDisarmed);
  EXPECT_EQ(auto_count(h, AutoTransition::kPoseLost), 1U);
}

TYPED_TEST(FlightModePoseLoss, TheSetpointLevelsNullsTheVelocityAndSinks) {
  using T = TypeParam;
  Harness<T> h;
  lose_the_pose_in_hover(h);
  h.state.velocity_m_s = {T(0), T(0), T(0)};
  h.state.euler_rad = {T(0.1), T(-0.1), T(0)};
  FlightModeOutput<T> out = h.tick();
  ASSERT_EQ(out.drive, RotorDrive::kAttitudeHeld);
  const FlightModeConfig<T>& c = h.machine.config();
  const T weight = c.weight_N();
  // At rest: level, and a lift below the weight (the vertical loop asks k_p v_d down),
  // corrected for the tilt the vehicle still has.
  EXPECT_EQ(out.attitude_setpoint.roll_rad, T(0));
  EXPECT_EQ(out.attitude_setpoint.pitch_rad, T(0));
  const T tilt_cos = std::cos(T(0.1)) * std::cos(T(-0.1));
  const T expected_lift = c.vehicle.mass_kg * (c.vehicle.gravity_m_s2 - c.pose_loss_speed_gain_1_s * c.pose_loss_descent_speed_m_s -
                                               c.pose_loss_speed_integral_gain_1_s2 * c.pose_loss_descent_speed_m_s * T(1e-3)) /
                          tilt_cos;
  EXPECT_NEAR(out.attitude_setpoint.lift_N, expected_lift, T(1e-4) * weight);
  EXPECT_LT(out.attitude_setpoint.lift_N, weight);
  // Moving +x at heading 0: pitch up (the lift then pushes towards -x, z down); moving +y: roll
  // negative. Heading 90 deg turns the same velocity into a roll.
  h.state.euler_rad = {T(0), T(0), T(0)};
  h.state.velocity_m_s = {T(0.5), T(0), T(0)};
  out = h.tick();
  EXPECT_GT(out.attitude_setpoint.pitch_rad, T(0.1));
  EXPECT_NEAR(out.attitude_setpoint.roll_rad, T(0), T(1e-6));
  h.state.velocity_m_s = {T(0), T(0.5), T(0)};
  out = h.tick();
  EXPECT_LT(out.attitude_setpoint.roll_rad, T(-0.1));
  // Bounded: a large velocity asks no more than the configured tilt.
  h.state.velocity_m_s = {T(20), T(-20), T(0)};
  out = h.tick();
  EXPECT_LE(std::abs(out.attitude_setpoint.pitch_rad), c.pose_loss_tilt_max_rad);
  EXPECT_LE(std::abs(out.attitude_setpoint.roll_rad), c.pose_loss_tilt_max_rad);
}

TYPED_TEST(FlightModePoseLoss, TouchdownFromTheVelocityEstimateStopsTheRotors) {
  using T = TypeParam;
  Harness<T> h;
  lose_the_pose_in_hover(h);
  const FlightModeConfig<T>& c = h.machine.config();
  // Still at v = 0 at the start: not a touchdown (the descent was not seen yet).
  h.state.velocity_m_s = {T(0), T(0), T(0)};
  h.run_for(1.0);
  EXPECT_EQ(h.machine.mode(), FlightMode::kFailsafeDescent);
  h.state.velocity_m_s = {T(0), T(0), c.pose_loss_descent_speed_m_s};
  h.run_for(1.0);
  h.state.velocity_m_s = {T(0), T(0), T(0.05)};  // the contact: under touchdown_speed_m_s
  int ticks = 0;
  while (h.machine.mode() == FlightMode::kFailsafeDescent && ticks < 2000) {
    h.tick();
    ++ticks;
  }
  EXPECT_EQ(h.machine.mode(), FlightMode::kDisarmed);
  EXPECT_EQ(h.last.drive, RotorDrive::kStopped);
  EXPECT_EQ(auto_count(h, AutoTransition::kTouchdown), 1U);
  // touchdown_confirm_s of ticks with the speed under the limit, plus the tick that sees it.
  EXPECT_NEAR(ticks, static_cast<int>(std::lround(static_cast<double>(c.touchdown_confirm_s) * 1000.0)) + 1, 1);
}

TYPED_TEST(FlightModePoseLoss, ImuLossDuringItFallsBackToTheOpenLoopDescent) {
  using T = TypeParam;
  Harness<T> h;
  lose_the_pose_in_hover(h);
  h.run_for(2.0);
  ASSERT_EQ(h.last.drive, RotorDrive::kAttitudeHeld);
  h.state_alive = false;  // no estimate any more
  h.run_for(0.051);
  EXPECT_EQ(h.last.mode, FlightMode::kFailsafeDescent);
  EXPECT_EQ(h.last.drive, RotorDrive::kOpenLoop);
  // The open-loop profile from the moment of the fallback: stopped at descent_stop_after_s.
  ASSERT_TRUE(h.run_until_mode(FlightMode::kDisarmed, 4.1));
  EXPECT_EQ(auto_count(h, AutoTransition::kDescentComplete), 1U);
}

TYPED_TEST(FlightModePoseLoss, TheFixBackForTheRecoveryTimeLandsClosedLoop) {
  using T = TypeParam;
  Harness<T> h;
  lose_the_pose_in_hover(h);
  h.run_for(1.0);
  h.position_dead_reckoned_us = 0;
  bool started = false;
  for (int k = 0; k < 600 && h.machine.mode() == FlightMode::kFailsafeDescent; ++k) started = h.tick().start_flight;
  EXPECT_EQ(h.machine.mode(), FlightMode::kLand);
  EXPECT_TRUE(started || h.last.start_flight);
  EXPECT_EQ(auto_count(h, AutoTransition::kStateRecovered), 1U);
}

}  // namespace
}  // namespace fc::app
