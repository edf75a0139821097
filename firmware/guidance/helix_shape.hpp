// The paper's helix shape (radius 1 m, 0.5 rad/s, climb 0.1 m/s, yaw 15 deg cos) as an
// offset from its own tau = 0 point, so that it can start wherever the vehicle is:
//   offset = (R sin(w tau), R (cos(w tau) - 1), c_z tau),  yaw offset = A (cos(w tau) - 1).
// The paper's HelixTrajectory is this shape plus (0, R, -0.5) with tau = t.
// Peaks: speed sqrt(R^2 w^2 + c_z^2) = 0.51 m/s, acceleration R w^2 = 0.25 m/s^2; the start
// ramp (start_ramp.hpp, T_r = 4 s) does not exceed these (derivation §20.2).
#pragma once

#include "firmware/guidance/periodic_phase.hpp"
#include "firmware/guidance/start_ramp.hpp"

namespace fc {

template <typename T>
struct HelixShape {
  T radius_m = T(1);
  T angular_rate_rad_s = T(0.5);
  T climb_rate_z_m_s = T(-0.1);  ///< z is down: negative climbs.
  T yaw_amplitude_rad = T(15) * math::kPi<T> / T(180);

  /// Finite radius >= 0, angular rate > 0, finite climb and yaw amplitude.
  bool valid() const {
    return math::is_finite(radius_m) && radius_m >= T(0) && math::is_finite(angular_rate_rad_s) &&
           angular_rate_rad_s > T(0) && math::is_finite(climb_rate_z_m_s) && math::is_finite(yaw_amplitude_rad);
  }

  PathPoint<T> point(T tau_s) const {
    const T w = angular_rate_rad_s;
    const T phase = periodic_phase_rad(w, tau_s);
    const T s = math::sin(phase);
    const T c = math::cos(phase);
    PathPoint<T> p;
    p.offset_m = Vec3<T>(radius_m * s, radius_m * (c - T(1)), climb_rate_z_m_s * tau_s);
    p.d_dtau_m_s = Vec3<T>(radius_m * w * c, -radius_m * w * s, climb_rate_z_m_s);
    p.d2_dtau2_m_s2 = Vec3<T>(-radius_m * w * w * s, -radius_m * w * w * c, T(0));
    p.yaw_offset_rad = yaw_amplitude_rad * (c - T(1));
    return p;
  }
};

}  // namespace fc
