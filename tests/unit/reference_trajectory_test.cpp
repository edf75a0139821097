#include "firmware/guidance/reference_trajectory.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "tests/unit/reference_test_support.hpp"

namespace fc {
namespace {

using reference_test::configured;
using reference_test::expect_at_rest_at;
using reference_test::expect_derivatives_match_differences;
using reference_test::params_from;
using reference_test::Precision;

// One object of fixed size: a bound on what a reference costs in RAM on the flight image.
static_assert(sizeof(ReferenceTrajectory<float>) <= 512);

template <typename T>
class ReferenceTrajectoryTest : public ::testing::Test {};
using Scalars = ::testing::Types<float, double>;
TYPED_TEST_SUITE(ReferenceTrajectoryTest, Scalars);

constexpr ReferenceKind kFromStartKinds[] = {ReferenceKind::kHelix, ReferenceKind::kLemniscate, ReferenceKind::kHover,
                                             ReferenceKind::kWaypoints};

TYPED_TEST(ReferenceTrajectoryTest, EveryKindButThePapersStartsAtTheStartPointAtRest) {
  using T = TypeParam;
  for (const ReferenceKind kind : kFromStartKinds) {
    SCOPED_TRACE(std::string(reference_kind_name(kind)));
    const auto params = params_from<T>(kind);
    const ReferenceTrajectory<T> reference = configured<T>(params);
    expect_at_rest_at(reference.sample(T(0)), params.start_position_m, params.start_yaw_rad);
    expect_at_rest_at(reference.sample(T(-5)), params.start_position_m, params.start_yaw_rad);
    // From rest with zero acceleration: both grow no faster than the jerk allows (a ~ t, v ~ t^2).
    const T t_s = T(0.01);
    const PositionReference<T> early = reference.sample(t_s);
    EXPECT_LE(early.velocity_m_s.norm(), T(2) * t_s * t_s);
    EXPECT_LE(early.accel_m_s2.norm(), T(2) * t_s);
  }
}

TYPED_TEST(ReferenceTrajectoryTest, VelocityAndAccelerationAreTheDerivativesAlongTheWholeFlight) {
  using T = TypeParam;
  for (const ReferenceKind kind : kFromStartKinds) {
    SCOPED_TRACE(std::string(reference_kind_name(kind)));
    const ReferenceTrajectory<T> reference = configured<T>(params_from<T>(kind));
    for (int k = 0; k <= 400; ++k) expect_derivatives_match_differences(reference, T(0.0917) * T(k));
    // Across the end of the start ramp (T_r = 4 s), where the jerk steps.
    for (const T t_s : {T(3.999), T(4), T(4.001), T(4) - Precision<T>::kStep_s / T(2)}) {
      expect_derivatives_match_differences(reference, t_s);
    }
  }
  expect_derivatives_match_differences(configured<T>(params_from<T>(ReferenceKind::kPaperHelix)), T(7.3));
}

TYPED_TEST(ReferenceTrajectoryTest, AccelerationIsContinuousAtTheEndOfTheStartRamp) {
  using T = TypeParam;
  for (const ReferenceKind kind : {ReferenceKind::kHelix, ReferenceKind::kLemniscate}) {
    const ReferenceTrajectory<T> reference = configured<T>(params_from<T>(kind));
    const T ramp_s = reference.params().ramp_time_s;
    const T delta_s = T(1e-4);
    const PositionReference<T> before = reference.sample(ramp_s - delta_s);
    const PositionReference<T> after = reference.sample(ramp_s + delta_s);
    // Each changes by at most (its derivative's bound) * 2 delta; a jump would be ~0.1-1.
    EXPECT_LE((after.position_m - before.position_m).norm(), T(2) * delta_s * T(1) + Precision<T>::kExact * T(10));
    EXPECT_LE((after.velocity_m_s - before.velocity_m_s).norm(), T(2) * delta_s * T(1) + Precision<T>::kExact);
    EXPECT_LE((after.accel_m_s2 - before.accel_m_s2).norm(), T(2) * delta_s * T(1) + Precision<T>::kExact);
  }
}

TYPED_TEST(ReferenceTrajectoryTest, PaperHelixIsHelixTrajectorySampleForSample) {
  using T = TypeParam;
  // The start point is ignored: the paper's experiment starts the helix at its own t = 0 point.
  const ReferenceTrajectory<T> reference = configured<T>(params_from<T>(ReferenceKind::kPaperHelix));
  const HelixTrajectory<T> paper;
  for (int k = -20; k <= 3000; ++k) {
    const T t_s = T(0.0137) * T(k);
    const PositionReference<T> got = reference.sample(t_s);
    const PositionReference<T> want = paper.sample(t_s);
    for (int i = 0; i < 3; ++i) {
      ASSERT_EQ(got.position_m[i], want.position_m[i]) << t_s;
      ASSERT_EQ(got.velocity_m_s[i], want.velocity_m_s[i]) << t_s;
      ASSERT_EQ(got.accel_m_s2[i], want.accel_m_s2[i]) << t_s;
    }
    ASSERT_EQ(got.yaw_rad, want.yaw_rad) << t_s;
  }
  EXPECT_EQ(ReferenceTrajectory<T>().kind(), ReferenceKind::kPaperHelix);  // the default
  EXPECT_EQ(ReferenceTrajectory<T>().sample(T(12.5)).position_m, paper.sample(T(12.5)).position_m);
}

TYPED_TEST(ReferenceTrajectoryTest, HelixAfterTheRampIsThePapersHelixShiftedToTheStart) {
  using T = TypeParam;
  const auto params = params_from<T>(ReferenceKind::kHelix);
  const ReferenceTrajectory<T> reference = configured<T>(params);
  const HelixTrajectory<T> paper;
  const PositionReference<T> paper_origin = paper.sample(T(0));
  const T tolerance = T(100) * Precision<T>::kExact;
  for (int k = 0; k <= 200; ++k) {
    const T t_s = params.ramp_time_s + T(0.173) * T(k);
    const T tau_s = t_s - params.ramp_time_s / T(2);  // the ramp's lag: the integral of 1 - tau_dot
    const PositionReference<T> got = reference.sample(t_s);
    const PositionReference<T> want = paper.sample(tau_s);
    EXPECT_LE((got.position_m - (params.start_position_m + want.position_m - paper_origin.position_m)).norm(),
              tolerance);
    EXPECT_LE((got.velocity_m_s - want.velocity_m_s).norm(), tolerance);
    EXPECT_LE((got.accel_m_s2 - want.accel_m_s2).norm(), tolerance);
    EXPECT_NEAR(got.yaw_rad, params.start_yaw_rad + want.yaw_rad - paper_origin.yaw_rad, tolerance);
  }
}

// The peaks the headers state, over the ramp and the steady part: never above, and reached.
template <typename T>
void expect_peaks(const ReferenceTrajectory<T>& reference, double speed_m_s, double accel_m_s2) {
  double max_speed = 0.0;
  double max_accel = 0.0;
  for (int k = 0; k <= 40000; ++k) {
    const PositionReference<T> ref = reference.sample(T(0.001) * T(k));
    max_speed = std::fmax(max_speed, double(ref.velocity_m_s.norm()));
    max_accel = std::fmax(max_accel, double(ref.accel_m_s2.norm()));
  }
  EXPECT_LE(max_speed, speed_m_s * (1.0 + 1e-6));
  EXPECT_GE(max_speed, speed_m_s * (1.0 - 1e-4));
  EXPECT_LE(max_accel, accel_m_s2 * (1.0 + 1e-6));
  EXPECT_GE(max_accel, accel_m_s2 * (1.0 - 1e-4));
}

TYPED_TEST(ReferenceTrajectoryTest, HelixAndLemniscatePeaksAreTheStatedOnes) {
  using T = TypeParam;
  expect_peaks(configured<T>(params_from<T>(ReferenceKind::kHelix)), std::sqrt(0.25 + 0.01), 0.25);
  // Lemniscate: w sqrt(A^2 + 4 h^2) = 0.5 sqrt(2) and 17/8 w^2.
  expect_peaks(configured<T>(params_from<T>(ReferenceKind::kLemniscate)), 0.5 * std::sqrt(2.0), 17.0 / 32.0);
}

TYPED_TEST(ReferenceTrajectoryTest, LemniscateIsAFigureEightInTheStartPlane) {
  using T = TypeParam;
  const auto params = params_from<T>(ReferenceKind::kLemniscate);
  const ReferenceTrajectory<T> reference = configured<T>(params);
  const T w = params.lemniscate.angular_rate_rad_s;
  const T tolerance = T(100) * Precision<T>::kExact;
  for (int k = 0; k <= 300; ++k) {
    const T t_s = params.ramp_time_s + T(0.131) * T(k);
    const T tau_s = t_s - params.ramp_time_s / T(2);
    const PositionReference<T> got = reference.sample(t_s);
    const Vec3<T> offset = got.position_m - params.start_position_m;
    const T s = std::sin(w * tau_s);
    const T c = std::cos(w * tau_s);
    // Gerono: x = A sin, y = B sin cos with B = 2 h; z and yaw held.
    EXPECT_NEAR(offset.x(), params.lemniscate.half_width_x_m * s, tolerance);
    EXPECT_NEAR(offset.y(), T(2) * params.lemniscate.half_width_y_m * s * c, tolerance);
    EXPECT_EQ(offset.z(), T(0));
    EXPECT_EQ(got.velocity_m_s.z(), T(0));
    EXPECT_EQ(got.yaw_rad, params.start_yaw_rad);
  }
}

TYPED_TEST(ReferenceTrajectoryTest, HoverHoldsTheStartForEver) {
  using T = TypeParam;
  const auto params = params_from<T>(ReferenceKind::kHover);
  const ReferenceTrajectory<T> reference = configured<T>(params);
  for (const T t_s : {T(0), T(1), T(1e3), T(1e7)}) {
    expect_at_rest_at(reference.sample(t_s), params.start_position_m, params.start_yaw_rad);
  }
}

TYPED_TEST(ReferenceTrajectoryTest, NonFiniteTimeGivesTheStartAndIsCounted) {
  using T = TypeParam;
  const T nan = std::numeric_limits<T>::quiet_NaN();
  const T inf = std::numeric_limits<T>::infinity();
  for (const ReferenceKind kind : kFromStartKinds) {
    const auto params = params_from<T>(kind);
    const ReferenceTrajectory<T> reference = configured<T>(params);
    expect_at_rest_at(reference.sample(nan), params.start_position_m, params.start_yaw_rad);
    expect_at_rest_at(reference.sample(inf), params.start_position_m, params.start_yaw_rad);
    expect_at_rest_at(reference.sample(-inf), params.start_position_m, params.start_yaw_rad);
    EXPECT_EQ(reference.rejected_time_count(), 3u);
    reference.sample(T(1));
    EXPECT_EQ(reference.rejected_time_count(), 3u);
  }
  const ReferenceTrajectory<T> paper = configured<T>(params_from<T>(ReferenceKind::kPaperHelix));
  EXPECT_EQ(paper.sample(nan).position_m, HelixTrajectory<T>().sample(T(0)).position_m);
  EXPECT_EQ(paper.rejected_time_count(), 1u);
}

TYPED_TEST(ReferenceTrajectoryTest, BadParametersAreRefusedAndTheOldConfigurationKept) {
  using T = TypeParam;
  using Result = typename ReferenceTrajectory<T>::ConfigureResult;
  using Params = typename ReferenceTrajectory<T>::Params;
  const T nan = std::numeric_limits<T>::quiet_NaN();
  const T inf = std::numeric_limits<T>::infinity();
  const Params good = params_from<T>(ReferenceKind::kHover);
  ReferenceTrajectory<T> reference = configured<T>(good);

  const auto refuse = [&](Params bad, Result expected) {
    EXPECT_EQ(reference.configure(bad), expected) << int(expected);
    EXPECT_EQ(reference.kind(), ReferenceKind::kHover);
    EXPECT_EQ(reference.sample(T(3)).position_m, good.start_position_m);
  };
  const auto with = [&](ReferenceKind kind, auto change) {
    Params p = params_from<T>(kind);
    change(p);
    return p;
  };
  refuse(with(ReferenceKind::kHover, [](Params& p) { p.kind = static_cast<ReferenceKind>(9); }), Result::kUnknownKind);
  refuse(with(ReferenceKind::kHover, [&](Params& p) { p.start_position_m.y() = nan; }), Result::kNonFiniteStart);
  refuse(with(ReferenceKind::kWaypoints, [&](Params& p) { p.start_yaw_rad = inf; }), Result::kNonFiniteStart);
  refuse(with(ReferenceKind::kHelix, [](Params& p) { p.ramp_time_s = T(0); }), Result::kBadRampTime);
  refuse(with(ReferenceKind::kLemniscate, [&](Params& p) { p.ramp_time_s = nan; }), Result::kBadRampTime);
  refuse(with(ReferenceKind::kHelix, [](Params& p) { p.helix.radius_m = T(-1); }), Result::kBadHelixShape);
  refuse(with(ReferenceKind::kHelix, [](Params& p) { p.helix.angular_rate_rad_s = T(0); }), Result::kBadHelixShape);
  refuse(with(ReferenceKind::kHelix, [&](Params& p) { p.helix.climb_rate_z_m_s = inf; }), Result::kBadHelixShape);
  refuse(with(ReferenceKind::kHelix, [&](Params& p) { p.helix.yaw_amplitude_rad = nan; }), Result::kBadHelixShape);
  refuse(with(ReferenceKind::kLemniscate, [](Params& p) { p.lemniscate.half_width_y_m = T(-0.1); }),
         Result::kBadLemniscateShape);
  refuse(with(ReferenceKind::kLemniscate, [&](Params& p) { p.lemniscate.angular_rate_rad_s = -inf; }),
         Result::kBadLemniscateShape);
  refuse(with(ReferenceKind::kWaypoints, [](Params& p) { p.waypoints.count = 0; }), Result::kNoWaypoints);
  refuse(with(ReferenceKind::kWaypoints, [](Params& p) { p.waypoints.count = kMaxWaypoints + 1; }),
         Result::kTooManyWaypoints);
  refuse(with(ReferenceKind::kWaypoints, [&](Params& p) { p.waypoints.offsets_m[2].z() = nan; }),
         Result::kWaypointOutOfRange);
  refuse(with(ReferenceKind::kWaypoints, [](Params& p) { p.waypoints.offsets_m[0].x() = T(1001); }),
         Result::kWaypointOutOfRange);
  refuse(with(ReferenceKind::kWaypoints, [](Params& p) { p.waypoint_limits.max_speed_m_s = T(0); }),
         Result::kBadSpeedLimit);
  refuse(with(ReferenceKind::kWaypoints, [&](Params& p) { p.waypoint_limits.max_accel_m_s2 = inf; }),
         Result::kBadAccelLimit);

  // What a kind does not use is not checked: the paper's helix ignores the start point.
  EXPECT_EQ(reference.configure(with(ReferenceKind::kPaperHelix, [&](Params& p) { p.start_position_m.x() = nan; })),
            Result::kOk);
  EXPECT_EQ(reference.configure(with(ReferenceKind::kHover, [](Params& p) { p.ramp_time_s = T(-1); })), Result::kOk);
}

TEST(ReferenceTrajectory, FloatPhaseStaysAccurateAfterAnHour) {
  // The same float sample times (tau = t - 2 s is exact in float here), evaluated in long
  // double: what is left is the reference's own error. periodic_phase.hpp keeps it at a few
  // ulp of the reduced phase (measured 1.5e-7 m); a plain wrap_pi would be off by 1.1e-4 m.
  const auto params = params_from<float>(ReferenceKind::kHelix);
  const ReferenceTrajectory<float> reference = configured<float>(params);
  double worst_m = 0.0;
  for (int k = 0; k < 200; ++k) {
    const float t_s = 3600.0f + 0.0731f * float(k);
    const long double tau = static_cast<long double>(t_s) - 2.0L;
    const long double phase = 0.5L * tau;
    const long double x = params.start_position_m.x() + std::sin(phase);
    const long double y = params.start_position_m.y() + std::cos(phase) - 1.0L;
    const PositionReference<float> got = reference.sample(t_s);
    worst_m = std::fmax(worst_m, double(std::fabs(got.position_m.x() - x)));
    worst_m = std::fmax(worst_m, double(std::fabs(got.position_m.y() - y)));
  }
  EXPECT_LE(worst_m, 1e-6);
}

TEST(PeriodicPhase, ReducesToPlusMinusPiAndKeepsTheExactPhaseForThousandsOfTurns) {
  // A rate that is not a power of two, so the rounding of w tau itself matters (the fma term).
  const float w = 0.37f;
  for (int k = -3000; k <= 3000; ++k) {
    const float tau_s = 41.3f * float(k) + 0.01f;
    const float reduced = periodic_phase_rad(w, tau_s);
    const long double exact = static_cast<long double>(w) * static_cast<long double>(tau_s);
    // The turn count comes from a rounded quotient: near +-pi it may be one off, which
    // overshoots by at most 2 pi ulp(turns), 3e-3 rad at these 7300 turns.
    EXPECT_LE(std::fabs(reduced), 3.1416f + 0.01f) << tau_s;
    // Same angle: sin and cos agree with the unreduced exact phase to a few float ulp.
    const long double reduced_ld = reduced;
    EXPECT_LE(double(std::fabs(std::sin(reduced_ld) - std::sin(exact))), 1e-6) << tau_s;
    EXPECT_LE(double(std::fabs(std::cos(reduced_ld) - std::cos(exact))), 1e-6) << tau_s;
  }
}

TEST(ReferenceTrajectory, DoublePhaseStaysAccurateAfterADay) {
  const auto params = params_from<double>(ReferenceKind::kLemniscate);
  const ReferenceTrajectory<double> reference = configured<double>(params);
  for (int k = 0; k < 50; ++k) {
    const double t_s = 86400.0 + 0.731 * k;
    const long double phase = 0.5L * (static_cast<long double>(t_s) - 2.0L);
    const PositionReference<double> got = reference.sample(t_s);
    EXPECT_NEAR(got.position_m.x(), params.start_position_m.x() + double(std::sin(phase)), 1e-13);
  }
}

}  // namespace
}  // namespace fc
