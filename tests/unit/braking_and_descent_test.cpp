// The smooth stop (braking_offset.hpp) and the open-loop failsafe descent
// (failsafe_descent.hpp) in float and double, against their closed forms
// (docs/flight-modes.md §3 and §6): the stop ends at D = v0 T / 2 + a0 T^2 / 12 at rest, its
// duration is whichever of the three terms is largest, its peak deceleration from a constant
// speed is 0.6 a_max; the descent's lift follows its ramp, is f0 before the start (and for a
// non-finite time) and 0 from T_stop on, its rotor speed is clamped to the ceiling, and its
// speed bound is continuous at the ramp's end.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "firmware/app/braking_offset.hpp"
#include "firmware/app/failsafe_descent.hpp"

namespace fc::app {
namespace {

template <typename T>
class BrakingAndDescent : public ::testing::Test {};
using Scalars = ::testing::Types<float, double>;
TYPED_TEST_SUITE(BrakingAndDescent, Scalars);

template <typename T>
double tol() {
  return sizeof(T) == sizeof(float) ? 1e-4 : 1e-9;
}

TYPED_TEST(BrakingAndDescent, FromASpeedTheStopLastsBySpeedEndsAtHalfVTAtRestWithItsPeakAt06AMax) {
  using T = TypeParam;
  const Vec3<T> v0(T(1), T(-0.5), T(0));
  const double speed = std::sqrt(1.25);
  const BrakingOffset<T> b = BrakingOffset<T>::from(v0, Vec3<T>::Zero(), T(0.5), T(1));
  const double duration = 2.5 * speed / 0.5;
  EXPECT_NEAR(b.duration_s(), duration, tol<T>());
  EXPECT_NEAR(b.final_offset_m().x(), 1.0 * duration / 2, tol<T>());
  EXPECT_NEAR(b.final_offset_m().y(), -0.5 * duration / 2, tol<T>());
  // At the start: where it began, with the old velocity.
  const PositionReference<T> start = b.at(T(0));
  EXPECT_EQ(start.position_m.norm(), T(0));
  EXPECT_NEAR(start.velocity_m_s.x(), 1.0, tol<T>());
  // Just before the end the quintic itself is there, at rest; at and after the end it holds.
  const PositionReference<T> near_end = b.at(static_cast<T>(duration * (1 - 1e-6)));
  EXPECT_NEAR(near_end.position_m.x(), duration / 2, 1e3 * tol<T>());
  EXPECT_NEAR(near_end.velocity_m_s.norm(), 0.0, 1e2 * tol<T>());
  for (const T t : {b.duration_s(), static_cast<T>(duration + 5)}) {
    const PositionReference<T> held = b.at(t);
    EXPECT_TRUE(held.position_m == b.final_offset_m());
    EXPECT_EQ(held.velocity_m_s.norm(), T(0));
    EXPECT_EQ(held.accel_m_s2.norm(), T(0));
  }
  // Peak deceleration 1.5 |v0| / T = 0.6 a_max (at u = 1/2).
  double peak = 0.0;
  for (int i = 0; i <= 1000; ++i) {
    peak = std::fmax(peak, static_cast<double>(b.at(static_cast<T>(duration * i / 1000.0)).accel_m_s2.norm()));
  }
  EXPECT_NEAR(peak, 0.6 * 0.5, 1e-3);
  // A negative time is the start.
  EXPECT_NEAR(b.at(T(-1)).velocity_m_s.x(), 1.0, tol<T>());
}

TYPED_TEST(BrakingAndDescent, FromAnAccelerationTheStopLastsByAccelAndEndsAtA0T2Over12) {
  using T = TypeParam;
  const Vec3<T> a0(T(0), T(0), T(3));
  const BrakingOffset<T> b = BrakingOffset<T>::from(Vec3<T>::Zero(), a0, T(0.5), T(1));
  EXPECT_NEAR(b.duration_s(), 6.0, tol<T>());  // |a0| / a_max x 1 s
  EXPECT_NEAR(b.final_offset_m().z(), 3.0 * 36.0 / 12.0, 10 * tol<T>());
  EXPECT_NEAR(b.at(T(0)).accel_m_s2.z(), 3.0, tol<T>());
  const PositionReference<T> end = b.at(T(6));
  EXPECT_NEAR(end.position_m.z(), 9.0, 10 * tol<T>());
  EXPECT_EQ(end.velocity_m_s.norm(), T(0));
  // Slow and gentle: the minimum duration.
  const BrakingOffset<T> slow = BrakingOffset<T>::from(Vec3<T>(T(0.01), T(0), T(0)), Vec3<T>::Zero(), T(0.5), T(2));
  EXPECT_EQ(slow.duration_s(), T(2));
  EXPECT_NEAR(slow.final_offset_m().x(), 0.01, tol<T>());
}

TYPED_TEST(BrakingAndDescent, DescentLiftFollowsItsProfile) {
  using T = TypeParam;
  const FlightModeConfig<T> c;  // f0 0.95, f1 0.9, T_r 1 s, T_stop 4 s
  EXPECT_EQ(descent_lift_over_weight(c, T(-1)), T(0.95));
  EXPECT_EQ(descent_lift_over_weight(c, std::numeric_limits<T>::quiet_NaN()), T(0.95));
  EXPECT_NEAR(descent_lift_over_weight(c, T(0.5)), 0.925, tol<T>());
  EXPECT_NEAR(descent_lift_over_weight(c, T(2)), 0.9, tol<T>());
  EXPECT_EQ(descent_lift_over_weight(c, T(4)), T(0));
  EXPECT_EQ(descent_lift_over_weight(c, std::numeric_limits<T>::infinity()), T(0));
}

TYPED_TEST(BrakingAndDescent, DescentRotorSpeedCarriesAQuarterOfTheLiftAndIsClampedToTheCeiling) {
  using T = TypeParam;
  FlightModeConfig<T> c;
  const double w0 = std::sqrt(0.95 * 0.8 * 9.81 / 4 / 2.98e-5);
  RotorCommand<T> cmd = descent_rotor_command(c, T(0));
  for (const T w : cmd.rotor_speed_rad_s) EXPECT_NEAR(w, w0, 1e3 * tol<T>());
  cmd = descent_rotor_command(c, T(5));
  for (const T w : cmd.rotor_speed_rad_s) EXPECT_EQ(w, T(0));
  c.vehicle.rotor_speed_max_rad_s = T(200);  // under the 250 rad/s the lift asks for
  cmd = descent_rotor_command(c, T(0));
  for (const T w : cmd.rotor_speed_rad_s) EXPECT_EQ(w, T(200));
}

TYPED_TEST(BrakingAndDescent, DescentSpeedBoundIsItsIntegralAndContinuousAtTheRampEnd) {
  using T = TypeParam;
  const FlightModeConfig<T> c;
  const double g = 9.81, f0 = 0.95, f1 = 0.9, tr = 1.0;
  // Inside the ramp: g ((1 - f0) t + (f0 - f1) t^2 / (2 T_r)).
  EXPECT_NEAR(descent_speed_bound_m_s(c, T(0.5)), g * ((1 - f0) * 0.5 + (f0 - f1) * 0.25 / (2 * tr)), tol<T>());
  const double at_ramp_end = g * (1 - 0.5 * (f0 + f1)) * tr;
  EXPECT_NEAR(descent_speed_bound_m_s(c, T(1) - std::numeric_limits<T>::epsilon()), at_ramp_end, 10 * tol<T>());
  EXPECT_NEAR(descent_speed_bound_m_s(c, T(1)), at_ramp_end, tol<T>());
  // After T_stop the bound stops growing (clamped time), and a shortfall makes it larger.
  EXPECT_EQ(descent_speed_bound_m_s(c, T(10)), descent_speed_bound_m_s(c, T(4)));
  EXPECT_GT(descent_speed_bound_m_s(c, T(2), T(0.05)), descent_speed_bound_m_s(c, T(2)));
  EXPECT_EQ(descent_speed_bound_m_s(c, T(-1)), T(0));
}

}  // namespace
}  // namespace fc::app
