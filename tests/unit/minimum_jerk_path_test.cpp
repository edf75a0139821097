#include "firmware/guidance/minimum_jerk_path.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>

#include "tests/unit/reference_test_support.hpp"

namespace fc {
namespace {

using reference_test::configured;
using reference_test::expect_at_rest_at;
using reference_test::expect_derivatives_match_differences;
using reference_test::params_from;
using reference_test::Precision;

template <typename T>
class MinimumJerkPathTest : public ::testing::Test {};
using Scalars = ::testing::Types<float, double>;
TYPED_TEST_SUITE(MinimumJerkPathTest, Scalars);

// A long segment (speed-limited), a short one (acceleration-limited), a repeated waypoint
// (zero length) and a climb.
template <typename T>
WaypointList<T> mixed_waypoints() {
  WaypointList<T> list;
  list.add(Vec3<T>(T(2), T(0), T(0)));
  list.add(Vec3<T>(T(2), T(0.1), T(0)));
  list.add(Vec3<T>(T(2), T(0.1), T(0)));
  list.add(Vec3<T>(T(0.5), T(1), T(-1.5)));
  return list;
}

template <typename T>
typename ReferenceTrajectory<T>::Params mixed_params() {
  auto params = params_from<T>(ReferenceKind::kWaypoints);
  params.waypoints = mixed_waypoints<T>();
  params.waypoint_limits.max_speed_m_s = T(0.8);
  params.waypoint_limits.max_accel_m_s2 = T(0.6);
  return params;
}

TYPED_TEST(MinimumJerkPathTest, QuinticConstantsAreThePeaksOfItsDerivatives) {
  using T = TypeParam;
  // s' = 30 sigma^2 (1 - sigma)^2 and s'' = 60 sigma (1 - sigma)(1 - 2 sigma) on a fine grid.
  double peak_speed = 0.0;
  double peak_accel = 0.0;
  for (int k = 0; k <= 100000; ++k) {
    const double sigma = k / 100000.0;
    peak_speed = std::fmax(peak_speed, 30.0 * sigma * sigma * (1 - sigma) * (1 - sigma));
    peak_accel = std::fmax(peak_accel, std::fabs(60.0 * sigma * (1 - sigma) * (1 - 2 * sigma)));
  }
  EXPECT_NEAR(double(MinimumJerkPath<T>::kPeakSpeedFactor), peak_speed, 1e-6);
  EXPECT_NEAR(double(MinimumJerkPath<T>::kPeakAccelFactor), peak_accel, 1e-6);
  EXPECT_NEAR(double(MinimumJerkPath<T>::kPeakAccelFactor), 10.0 / std::sqrt(3.0), 1e-6);
}

TYPED_TEST(MinimumJerkPathTest, EachWaypointIsReachedAtItsSegmentEndAtRest) {
  using T = TypeParam;
  for (const auto& params : {params_from<T>(ReferenceKind::kWaypoints), mixed_params<T>()}) {
    const ReferenceTrajectory<T> reference = configured<T>(params);
    const MinimumJerkPath<T>& path = reference.waypoint_path();
    ASSERT_EQ(path.segment_count(), params.waypoints.count);
    for (std::size_t i = 0; i < path.segment_count(); ++i) {
      const Vec3<T> waypoint_m = params.start_position_m + params.waypoints.offsets_m[i];
      expect_at_rest_at(reference.sample(path.segment_end_s(i)), waypoint_m, params.start_yaw_rad);
      // Approaching it: within (peak speed) * (time left), slowing to rest.
      const T before_s = path.segment_end_s(i) - T(1e-3);
      if (path.segment_duration_s(i) > T(0)) {
        const PositionReference<T> close = reference.sample(before_s);
        EXPECT_LE((close.position_m - waypoint_m).norm(), T(1e-3) * params.waypoint_limits.max_speed_m_s);
        EXPECT_LE(close.velocity_m_s.norm(), T(1e-3) * params.waypoint_limits.max_accel_m_s2);
      }
    }
  }
}

TYPED_TEST(MinimumJerkPathTest, LastWaypointIsHeldAfterTheEnd) {
  using T = TypeParam;
  const auto params = mixed_params<T>();
  const ReferenceTrajectory<T> reference = configured<T>(params);
  const Vec3<T> last_m = params.start_position_m + params.waypoints.offsets_m[params.waypoints.count - 1];
  const T end_s = reference.waypoint_path().total_duration_s();
  for (const T t_s : {end_s, end_s + T(0.5), T(1e4), T(1e9)}) {
    expect_at_rest_at(reference.sample(t_s), last_m, params.start_yaw_rad);
  }
}

TYPED_TEST(MinimumJerkPathTest, DurationsAreTheClosedFormAndTheLimitsHoldWithOneReached) {
  using T = TypeParam;
  const auto params = mixed_params<T>();
  const ReferenceTrajectory<T> reference = configured<T>(params);
  const MinimumJerkPath<T>& path = reference.waypoint_path();
  const double v_max = double(params.waypoint_limits.max_speed_m_s);
  const double a_max = double(params.waypoint_limits.max_accel_m_s2);
  Vec3<T> from_m = Vec3<T>::Zero();
  int speed_limited = 0;
  int accel_limited = 0;
  for (std::size_t i = 0; i < path.segment_count(); ++i) {
    const double length_m = double((params.waypoints.offsets_m[i] - from_m).norm());
    from_m = params.waypoints.offsets_m[i];
    const double duration_s =
        std::fmax(1.875 * length_m / v_max, std::sqrt(10.0 / std::sqrt(3.0) * length_m / a_max));
    EXPECT_NEAR(double(path.segment_duration_s(i)), duration_s, 1e-5 * (1.0 + duration_s));
    if (length_m == 0.0) continue;
    const T start_s = path.segment_end_s(i) - path.segment_duration_s(i);
    double max_speed = 0.0;
    double max_accel = 0.0;
    for (int k = 0; k <= 20000; ++k) {
      const PositionReference<T> ref = reference.sample(start_s + path.segment_duration_s(i) * T(k) / T(20000));
      max_speed = std::fmax(max_speed, double(ref.velocity_m_s.norm()));
      max_accel = std::fmax(max_accel, double(ref.accel_m_s2.norm()));
    }
    EXPECT_LE(max_speed, v_max * (1.0 + 1e-5)) << "segment " << i;
    EXPECT_LE(max_accel, a_max * (1.0 + 1e-5)) << "segment " << i;
    // The duration is the shortest that meets both: one limit is reached.
    EXPECT_GE(std::fmax(max_speed / v_max, max_accel / a_max), 1.0 - 1e-4) << "segment " << i;
    if (max_speed / v_max > 1.0 - 1e-4) ++speed_limited;
    if (max_accel / a_max > 1.0 - 1e-4) ++accel_limited;
  }
  // The mixed set exercises both branches of the max.
  EXPECT_GE(speed_limited, 1);
  EXPECT_GE(accel_limited, 1);
}

TYPED_TEST(MinimumJerkPathTest, DerivativesMatchDifferencesIncludingAtTheJoins) {
  using T = TypeParam;
  for (const auto& params : {params_from<T>(ReferenceKind::kWaypoints), mixed_params<T>()}) {
    const ReferenceTrajectory<T> reference = configured<T>(params);
    const MinimumJerkPath<T>& path = reference.waypoint_path();
    const T end_s = path.total_duration_s();
    for (int k = 0; k <= 300; ++k) expect_derivatives_match_differences(reference, (end_s + T(2)) * T(k) / T(300));
    for (std::size_t i = 0; i < path.segment_count(); ++i) {
      const T join_s = path.segment_end_s(i);
      for (const T t_s : {join_s, join_s - Precision<T>::kStep_s / T(3), join_s + Precision<T>::kStep_s / T(3)}) {
        expect_derivatives_match_differences(reference, t_s);
      }
    }
  }
}

TYPED_TEST(MinimumJerkPathTest, ContinuousAcrossEveryJoin) {
  using T = TypeParam;
  const auto params = mixed_params<T>();
  const ReferenceTrajectory<T> reference = configured<T>(params);
  const MinimumJerkPath<T>& path = reference.waypoint_path();
  const T delta_s = T(1e-3);
  for (std::size_t i = 0; i < path.segment_count(); ++i) {
    const PositionReference<T> before = reference.sample(path.segment_end_s(i) - delta_s);
    const PositionReference<T> after = reference.sample(path.segment_end_s(i) + delta_s);
    // Rest-to-rest: near a join |v| ~ jerk t^2 / 2 and |a| ~ jerk t, jerk = 60 L / D^3 <= 60 here.
    EXPECT_LE((after.position_m - before.position_m).norm(), T(1e-6) + T(10) * Precision<T>::kExact);
    EXPECT_LE((after.velocity_m_s - before.velocity_m_s).norm(), T(60) * delta_s * delta_s);
    EXPECT_LE((after.accel_m_s2 - before.accel_m_s2).norm(), T(60) * T(2) * delta_s);
  }
}

TYPED_TEST(MinimumJerkPathTest, CapacityIsEightAndMoreIsRefused) {
  using T = TypeParam;
  WaypointList<T> list;
  for (std::size_t i = 0; i < kMaxWaypoints; ++i) EXPECT_TRUE(list.add(Vec3<T>(T(i), T(0), T(0))));
  EXPECT_FALSE(list.add(Vec3<T>(T(9), T(9), T(9))));
  EXPECT_EQ(list.count, kMaxWaypoints);
  EXPECT_EQ(list.offsets_m[kMaxWaypoints - 1].x(), T(kMaxWaypoints - 1));

  std::array<Vec3<T>, kMaxWaypoints + 1> too_many{};
  EXPECT_FALSE(list.assign(too_many));
  EXPECT_EQ(list.count, kMaxWaypoints);
  EXPECT_EQ(list.offsets_m[3].x(), T(3));
  const std::array<Vec3<T>, 2> two{Vec3<T>(T(1), T(2), T(3)), Vec3<T>(T(4), T(5), T(6))};
  EXPECT_TRUE(list.assign(two));
  EXPECT_EQ(list.count, 2u);

  // A full list flies: eight segments, the eighth waypoint reached.
  auto params = params_from<T>(ReferenceKind::kWaypoints);
  params.waypoints = WaypointList<T>{};
  for (std::size_t i = 0; i < kMaxWaypoints; ++i) params.waypoints.add(Vec3<T>(T(0.5) * T(i + 1), T(i % 2), T(0)));
  const ReferenceTrajectory<T> reference = configured<T>(params);
  EXPECT_EQ(reference.waypoint_path().segment_count(), kMaxWaypoints);
  expect_at_rest_at(reference.sample(T(1e3)), params.start_position_m + params.waypoints.offsets_m[kMaxWaypoints - 1],
                    params.start_yaw_rad);
}

TYPED_TEST(MinimumJerkPathTest, DefaultIsTheClimbingSquare) {
  using T = TypeParam;
  const WaypointList<T> square = WaypointList<T>::default_square();
  ASSERT_EQ(square.count, 4u);
  EXPECT_EQ(square.offsets_m[3], Vec3<T>(T(0), T(0), T(-1)));  // back over the start, 1 m up (z down)
  for (std::size_t i = 0; i < square.count; ++i) {
    const Vec3<T> from = i == 0 ? Vec3<T>(Vec3<T>::Zero()) : square.offsets_m[i - 1];
    const Vec3<T> side = square.offsets_m[i] - from;
    EXPECT_NEAR(side.template head<2>().norm(), T(1), Precision<T>::kExact);
    EXPECT_NEAR(side.z(), T(-0.25), Precision<T>::kExact);
  }
}

}  // namespace
}  // namespace fc
