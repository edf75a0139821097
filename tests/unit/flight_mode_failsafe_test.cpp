// Failsafes: entries, exits and the open-loop descent's bounds; never a re-arm after one.
#include <gtest/gtest.h>

#include <limits>

#include "tests/unit/flight_mode_test_support.hpp"

namespace fc::app {
namespace {

using mode_test::auto_count;
using mode_test::command;
using mode_test::Harness;
using mode_test::start;

template <typename T>
class FlightModeFailsafe : public ::testing::Test {};
using Scalars = ::testing::Types<float, double>;
TYPED_TEST_SUITE(FlightModeFailsafe, Scalars);

TYPED_TEST(FlightModeFailsafe, StaleStateInEveryFlyingModeStartsTheDescentJustAfterTheTimeout) {
  using T = TypeParam;
  for (const FlightMode mode : mode_test::kFlyingModes) {
    Harness<T> h;
    h.reach(mode);
    h.state_alive = false;
    h.run_for(0.050);  // the newest sample is now exactly 50 ms old: still fresh
    EXPECT_EQ(h.machine.mode(), mode) << flight_mode_name(mode);
    const FlightModeOutput<T> out = h.tick();
    EXPECT_EQ(out.mode, FlightMode::kFailsafeDescent) << flight_mode_name(mode);
    EXPECT_EQ(out.drive, RotorDrive::kOpenLoop);
    EXPECT_EQ(auto_count(h, AutoTransition::kStateLost), 1U);
  }
}

TYPED_TEST(FlightModeFailsafe, ImplausibleStateInFlightIsStateLoss) {
  using T = TypeParam;
  Harness<T> h;
  h.reach(FlightMode::kHover);
  h.follow = false;
  h.state.body_rate_rad_s[2] = std::numeric_limits<T>::quiet_NaN();
  EXPECT_EQ(h.tick().mode, FlightMode::kFailsafeDescent);
}

TYPED_TEST(FlightModeFailsafe, StateLossOnTheGroundDisarms) {
  using T = TypeParam;
  Harness<T> h;
  h.arm();
  h.state_alive = false;
  ASSERT_TRUE(h.run_until_mode(FlightMode::kDisarmed, 0.06));
  EXPECT_EQ(auto_count(h, AutoTransition::kStateLost), 1U);
}

TYPED_TEST(FlightModeFailsafe, TheDescentIsLevelBoundedAndEndsWithTheRotorsStopped) {
  using T = TypeParam;
  Harness<T> h;
  h.reach(FlightMode::kFailsafeDescent);
  const FlightModeConfig<T>& c = h.machine.config();
  const double weight_N = double(c.weight_N());
  const double k_lift = double(c.vehicle.lift_coeff_N_s2);
  const double g = double(c.vehicle.gravity_m_s2);
  const double m = double(c.vehicle.mass_kg);
  const double drag_1_s = double(c.vehicle.drag_coeff_kg_s) / m;
  double previous_lift_N = weight_N * double(c.descent_lift_start_over_weight) * (1.0 + 1e-6);
  double speed_no_drag_m_s = 0.0;
  double speed_drag_m_s = 0.0;
  double elapsed_s = 0.0;  // the entry tick ran at elapsed 0
  const double dt_s = 1e-3;
  FlightModeOutput<T> out = h.last;
  while (out.mode == FlightMode::kFailsafeDescent) {
    // Level: the same speed on every rotor (zero torque demand).
    for (const T w : out.rotor_command.rotor_speed_rad_s) EXPECT_EQ(w, out.rotor_command.rotor_speed_rad_s[0]);
    const double w = double(out.rotor_command.rotor_speed_rad_s[0]);
    const double lift_N = 4.0 * k_lift * w * w;
    // Inside [f1, f0] m g, never rising.
    EXPECT_LE(lift_N, weight_N * double(c.descent_lift_start_over_weight) * (1.0 + 1e-5)) << elapsed_s;
    EXPECT_GE(lift_N, weight_N * double(c.descent_lift_end_over_weight) * (1.0 - 1e-5)) << elapsed_s;
    EXPECT_LE(lift_N, previous_lift_N * (1.0 + 1e-5)) << elapsed_s;
    previous_lift_N = lift_N;
    // A point mass under this lift, with and without the vertical drag.
    speed_no_drag_m_s += (g - lift_N / m) * dt_s;
    speed_drag_m_s += (g - lift_N / m - drag_1_s * speed_drag_m_s) * dt_s;
    out = h.tick();
    elapsed_s += dt_s;
  }
  // The rotors stop at the stated time, and the machine is disarmed.
  EXPECT_NEAR(elapsed_s, double(c.descent_stop_after_s), 1.5e-3);
  EXPECT_EQ(out.mode, FlightMode::kDisarmed);
  EXPECT_EQ(out.drive, RotorDrive::kStopped);
  EXPECT_EQ(auto_count(h, AutoTransition::kDescentComplete), 1U);
  // The documented bound: 3.68 m/s for the defaults; the drag-free integral meets it to the
  // integration step, drag keeps the speed below it.
  const double bound_m_s = double(descent_speed_bound_m_s(c, c.descent_stop_after_s));
  EXPECT_NEAR(bound_m_s, 9.81 * (0.075 + 0.3), 1e-5);
  EXPECT_NEAR(speed_no_drag_m_s, bound_m_s, 2e-3 * bound_m_s);
  EXPECT_LT(speed_drag_m_s, bound_m_s);
  EXPECT_GT(speed_drag_m_s, 0.0);  // it does descend
  // No re-arm: stale or fresh, the machine stays disarmed.
  h.state_alive = true;
  h.run_for(20.0);
  EXPECT_EQ(h.machine.mode(), FlightMode::kDisarmed);
  EXPECT_EQ(h.machine.counters().arms, 1U);
}

TYPED_TEST(FlightModeFailsafe, DescentProfileFunctionsAtTheirEdges) {
  using T = TypeParam;
  const FlightModeConfig<T> c;
  EXPECT_EQ(descent_lift_over_weight(c, T(0)), c.descent_lift_start_over_weight);
  EXPECT_EQ(descent_lift_over_weight(c, std::numeric_limits<T>::quiet_NaN()), c.descent_lift_start_over_weight);
  EXPECT_EQ(descent_lift_over_weight(c, T(-1)), c.descent_lift_start_over_weight);
  EXPECT_NEAR(descent_lift_over_weight(c, T(0.5) * c.descent_ramp_s),
              T(0.5) * (c.descent_lift_start_over_weight + c.descent_lift_end_over_weight), T(1e-6));
  EXPECT_EQ(descent_lift_over_weight(c, c.descent_ramp_s), c.descent_lift_end_over_weight);
  EXPECT_EQ(descent_lift_over_weight(c, c.descent_stop_after_s), T(0));
  for (const T w : descent_rotor_command(c, c.descent_stop_after_s + T(1)).rotor_speed_rad_s) EXPECT_EQ(w, T(0));
  EXPECT_EQ(descent_speed_bound_m_s(c, T(0)), T(0));
  // Continuous at the end of the ramp.
  const T eps = T(1e-3);
  EXPECT_NEAR(descent_speed_bound_m_s(c, c.descent_ramp_s - eps), descent_speed_bound_m_s(c, c.descent_ramp_s + eps),
              T(2) * eps * c.vehicle.gravity_m_s2);
}

TYPED_TEST(FlightModeFailsafe, FreshStateDuringTheDescentLandsWithAFreshControllerAfterTheRecoveryTime) {
  using T = TypeParam;
  Harness<T> h;
  h.reach(FlightMode::kFailsafeDescent);
  h.run_for(0.5);
  h.state.position_m[2] = T(-0.8);  // where the vehicle has sunk to
  h.state_alive = true;
  h.run_for(0.2);
  h.state_alive = false;  // one gap restarts the recovery run
  h.run_for(0.06);
  h.state_alive = true;
  const double recovery_s = double(h.machine.config().state_recovery_s);
  h.follow = false;
  h.run_for(recovery_s - 0.002);
  EXPECT_EQ(h.machine.mode(), FlightMode::kFailsafeDescent);
  bool started = false;
  ASSERT_TRUE(h.run_for(0.01, [&](const FlightModeOutput<T>& o) {
    started = o.start_flight;
    return o.mode == FlightMode::kLand;
  }));
  EXPECT_TRUE(started);
  EXPECT_EQ(h.last.drive, RotorDrive::kClosedLoop);
  EXPECT_NEAR(h.last.reference.position_m.z(), T(-0.8), T(1e-4));
  EXPECT_EQ(auto_count(h, AutoTransition::kStateRecovered), 1U);
}

TYPED_TEST(FlightModeFailsafe, LostLinkHoldsThenLandsAndDisarmsOnTouchdown) {
  using T = TypeParam;
  Harness<T> h;
  h.reach(FlightMode::kHover);
  const Vec3<T> hover = h.machine.hover_point_m();
  h.link_alive = false;
  const double link_timeout_s = double(h.machine.config().link_timeout_s);
  h.run_for(link_timeout_s);
  EXPECT_EQ(h.machine.mode(), FlightMode::kHover);  // exactly the timeout old: not yet lost
  EXPECT_EQ(h.tick().mode, FlightMode::kFailsafeHold);
  EXPECT_EQ(h.last.reference.position_m, hover);
  const double hold_s = double(h.machine.config().link_hold_s);
  h.run_for(hold_s - 0.002);
  EXPECT_EQ(h.machine.mode(), FlightMode::kFailsafeHold);
  ASSERT_TRUE(h.run_until_mode(FlightMode::kLand, 0.01));
  EXPECT_EQ(auto_count(h, AutoTransition::kHoldTimeout), 1U);
  ASSERT_TRUE(h.run_until_mode(FlightMode::kDisarmed, 30.0));
  EXPECT_EQ(auto_count(h, AutoTransition::kTouchdown), 1U);
  h.link_alive = true;
  h.run_for(15.0);
  EXPECT_EQ(h.machine.mode(), FlightMode::kDisarmed);
}

TYPED_TEST(FlightModeFailsafe, LinkBackDuringTheHoldReturnsToHover) {
  using T = TypeParam;
  Harness<T> h;
  h.reach(FlightMode::kFailsafeHold);
  h.run_for(2.0);
  h.link_alive = true;
  EXPECT_EQ(h.tick().mode, FlightMode::kHover);
  EXPECT_EQ(auto_count(h, AutoTransition::kLinkRegained), 1U);
}

TYPED_TEST(FlightModeFailsafe, LostLinkInATrajectoryHoldsWhereTheReferenceIs) {
  using T = TypeParam;
  Harness<T> h;
  h.reach(FlightMode::kTrajectory);
  h.run_for(5.0);
  h.link_alive = false;
  ASSERT_TRUE(h.run_until_mode(FlightMode::kFailsafeHold, 2.0));
  // The moving reference first stops smoothly (flight_mode_brake_test.cpp), then holds.
  h.run_for(6.0);
  ASSERT_EQ(h.machine.mode(), FlightMode::kFailsafeHold);
  const Vec3<T> held = h.last.reference.position_m;
  EXPECT_EQ(held, h.machine.hover_point_m());
  EXPECT_EQ(h.last.reference.velocity_m_s.norm(), T(0));
}

TYPED_TEST(FlightModeFailsafe, LostLinkOnTheGroundDisarmsAndDuringALandingIsIgnored) {
  using T = TypeParam;
  Harness<T> ground;
  ground.arm();
  ground.link_alive = false;
  ASSERT_TRUE(ground.run_until_mode(FlightMode::kDisarmed, 1.1));
  EXPECT_EQ(auto_count(ground, AutoTransition::kLinkLost), 1U);

  Harness<T> landing;
  landing.reach(FlightMode::kLand);
  landing.link_alive = false;
  ASSERT_TRUE(landing.run_until_mode(FlightMode::kDisarmed, 30.0));
  EXPECT_EQ(auto_count(landing, AutoTransition::kTouchdown), 1U);
  EXPECT_EQ(auto_count(landing, AutoTransition::kLinkLost), 0U);
}

}  // namespace
}  // namespace fc::app
