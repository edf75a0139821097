// Runs a path shape from rest: a time warp tau(t) whose rate climbs smoothly from 0 to 1
// over the ramp time, and the chain rule that turns the shape's tau-derivatives into the
// velocity and acceleration the position loop tracks (docs/derivation.md §20.1).
//
//   u = t / T_r,  tau_dot = 3u^2 - 2u^3,  tau_ddot = 6u(1 - u) / T_r,
//   tau = T_r (u^3 - u^4 / 2) for 0 <= t < T_r,  tau = t - T_r / 2 after, tau = 0 before 0.
//   v = p'(tau) tau_dot,  a = p''(tau) tau_dot^2 + p'(tau) tau_ddot.
//
// tau_dot(0) = tau_ddot(0) = 0: the reference starts at rest with zero acceleration.
// At t = T_r, tau_dot = 1 and tau_ddot = 0 on both sides, so velocity and acceleration are
// continuous; the jerk steps there by -6 p'(tau) / T_r^2.
#pragma once

#include "firmware/guidance/position_reference.hpp"

namespace fc {

/// A shape's offset from its own tau = 0 point and its derivatives with respect to tau.
template <typename T>
struct PathPoint {
  Vec3<T> offset_m = Vec3<T>::Zero();
  Vec3<T> d_dtau_m_s = Vec3<T>::Zero();
  Vec3<T> d2_dtau2_m_s2 = Vec3<T>::Zero();
  T yaw_offset_rad = T(0);
};

template <typename T>
struct WarpedTime {
  T tau_s = T(0);
  T rate = T(0);            ///< d tau / dt (dimensionless).
  T rate_dot_1_s = T(0);    ///< d^2 tau / dt^2.
};

/// ramp_time_s > 0 (checked by the caller's configure()). Non-positive t gives the start (tau = 0 at rest).
template <typename T>
WarpedTime<T> start_ramp_warp(T t_s, T ramp_time_s) {
  WarpedTime<T> w;
  if (!(t_s > T(0))) return w;
  if (t_s >= ramp_time_s) {
    w.tau_s = t_s - T(0.5) * ramp_time_s;
    w.rate = T(1);
    return w;
  }
  const T u = t_s / ramp_time_s;
  const T u2 = u * u;
  w.tau_s = ramp_time_s * u2 * u * (T(1) - T(0.5) * u);
  w.rate = u2 * (T(3) - T(2) * u);
  w.rate_dot_1_s = T(6) * u * (T(1) - u) / ramp_time_s;
  return w;
}

template <typename T>
PositionReference<T> compose_warped(const Vec3<T>& start_position_m, T start_yaw_rad, const PathPoint<T>& point,
                                    const WarpedTime<T>& warp) {
  PositionReference<T> ref;
  ref.position_m = start_position_m + point.offset_m;
  ref.velocity_m_s = point.d_dtau_m_s * warp.rate;
  ref.accel_m_s2 = point.d2_dtau2_m_s2 * (warp.rate * warp.rate) + point.d_dtau_m_s * warp.rate_dot_1_s;
  ref.yaw_rad = start_yaw_rad + point.yaw_offset_rad;
  return ref;
}

}  // namespace fc
