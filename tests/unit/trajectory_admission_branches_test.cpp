// Trajectory admission in float and double, branch by branch: each bound of
// peak_acceleration_bound() equals its formula in the header (helix up and down, lemniscate,
// waypoints with a repeated waypoint and a vertical segment), and within_authority() refuses a
// non-finite bound in each component and a horizontal bound above the binding term, the tilt
// term or the lift term, whichever is smaller (docs/flight-modes.md §4).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "firmware/app/trajectory_admission.hpp"

namespace fc::app {
namespace {

template <typename T>
class TrajectoryAdmissionBranches : public ::testing::Test {};
using Scalars = ::testing::Types<float, double>;
TYPED_TEST_SUITE(TrajectoryAdmissionBranches, Scalars);

template <typename T>
ReferenceTrajectory<T> configured(const typename ReferenceTrajectory<T>::Params& p) {
  ReferenceTrajectory<T> r;
  EXPECT_EQ(r.configure(p), ReferenceTrajectory<T>::ConfigureResult::kOk);
  return r;
}

template <typename T>
double tol() {
  return sizeof(T) == sizeof(float) ? 1e-5 : 1e-12;
}

TYPED_TEST(TrajectoryAdmissionBranches, HelixBoundIsItsFormulaAndItsVerticalSideFollowsTheClimbSign) {
  using T = TypeParam;
  typename ReferenceTrajectory<T>::Params p;
  p.kind = ReferenceKind::kHelix;
  p.ramp_time_s = T(2);
  p.helix.radius_m = T(1.5);
  p.helix.angular_rate_rad_s = T(0.4);
  p.helix.climb_rate_z_m_s = T(-0.2);  // climbing (z down)
  const double r = 1.5, w = 0.4, rate_dot = 1.5 / 2.0;
  AccelerationBound<T> b = peak_acceleration_bound(configured<T>(p));
  EXPECT_NEAR(b.horizontal_m_s2, r * w * w + rate_dot * r * w, tol<T>());
  EXPECT_NEAR(b.up_m_s2, 0.2 * rate_dot, tol<T>());
  EXPECT_EQ(b.down_m_s2, T(0));
  p.helix.climb_rate_z_m_s = T(0.2);  // descending
  b = peak_acceleration_bound(configured<T>(p));
  EXPECT_EQ(b.up_m_s2, T(0));
  EXPECT_NEAR(b.down_m_s2, 0.2 * rate_dot, tol<T>());
  p.helix.climb_rate_z_m_s = T(0);  // level: neither
  b = peak_acceleration_bound(configured<T>(p));
  EXPECT_EQ(b.up_m_s2, T(0));
  EXPECT_EQ(b.down_m_s2, T(0));
}

TYPED_TEST(TrajectoryAdmissionBranches, LemniscateBoundIsItsFormulaAndHorizontalOnly) {
  using T = TypeParam;
  typename ReferenceTrajectory<T>::Params p;
  p.kind = ReferenceKind::kLemniscate;
  p.ramp_time_s = T(3);
  p.lemniscate.half_width_x_m = T(2);
  p.lemniscate.half_width_y_m = T(0.5);
  p.lemniscate.angular_rate_rad_s = T(0.3);
  const double a = 2, h = 0.5, w = 0.3;
  const AccelerationBound<T> b = peak_acceleration_bound(configured<T>(p));
  EXPECT_NEAR(b.horizontal_m_s2, w * w * std::sqrt(a * a + 16 * h * h) + 0.5 * w * std::sqrt(a * a + 4 * h * h),
              tol<T>());
  EXPECT_EQ(b.up_m_s2, T(0));
  EXPECT_EQ(b.down_m_s2, T(0));
}

TYPED_TEST(TrajectoryAdmissionBranches, WaypointBoundTakesTheWorstSegmentAndSkipsARepeatedWaypoint) {
  using T = TypeParam;
  typename ReferenceTrajectory<T>::Params p;
  p.kind = ReferenceKind::kWaypoints;
  p.waypoints = {};
  ASSERT_TRUE(p.waypoints.add(Vec3<T>(T(1), T(0), T(0))));   // horizontal, 1 m
  ASSERT_TRUE(p.waypoints.add(Vec3<T>(T(1), T(0), T(0))));   // repeated: no motion, D = 0
  ASSERT_TRUE(p.waypoints.add(Vec3<T>(T(1), T(0), T(-2))));  // vertical, 2 m
  ASSERT_TRUE(p.waypoints.add(Vec3<T>(T(1), T(0.5), T(-2))));  // a short horizontal one
  const ReferenceTrajectory<T> ref = configured<T>(p);
  const MinimumJerkPath<T>& path = ref.waypoint_path();
  ASSERT_EQ(path.segment_duration_s(1), T(0));
  const double k = 10.0 / std::sqrt(3.0);
  const auto peak = [&](std::size_t i, double length_m) {
    const double d = path.segment_duration_s(i);
    return k * length_m / (d * d);
  };
  const AccelerationBound<T> b = peak_acceleration_bound(ref);
  EXPECT_NEAR(b.horizontal_m_s2, std::fmax(peak(0, 1.0), peak(3, 0.5)), 10 * tol<T>());
  EXPECT_NEAR(b.up_m_s2, peak(2, 2.0), 10 * tol<T>());
  EXPECT_EQ(b.down_m_s2, b.up_m_s2);  // s'' changes sign within a segment: both signs
}

TYPED_TEST(TrajectoryAdmissionBranches, ANonFiniteBoundInAnyComponentIsNotWithinAuthority) {
  using T = TypeParam;
  const FlightModeConfig<T> c;
  for (int which = 0; which < 3; ++which) {
    for (const T bad : {std::numeric_limits<T>::quiet_NaN(), std::numeric_limits<T>::infinity()}) {
      AccelerationBound<T> b;
      (which == 0 ? b.horizontal_m_s2 : which == 1 ? b.up_m_s2 : b.down_m_s2) = bad;
      EXPECT_FALSE(within_authority(b, c)) << which;
    }
  }
  EXPECT_TRUE(within_authority(AccelerationBound<T>{}, c));
}

TYPED_TEST(TrajectoryAdmissionBranches, VerticalEdgesAreTheLiftLimitsTimesTheShare) {
  using T = TypeParam;
  const FlightModeConfig<T> c;  // lift 0.25 .. 2.5 weight, share 0.5
  const T g = c.vehicle.gravity_m_s2;
  AccelerationBound<T> b;
  b.down_m_s2 = T(0.5) * T(0.75) * g * T(0.999);
  EXPECT_TRUE(within_authority(b, c));
  b.down_m_s2 = T(0.5) * T(0.75) * g * T(1.001);
  EXPECT_FALSE(within_authority(b, c));
  b = {};
  b.up_m_s2 = T(0.5) * T(1.5) * g * T(0.999);
  EXPECT_TRUE(within_authority(b, c));
  b.up_m_s2 = T(0.5) * T(1.5) * g * T(1.001);
  EXPECT_FALSE(within_authority(b, c));
}

TYPED_TEST(TrajectoryAdmissionBranches, AtAWideTiltTheLiftTermBindsTheHorizontalAuthority) {
  using T = TypeParam;
  FlightModeConfig<T> c;
  c.tilt_max_rad = T(1.3);  // tan 1.3 = 3.6: the tilt term 3.6 g exceeds the lift term
  ASSERT_TRUE(c.valid());
  const double g = c.vehicle.gravity_m_s2;
  AccelerationBound<T> b;
  b.up_m_s2 = T(2);
  const double f_z = g + 2.0;
  const double by_lift = std::sqrt(2.5 * g * 2.5 * g - f_z * f_z);
  ASSERT_LT(by_lift, g * std::tan(1.3));
  b.horizontal_m_s2 = static_cast<T>(0.5 * by_lift * 0.999);
  EXPECT_TRUE(within_authority(b, c));
  b.horizontal_m_s2 = static_cast<T>(0.5 * by_lift * 1.001);
  EXPECT_FALSE(within_authority(b, c));
  // The same bound at the default 45 deg: the tilt term (g tan 45 = g) binds instead.
  const FlightModeConfig<T> narrow;
  b.up_m_s2 = T(0);
  b.horizontal_m_s2 = static_cast<T>(0.5 * g * 1.001);
  EXPECT_FALSE(within_authority(b, narrow));
  b.horizontal_m_s2 = static_cast<T>(0.5 * g * 0.999);
  EXPECT_TRUE(within_authority(b, narrow));
}

TYPED_TEST(TrajectoryAdmissionBranches, AdmissionRefusesWhatTheGuidanceRefusesAndKeepsTheReference) {
  using T = TypeParam;
  const FlightModeConfig<T> c;
  ReferenceTrajectory<T> r;
  typename ReferenceTrajectory<T>::Params p;
  p.kind = ReferenceKind::kHover;
  ASSERT_EQ(admit_reference(p, c, r), CommandResult::kAccepted);
  p.kind = ReferenceKind::kHelix;
  p.ramp_time_s = T(0);
  EXPECT_EQ(admit_reference(p, c, r), CommandResult::kReferenceRefused);
  EXPECT_EQ(r.kind(), ReferenceKind::kHover);
  p.ramp_time_s = T(4);
  p.helix.climb_rate_z_m_s = T(-30);  // up 30 * 1.5 / 4 = 11 m/s^2 > 0.75 g
  EXPECT_EQ(admit_reference(p, c, r), CommandResult::kBeyondAuthority);
  EXPECT_EQ(r.kind(), ReferenceKind::kHover);
}

}  // namespace
}  // namespace fc::app
