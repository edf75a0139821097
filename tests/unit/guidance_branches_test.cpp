// The guidance's refusals and edge cases in every scalar the core is instantiated for
// (float, double and fc::Q32, which the fixed-point core flies): the minimum-jerk path's
// build refusals leave the path unchanged and its segments end at their waypoint at rest;
// the reference's configure refusals keep the previous configuration; a non-finite time is
// counted and gives the start at rest; the start ramp's warp has its analytic values.
// Equations: docs/derivation.md §20.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <type_traits>

#include "firmware/guidance/reference_trajectory.hpp"
#include "tests/unit/scalar_test_support.hpp"

namespace fc {
namespace {

using scalar_test::as_double;
using scalar_test::not_finite;
using scalar_test::tolerance;

template <typename T>
class GuidanceBranches : public ::testing::Test {};
using Scalars = ::testing::Types<float, double, Q32>;
TYPED_TEST_SUITE(GuidanceBranches, Scalars);

template <typename T>
WaypointList<T> one_waypoint(const Vec3<T>& offset_m) {
  WaypointList<T> w;
  EXPECT_TRUE(w.add(offset_m));
  return w;
}

TYPED_TEST(GuidanceBranches, MinimumJerkBuildRefusalsLeaveThePathUnchanged) {
  using T = TypeParam;
  using Path = MinimumJerkPath<T>;
  using R = typename Path::BuildResult;
  Path path;
  const MinimumJerkLimits<T> limits{};
  ASSERT_EQ(path.build(one_waypoint<T>(Vec3<T>(T(1), T(0), T(0))), limits), R::kOk);
  const T duration_before = path.total_duration_s();

  EXPECT_EQ(path.build(WaypointList<T>{}, limits), R::kNoWaypoints);
  WaypointList<T> too_many = one_waypoint<T>(Vec3<T>(T(1), T(0), T(0)));
  too_many.count = kMaxWaypoints + 1;
  EXPECT_EQ(path.build(too_many, limits), R::kTooManyWaypoints);
  for (int k = 0; k < 3; ++k) {
    for (const T bad : {not_finite<T>(), T(1001), T(-1001)}) {
      Vec3<T> offset(T(1), T(2), T(3));
      offset[k] = bad;
      EXPECT_EQ(path.build(one_waypoint<T>(offset), limits), R::kWaypointOutOfRange) << k;
    }
  }
  const WaypointList<T> good = one_waypoint<T>(Vec3<T>(T(2), T(0), T(0)));
  for (const T bad : {not_finite<T>(), T(0), T(-1)}) {
    MinimumJerkLimits<T> l = limits;
    l.max_speed_m_s = bad;
    EXPECT_EQ(path.build(good, l), R::kBadSpeedLimit);
    l = limits;
    l.max_accel_m_s2 = bad;
    EXPECT_EQ(path.build(good, l), R::kBadAccelLimit);
  }
  EXPECT_EQ(path.total_duration_s(), duration_before);
  EXPECT_EQ(path.segment_count(), 1U);
  EXPECT_EQ(path.waypoints().offsets_m[0].x(), T(1));
}

TYPED_TEST(GuidanceBranches, SegmentDurationMeetsTheBindingLimitAndEndsAtItsWaypointAtRest) {
  using T = TypeParam;
  MinimumJerkPath<T> path;
  // 4 m at 0.5 m/s and 0.5 m/s^2: by speed 15/8 * 4 / 0.5 = 15 s, by accel sqrt(10/sqrt3 * 8)
  // = 6.80 s: speed binds. Then 0.5 m at 2 m/s and 0.1 m/s^2: by speed 0.469 s, by accel
  // sqrt(10/sqrt3 * 5) = 5.37 s: acceleration binds. Then the same point again (no motion).
  WaypointList<T> w;
  ASSERT_TRUE(w.add(Vec3<T>(T(4), T(0), T(0))));
  ASSERT_TRUE(w.add(Vec3<T>(T(4), T(0), T(-0.5))));
  ASSERT_TRUE(w.add(Vec3<T>(T(4), T(0), T(-0.5))));
  MinimumJerkLimits<T> slow_speed{T(0.5), T(0.5)};
  ASSERT_EQ(path.build(one_waypoint<T>(w.offsets_m[0]), slow_speed), MinimumJerkPath<T>::BuildResult::kOk);
  EXPECT_NEAR(as_double(path.segment_duration_s(0)), 15.0, 1e3 * tolerance<T>());
  MinimumJerkLimits<T> slow_accel{T(2), T(0.1)};
  ASSERT_EQ(path.build(w, slow_accel), MinimumJerkPath<T>::BuildResult::kOk);
  const double by_accel = std::sqrt(10.0 / std::sqrt(3.0) * 4.0 / 0.1);  // first segment, 4 m
  EXPECT_NEAR(as_double(path.segment_duration_s(0)), by_accel, 1e3 * tolerance<T>());
  EXPECT_NEAR(as_double(path.segment_duration_s(1)), std::sqrt(10.0 / std::sqrt(3.0) * 0.5 / 0.1), 1e3 * tolerance<T>());
  EXPECT_EQ(path.segment_duration_s(2), T(0));
  // At each segment's end: its waypoint, at rest with zero acceleration.
  for (std::size_t i = 0; i < 2; ++i) {
    const T t_end = path.segment_end_s(i);
    const PathPoint<T> at_end = path.point(t_end - T(1e-4));
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(as_double(at_end.offset_m[k]), as_double(w.offsets_m[i][k]), 1e-4) << i;
      EXPECT_NEAR(as_double(at_end.d_dtau_m_s[k]), 0.0, 1e-4) << i;
    }
  }
  // After the last segment: the last waypoint held; before the start: the start at rest.
  const PathPoint<T> held = path.point(path.total_duration_s() + T(10));
  EXPECT_EQ(held.offset_m.z(), T(-0.5));
  EXPECT_EQ(held.d_dtau_m_s.norm(), T(0));
  const PathPoint<T> before = path.point(T(-1));
  EXPECT_EQ(before.offset_m.norm(), T(0));
  EXPECT_EQ(path.point(not_finite<T>()).offset_m.x(), std::is_floating_point_v<T> ? T(0) : T(4));
}

TYPED_TEST(GuidanceBranches, AnUnbuiltPathHasNoDurationAndStaysAtTheStart) {
  using T = TypeParam;
  const MinimumJerkPath<T> path;
  EXPECT_EQ(path.total_duration_s(), T(0));
  EXPECT_EQ(path.point(T(3)).offset_m.norm(), T(0));
}

TYPED_TEST(GuidanceBranches, StartRampWarpHasItsAnalyticValues) {
  using T = TypeParam;
  const T ramp = T(4);
  const WarpedTime<T> before = start_ramp_warp(T(-1), ramp);
  EXPECT_EQ(before.tau_s, T(0));
  EXPECT_EQ(before.rate, T(0));
  // u = 1/2: tau = T_r (1/8 - 1/32) = 0.375, rate = 3/4 - 1/4 = 0.5, rate_dot = 6/4 / 4 = 0.375.
  const WarpedTime<T> mid = start_ramp_warp(T(2), ramp);
  EXPECT_NEAR(as_double(mid.tau_s), 0.375, tolerance<T>());
  EXPECT_NEAR(as_double(mid.rate), 0.5, tolerance<T>());
  EXPECT_NEAR(as_double(mid.rate_dot_1_s), 0.375, tolerance<T>());
  const WarpedTime<T> after = start_ramp_warp(T(10), ramp);
  EXPECT_EQ(after.tau_s, T(8));
  EXPECT_EQ(after.rate, T(1));
  EXPECT_EQ(after.rate_dot_1_s, T(0));
}

TYPED_TEST(GuidanceBranches, ReferenceRefusalsKeepThePreviousConfiguration) {
  using T = TypeParam;
  using Ref = ReferenceTrajectory<T>;
  using R = typename Ref::ConfigureResult;
  Ref ref;
  typename Ref::Params hover;
  hover.kind = ReferenceKind::kHover;
  hover.start_position_m = Vec3<T>(T(1), T(2), T(-3));
  ASSERT_EQ(ref.configure(hover), R::kOk);

  auto refused = [&](typename Ref::Params p, R expected, const char* what) {
    EXPECT_EQ(ref.configure(p), expected) << what;
    EXPECT_EQ(ref.kind(), ReferenceKind::kHover) << what;
    EXPECT_EQ(ref.sample(T(5)).position_m.y(), T(2)) << what;
  };
  typename Ref::Params p;
  p.kind = static_cast<ReferenceKind>(200);
  refused(p, R::kUnknownKind, "unknown kind");
  p = {};
  p.kind = ReferenceKind::kHelix;
  p.start_position_m.y() = not_finite<T>();
  refused(p, R::kNonFiniteStart, "start position");
  p.start_position_m.y() = T(0);
  p.start_yaw_rad = not_finite<T>();
  refused(p, R::kNonFiniteStart, "start yaw");
  for (const ReferenceKind kind : {ReferenceKind::kHelix, ReferenceKind::kLemniscate}) {
    for (const T bad : {not_finite<T>(), T(0), T(-1)}) {
      p = {};
      p.kind = kind;
      p.ramp_time_s = bad;
      refused(p, R::kBadRampTime, "ramp time");
    }
  }
  // Each term of HelixShape::valid().
  auto bad_helix = [&](auto spoil, const char* what) {
    p = {};
    p.kind = ReferenceKind::kHelix;
    spoil(p.helix);
    EXPECT_FALSE(p.helix.valid()) << what;
    refused(p, R::kBadHelixShape, what);
  };
  bad_helix([](HelixShape<T>& h) { h.radius_m = not_finite<T>(); }, "radius not finite");
  bad_helix([](HelixShape<T>& h) { h.radius_m = T(-1); }, "radius < 0");
  bad_helix([](HelixShape<T>& h) { h.angular_rate_rad_s = not_finite<T>(); }, "rate not finite");
  bad_helix([](HelixShape<T>& h) { h.angular_rate_rad_s = T(0); }, "rate 0");
  bad_helix([](HelixShape<T>& h) { h.climb_rate_z_m_s = not_finite<T>(); }, "climb not finite");
  bad_helix([](HelixShape<T>& h) { h.yaw_amplitude_rad = not_finite<T>(); }, "yaw not finite");
  auto bad_eight = [&](auto spoil, const char* what) {
    p = {};
    p.kind = ReferenceKind::kLemniscate;
    spoil(p.lemniscate);
    EXPECT_FALSE(p.lemniscate.valid()) << what;
    refused(p, R::kBadLemniscateShape, what);
  };
  bad_eight([](LemniscateShape<T>& l) { l.half_width_x_m = not_finite<T>(); }, "A not finite");
  bad_eight([](LemniscateShape<T>& l) { l.half_width_x_m = T(-1); }, "A < 0");
  bad_eight([](LemniscateShape<T>& l) { l.half_width_y_m = not_finite<T>(); }, "B not finite");
  bad_eight([](LemniscateShape<T>& l) { l.half_width_y_m = T(-1); }, "B < 0");
  bad_eight([](LemniscateShape<T>& l) { l.angular_rate_rad_s = not_finite<T>(); }, "rate not finite");
  bad_eight([](LemniscateShape<T>& l) { l.angular_rate_rad_s = T(0); }, "rate 0");
  // Each build refusal, translated.
  p = {};
  p.kind = ReferenceKind::kWaypoints;
  p.waypoints.count = 0;
  refused(p, R::kNoWaypoints, "no waypoints");
  p.waypoints = WaypointList<T>::default_square();
  p.waypoints.count = kMaxWaypoints + 1;
  refused(p, R::kTooManyWaypoints, "too many");
  p.waypoints = WaypointList<T>::default_square();
  p.waypoints.offsets_m[0].x() = T(2000);
  refused(p, R::kWaypointOutOfRange, "out of range");
  p.waypoints = WaypointList<T>::default_square();
  p.waypoint_limits.max_speed_m_s = T(0);
  refused(p, R::kBadSpeedLimit, "speed");
  p.waypoint_limits = {};
  p.waypoint_limits.max_accel_m_s2 = T(0);
  refused(p, R::kBadAccelLimit, "accel");
}

TYPED_TEST(GuidanceBranches, ShapesStartAtRestAndANonFiniteTimeIsCountedAsTheStart) {
  using T = TypeParam;
  using Ref = ReferenceTrajectory<T>;
  for (const ReferenceKind kind : {ReferenceKind::kHelix, ReferenceKind::kLemniscate, ReferenceKind::kWaypoints}) {
    Ref ref;
    typename Ref::Params p;
    p.kind = kind;
    p.start_position_m = Vec3<T>(T(1), T(-2), T(-3));
    ASSERT_EQ(ref.configure(p), Ref::ConfigureResult::kOk);
    const PositionReference<T> start = ref.sample(T(0));
    EXPECT_TRUE(start.position_m == p.start_position_m) << reference_kind_name(kind);
    EXPECT_EQ(start.velocity_m_s.norm(), T(0)) << reference_kind_name(kind);
    EXPECT_EQ(start.accel_m_s2.norm(), T(0)) << reference_kind_name(kind);
    // Moving after the start: the ramp (or the first segment) has begun.
    EXPECT_GT(ref.sample(T(2)).velocity_m_s.norm(), T(0)) << reference_kind_name(kind);
    if constexpr (std::is_floating_point_v<T>) {
      const PositionReference<T> bad = ref.sample(std::numeric_limits<T>::infinity());
      EXPECT_TRUE(bad.position_m == p.start_position_m);
      EXPECT_EQ(bad.velocity_m_s.norm(), T(0));
      EXPECT_EQ(ref.rejected_time_count(), 1U);
    } else {
      const PositionReference<T> bad = ref.sample(not_finite<T>());
      EXPECT_TRUE(bad.position_m == p.start_position_m);
      EXPECT_EQ(ref.rejected_time_count(), 1U);
    }
  }
}

TYPED_TEST(GuidanceBranches, HelixAfterTheRampHasTheShapesSpeedAndAcceleration) {
  using T = TypeParam;
  using Ref = ReferenceTrajectory<T>;
  Ref ref;
  typename Ref::Params p;
  p.kind = ReferenceKind::kHelix;
  ASSERT_EQ(ref.configure(p), Ref::ConfigureResult::kOk);
  // Past the 4 s ramp: |v_h| = R w = 0.5, v_z = c_z, |a| = R w^2 = 0.25 (header, derivation §20.2).
  const PositionReference<T> r = ref.sample(T(9));
  EXPECT_NEAR(std::hypot(as_double(r.velocity_m_s.x()), as_double(r.velocity_m_s.y())), 0.5, 1e-4);
  EXPECT_NEAR(as_double(r.velocity_m_s.z()), -0.1, 1e-4);
  EXPECT_NEAR(as_double(r.accel_m_s2.norm()), 0.25, 1e-4);
  // The lemniscate past its ramp: x = A sin(w tau), tau = t - T_r / 2.
  p.kind = ReferenceKind::kLemniscate;
  ASSERT_EQ(ref.configure(p), Ref::ConfigureResult::kOk);
  const PositionReference<T> e = ref.sample(T(9));
  EXPECT_NEAR(as_double(e.position_m.x()), std::sin(0.5 * 7.0), 1e-4);
  EXPECT_NEAR(as_double(e.position_m.y()), 0.5 * std::sin(2.0 * 0.5 * 7.0), 1e-4);
}

TYPED_TEST(GuidanceBranches, PaperHelixBeyondTheExactPhaseKeepsItsRadiusAndSpeed) {
  using T = TypeParam;
  const ReferenceTrajectory<T> ref;  // kPaperHelix by default
  // w t = 0.5 * 1000 = 500 rad > 128: the reduced-phase formulas.
  const PositionReference<T> r = ref.sample(T(1000));
  EXPECT_NEAR(std::hypot(as_double(r.position_m.x()), as_double(r.position_m.y())), 1.0, 1e-4);
  EXPECT_NEAR(std::hypot(as_double(r.velocity_m_s.x()), as_double(r.velocity_m_s.y())), 0.5, 1e-4);
  EXPECT_NEAR(as_double(r.position_m.x()), std::sin(500.0), 1e-3);
  EXPECT_NEAR(as_double(ref.paper_helix_phase_rad(T(1000))), std::remainder(500.0, 2.0 * std::numbers::pi), 1e-3);
  // Below the exact phase: w t itself, unreduced (what every recorded experiment flew).
  EXPECT_EQ(ref.paper_helix_phase_rad(T(10)), T(0.5) * T(10));
}

}  // namespace
}  // namespace fc
