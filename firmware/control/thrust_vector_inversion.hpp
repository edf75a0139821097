// Thrust-vector inversion: virtual accelerations (a_xu, a_yu, a_zu) of Eq. (5) to the
// attitude reference (phi_E, theta_E) and lift Y_L of Eq. (6), with the limits the paper
// does not have.
//
// From Eq. (5) (z down): the specific force f = (a_xu, a_yu, a_zu - g) = -(Y_L/m) b3 with
// b3 the body z axis, so
//   Y_L      = m |f|                 (ERRATA: printed "(a_zu + g)")
//   phi_E    = asin((a_yu c_psi - a_xu s_psi) / |f|)
//   theta_E  = atan((a_xu c_psi + a_yu s_psi) / (a_zu - g))   (ERRATA: printed form is c_phi s_theta)
// Limits, applied in this order so that altitude has priority over the horizontal:
//   1. vertical: Y_min <= -m f_z <= Y_max (thrust stays upward, never more than the ceiling),
//   2. tilt: |f_h| <= |f_z| tan(tilt_max),
//   3. total thrust: |f| <= Y_max / m (shrinks the horizontal part only).
// `achieved_accel_m_s2` is the limited a_u: what the position observers must be fed.
// Failure mode: a non-finite request is replaced by hover (a_u = 0) and counted.
#pragma once

#include <cstdint>

#include "firmware/math/linear_algebra.hpp"
#include "firmware/math/scalar_math.hpp"

namespace fc {

template <typename T>
struct ThrustVectorCommand {
  T roll_rad;
  T pitch_rad;
  T lift_N;
  Vec3<T> achieved_accel_m_s2;
  bool tilt_limited;
  bool thrust_limited;
};

template <typename T>
class ThrustVectorInversion {
 public:
  struct Params {
    T mass_kg = T(0.8);
    T gravity_m_s2 = T(9.81);
    T tilt_max_rad = T(45) * math::kPi<T> / T(180);
    T lift_min_N = T(0.25) * T(0.8) * T(9.81);
    T lift_max_N = T(2.5) * T(0.8) * T(9.81);
  };

  enum class ConfigureResult { kOk, kBadMass, kBadTilt, kBadLiftRange };

  ConfigureResult configure(const Params& p) {
    if (!(p.mass_kg > T(0)) || !(p.gravity_m_s2 > T(0))) return ConfigureResult::kBadMass;
    if (!(p.tilt_max_rad > T(0)) || !(p.tilt_max_rad < T(1.4))) return ConfigureResult::kBadTilt;
    if (!(p.lift_min_N > T(0)) || !(p.lift_max_N > p.lift_min_N)) return ConfigureResult::kBadLiftRange;
    params_ = p;
    tan_tilt_max_ = math::tan(p.tilt_max_rad);
    return ConfigureResult::kOk;
  }

  ThrustVectorCommand<T> invert(const Vec3<T>& requested_accel_m_s2, T yaw_rad) {
    Vec3<T> a = requested_accel_m_s2;
    if (!math::all_finite(a) || !math::is_finite(yaw_rad)) {
      ++rejected_input_count_;
      a.setZero();
      if (!math::is_finite(yaw_rad)) yaw_rad = T(0);
    }
    const T m = params_.mass_kg;
    ThrustVectorCommand<T> out{};
    const T f_z_requested = a[2] - params_.gravity_m_s2;
    const T f_z = math::clamp(f_z_requested, -params_.lift_max_N / m, -params_.lift_min_N / m);
    out.thrust_limited = f_z != f_z_requested;

    const T f_h_norm = math::sqrt(a[0] * a[0] + a[1] * a[1]);
    const T by_tilt = -f_z * tan_tilt_max_;
    const T by_lift = math::sqrt(math::square(params_.lift_max_N / m) - f_z * f_z);
    const T f_h_max = by_tilt < by_lift ? by_tilt : by_lift;
    T scale = T(1);
    if (f_h_norm > f_h_max) {
      scale = f_h_max / f_h_norm;
      out.tilt_limited = by_tilt <= by_lift;
      out.thrust_limited = out.thrust_limited || by_lift < by_tilt;
    }
    const T f_x = scale * a[0];
    const T f_y = scale * a[1];
    const T f_norm = math::sqrt(f_x * f_x + f_y * f_y + f_z * f_z);

    const T c_psi = math::cos(yaw_rad);
    const T s_psi = math::sin(yaw_rad);
    out.lift_N = m * f_norm;
    out.roll_rad = math::asin(math::clamp((f_y * c_psi - f_x * s_psi) / f_norm, T(-1), T(1)));
    out.pitch_rad = math::atan((f_x * c_psi + f_y * s_psi) / f_z);
    out.achieved_accel_m_s2 = Vec3<T>(f_x, f_y, f_z + params_.gravity_m_s2);
    return out;
  }

  std::uint32_t rejected_input_count() const { return rejected_input_count_; }
  const Params& params() const { return params_; }

 private:
  Params params_{};
  T tan_tilt_max_ = T(1);
  std::uint32_t rejected_input_count_ = 0;
};

}  // namespace fc
