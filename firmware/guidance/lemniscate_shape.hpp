// A horizontal figure eight (lemniscate of Gerono) as an offset from its crossing point:
//   x = A sin(w tau),  y = B sin(w tau) cos(w tau) = (B / 2) sin(2 w tau),  z = 0,
// with A = half_width_x_m and B / 2 = half_width_y_m (derivation §20.3). Yaw is held.
// Defaults A = 1 m, B / 2 = 0.5 m (a 2 m by 1 m eight), w = 0.5 rad/s, period 4 pi s:
//   peak speed w sqrt(A^2 + 4 (B/2)^2) = 0.707 m/s (at the crossing),
//   peak acceleration 17/8 A w^2 = 0.531 m/s^2 (for A = 2 (B/2), at sin^2(w tau) = 17/32),
// 1.4 and 2.1 times the helix's 0.51 m/s and 0.25 m/s^2. With the default 4 s start ramp
// neither peak is exceeded (0.517 m/s^2 at most during the ramp).
#pragma once

#include "firmware/guidance/periodic_phase.hpp"
#include "firmware/guidance/start_ramp.hpp"

namespace fc {

template <typename T>
struct LemniscateShape {
  T half_width_x_m = T(1);
  T half_width_y_m = T(0.5);
  T angular_rate_rad_s = T(0.5);

  /// Finite half widths >= 0, angular rate > 0.
  bool valid() const {
    return math::is_finite(half_width_x_m) && half_width_x_m >= T(0) && math::is_finite(half_width_y_m) &&
           half_width_y_m >= T(0) && math::is_finite(angular_rate_rad_s) && angular_rate_rad_s > T(0);
  }

  PathPoint<T> point(T tau_s) const {
    const T w = angular_rate_rad_s;
    const T phase = periodic_phase_rad(w, tau_s);
    const T s = math::sin(phase);
    const T c = math::cos(phase);
    const T sin_2 = T(2) * s * c;
    const T cos_2 = c * c - s * s;
    const T a = half_width_x_m;
    const T h = half_width_y_m;
    PathPoint<T> p;
    p.offset_m = Vec3<T>(a * s, h * sin_2, T(0));
    p.d_dtau_m_s = Vec3<T>(a * w * c, T(2) * h * w * cos_2, T(0));
    p.d2_dtau2_m_s2 = Vec3<T>(-a * w * w * s, T(-4) * h * w * w * sin_2, T(0));
    return p;
  }
};

}  // namespace fc
