// The smooth stop of a moving reference (hold, land or a lost link while a trajectory or a
// takeoff is being flown): per axis the quintic s(t) from s(0) = 0, s'(0) = v0, s''(0) = a0
// to s'(T) = 0, s''(T) = 0 at s(T) = D, added to the point where the reference was. Without
// it the new reference starts at rest where the old one was moving: a step in the reference
// velocity, which the PPC law meets with its envelope (1 cm once decayed) already left
// (measured over vcan: 3.5 m error and 65 deg tilt landing from the helix,
// docs/flight-modes.md §6).
//
// D = v0 T / 2 + a0 T^2 / 12: with a0 = 0 the quintic's t^5 term vanishes and the velocity falls
// as v0 (1 - 3u^2 + 2u^3), u = t / T, whose peak deceleration is 1.5 |v0| / T.
// T = max(T_min, 2.5 |v0| / a_max, |a0| / a_max x 1 s): that peak is then 0.6 a_max
// (docs/flight-modes.md §6). Coefficients (quintic with end velocity and acceleration 0):
//   c3 = (20 D - 12 v0 T - 3 a0 T^2) / (2 T^3), c4 = (-30 D + 16 v0 T + 3 a0 T^2) / (2 T^4),
//   c5 = (12 D - 6 v0 T - a0 T^2) / (2 T^5).
#pragma once

#include "firmware/guidance/position_reference.hpp"
#include "firmware/math/linear_algebra.hpp"
#include "firmware/math/scalar_math.hpp"

namespace fc::app {

template <typename T>
class BrakingOffset {
 public:
  /// From the reference's velocity and acceleration now; `max_accel_m_s2` > 0.
  static BrakingOffset from(const Vec3<T>& v0, const Vec3<T>& a0, T max_accel_m_s2, T min_duration_s) {
    BrakingOffset b;
    const T by_speed = T(2.5) * v0.norm() / max_accel_m_s2;
    const T by_accel = a0.norm() / max_accel_m_s2;
    T d = min_duration_s;
    if (by_speed > d) d = by_speed;
    if (by_accel > d) d = by_accel;
    b.duration_s_ = d;
    const T t2 = d * d, t3 = t2 * d, t4 = t3 * d, t5 = t4 * d;
    b.c1_ = v0;
    b.c2_ = a0 * T(0.5);
    b.final_ = v0 * (d * T(0.5)) + a0 * (t2 / T(12));
    b.c3_ = (b.final_ * T(20) - v0 * (T(12) * d) - a0 * (T(3) * t2)) / (T(2) * t3);
    b.c4_ = (b.final_ * T(-30) + v0 * (T(16) * d) + a0 * (T(3) * t2)) / (T(2) * t4);
    b.c5_ = (b.final_ * T(12) - v0 * (T(6) * d) - a0 * t2) / (T(2) * t5);
    return b;
  }

  T duration_s() const { return duration_s_; }
  /// s(T): where the stop ends, relative to where it began.
  const Vec3<T>& final_offset_m() const { return final_; }

  /// Offset, velocity and acceleration at t (t >= duration: at rest at the final offset).
  PositionReference<T> at(T t_s) const {
    PositionReference<T> r;
    if (!(t_s < duration_s_)) {
      r.position_m = final_;
      return r;
    }
    const T t = t_s > T(0) ? t_s : T(0);
    const T t2 = t * t, t3 = t2 * t, t4 = t3 * t, t5 = t4 * t;
    r.position_m = c1_ * t + c2_ * t2 + c3_ * t3 + c4_ * t4 + c5_ * t5;
    r.velocity_m_s = c1_ + c2_ * (T(2) * t) + c3_ * (T(3) * t2) + c4_ * (T(4) * t3) + c5_ * (T(5) * t4);
    r.accel_m_s2 = c2_ * T(2) + c3_ * (T(6) * t) + c4_ * (T(12) * t2) + c5_ * (T(20) * t3);
    return r;
  }

 private:
  T duration_s_ = T(0);
  Vec3<T> c1_ = Vec3<T>::Zero(), c2_ = Vec3<T>::Zero(), c3_ = Vec3<T>::Zero(), c4_ = Vec3<T>::Zero(),
          c5_ = Vec3<T>::Zero(), final_ = Vec3<T>::Zero();
};

}  // namespace fc::app
