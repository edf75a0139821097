// Shared checks of the reference tests: per-precision tolerances and central finite
// differences of a reference's position and velocity.
#pragma once

#include <gtest/gtest.h>

#include <type_traits>

#include "firmware/guidance/reference_trajectory.hpp"

namespace fc::reference_test {

template <typename T>
struct Precision;

// The step keeps rounding (eps |p| / h) and truncation (h^2 |p'''| / 6) below the tolerance;
// across a jerk step (ramp end, waypoint joins) the central difference of v is off by up to
// h |jerk step| / 4: the short test segment's jerk of 60 L / D^3 = 6.4 m/s^3 gives 1.6e-6
// (double) and 1.6e-3 (float), inside the tolerance.
template <>
struct Precision<double> {
  static constexpr double kStep_s = 1e-6;
  static constexpr double kDerivativeTolerance = 2e-5;
  static constexpr double kExact = 1e-12;
};
template <>
struct Precision<float> {
  static constexpr float kStep_s = 1.0f / 1024.0f;
  static constexpr float kDerivativeTolerance = 5e-3f;
  static constexpr float kExact = 2e-6f;
};

/// Velocity against the central difference of position and acceleration against that of
/// velocity, at t_s. The denominator is the difference of the rounded sample times.
template <typename T>
void expect_derivatives_match_differences(const ReferenceTrajectory<T>& reference, T t_s) {
  const T h = Precision<T>::kStep_s;
  const T before_s = t_s - h;
  const T after_s = t_s + h;
  const T span_s = after_s - before_s;
  const PositionReference<T> before = reference.sample(before_s);
  const PositionReference<T> here = reference.sample(t_s);
  const PositionReference<T> after = reference.sample(after_s);
  const Vec3<T> velocity_fd = (after.position_m - before.position_m) / span_s;
  const Vec3<T> accel_fd = (after.velocity_m_s - before.velocity_m_s) / span_s;
  EXPECT_LE((velocity_fd - here.velocity_m_s).norm(), Precision<T>::kDerivativeTolerance)
      << "t = " << t_s << " v = " << here.velocity_m_s.transpose() << " fd " << velocity_fd.transpose();
  EXPECT_LE((accel_fd - here.accel_m_s2).norm(), Precision<T>::kDerivativeTolerance)
      << "t = " << t_s << " a = " << here.accel_m_s2.transpose() << " fd " << accel_fd.transpose();
}

template <typename T>
void expect_at_rest_at(const PositionReference<T>& ref, const std::type_identity_t<Vec3<T>>& position_m,
                       std::type_identity_t<T> yaw_rad) {
  EXPECT_LE((ref.position_m - position_m).norm(), Precision<T>::kExact * (T(1) + position_m.norm()));
  EXPECT_EQ(ref.velocity_m_s.norm(), T(0));
  EXPECT_EQ(ref.accel_m_s2.norm(), T(0));
  EXPECT_NEAR(ref.yaw_rad, yaw_rad, Precision<T>::kExact);
}

template <typename T>
typename ReferenceTrajectory<T>::Params params_from(ReferenceKind kind) {
  typename ReferenceTrajectory<T>::Params params;
  params.kind = kind;
  params.start_position_m = Vec3<T>(T(1.5), T(-2), T(-3));
  params.start_yaw_rad = T(0.7);
  return params;
}

template <typename T>
ReferenceTrajectory<T> configured(const typename ReferenceTrajectory<T>::Params& params) {
  ReferenceTrajectory<T> reference;
  EXPECT_EQ(reference.configure(params), ReferenceTrajectory<T>::ConfigureResult::kOk);
  return reference;
}

}  // namespace fc::reference_test
