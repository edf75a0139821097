// Whether a reference can be flown, decided before it starts: a bound on its peak
// acceleration, split into horizontal, up and down, against the share of the tilt and lift
// authority the configuration leaves for feed-forward (docs/flight-modes.md §4).
//
// Authority (thrust_vector_inversion.hpp, altitude first, as docs/envelope-feasibility.md §1):
// with z down, the specific force is f_z = a_z - g, clamped to lift_min/m <= |f_z| <= lift_max/m,
//   down:        a_down <= g - lift_min / m
//   up:          a_up   <= lift_max / m - g
//   horizontal:  |a_h|  <= min(|f_z| tan(tilt_max), sqrt((lift_max/m)^2 - f_z^2)),
// evaluated at the worst |f_z| the reference itself needs (g - a_down for the tilt term,
// g + a_up for the lift term). Each must hold with the authority multiplied by
// reference_authority_share. The envelope needs nothing more here: every reference the mode
// machine starts begins at the hover point at rest with zero acceleration (start ramp,
// rest-to-rest segments), so the tracking error starts inside the envelope and the feed-forward
// is the reference's own acceleration.
//
// Peak-acceleration bounds (derivation §20, start_ramp.hpp: tau_ddot <= 6 u (1 - u) / T_r <=
// 1.5 / T_r, tau_dot <= 1; a = p'' tau_dot^2 + p' tau_ddot so |a| <= max|p''| + 1.5 max|p'| / T_r):
//   helix       horizontal R w^2 + 1.5 R w / T_r; vertical |c_z| 1.5 / T_r (up for a climb)
//   lemniscate  horizontal w^2 sqrt(A^2 + 16 h^2) + 1.5 w sqrt(A^2 + 4 h^2) / T_r; vertical 0
//   waypoints   per segment 10/sqrt(3) |chord| / D^2, split into its horizontal and vertical
//               parts (both signs vertically: s'' changes sign within a segment)
//   hover       0
// paper-helix is refused: it starts at its own point, not at the vehicle.
#pragma once

#include "firmware/app/flight_mode.hpp"
#include "firmware/app/flight_mode_config.hpp"
#include "firmware/guidance/reference_trajectory.hpp"

namespace fc::app {

template <typename T>
struct AccelerationBound {
  T horizontal_m_s2 = T(0);
  T up_m_s2 = T(0);    ///< toward -z
  T down_m_s2 = T(0);  ///< toward +z
};

/// The bound for a configured reference (kind and shapes as `reference.params()`).
template <typename T>
AccelerationBound<T> peak_acceleration_bound(const ReferenceTrajectory<T>& reference) {
  const auto& p = reference.params();
  const T ramp_rate_dot_1_s = T(1.5) / p.ramp_time_s;  // max of 6 u (1 - u) / T_r
  AccelerationBound<T> b;
  switch (p.kind) {
    case ReferenceKind::kHelix: {
      const T r = p.helix.radius_m;
      const T w = p.helix.angular_rate_rad_s;
      b.horizontal_m_s2 = r * w * w + ramp_rate_dot_1_s * r * w;
      const T vertical_m_s2 = math::abs(p.helix.climb_rate_z_m_s) * ramp_rate_dot_1_s;
      if (p.helix.climb_rate_z_m_s < T(0)) b.up_m_s2 = vertical_m_s2;
      if (p.helix.climb_rate_z_m_s > T(0)) b.down_m_s2 = vertical_m_s2;
      break;
    }
    case ReferenceKind::kLemniscate: {
      const T a = p.lemniscate.half_width_x_m;
      const T h = p.lemniscate.half_width_y_m;
      const T w = p.lemniscate.angular_rate_rad_s;
      b.horizontal_m_s2 = w * w * math::sqrt(a * a + T(16) * h * h) +
                          ramp_rate_dot_1_s * w * math::sqrt(a * a + T(4) * h * h);
      break;
    }
    case ReferenceKind::kWaypoints: {
      const MinimumJerkPath<T>& path = reference.waypoint_path();
      for (std::size_t i = 0; i < path.segment_count(); ++i) {
        const T d = path.segment_duration_s(i);
        if (!(d > T(0))) continue;  // a repeated waypoint: no motion
        const Vec3<T> from = i == 0 ? Vec3<T>(Vec3<T>::Zero()) : path.waypoints().offsets_m[i - 1];
        const Vec3<T> chord = path.waypoints().offsets_m[i] - from;
        const T scale = MinimumJerkPath<T>::kPeakAccelFactor / (d * d);
        const T horizontal = scale * math::sqrt(chord.x() * chord.x() + chord.y() * chord.y());
        const T vertical = scale * math::abs(chord.z());
        b.horizontal_m_s2 = horizontal > b.horizontal_m_s2 ? horizontal : b.horizontal_m_s2;
        b.up_m_s2 = vertical > b.up_m_s2 ? vertical : b.up_m_s2;
        b.down_m_s2 = b.up_m_s2;
      }
      break;
    }
    case ReferenceKind::kHover:
    case ReferenceKind::kPaperHelix:
      break;
  }
  return b;
}

/// True if the bound fits the authority share (header comment). A non-finite bound does not.
template <typename T>
bool within_authority(const AccelerationBound<T>& b, const FlightModeConfig<T>& c) {
  if (!math::is_finite(b.horizontal_m_s2) || !math::is_finite(b.up_m_s2) || !math::is_finite(b.down_m_s2)) {
    return false;
  }
  const T g = c.vehicle.gravity_m_s2;
  const T k = c.reference_authority_share;
  const T lift_min_m_s2 = c.lift_min_over_weight * g;
  const T lift_max_m_s2 = c.lift_max_over_weight * g;
  if (b.down_m_s2 > k * (g - lift_min_m_s2)) return false;
  if (b.up_m_s2 > k * (lift_max_m_s2 - g)) return false;
  const T by_tilt = (g - b.down_m_s2) * math::tan(c.tilt_max_rad);
  const T f_z_max = g + b.up_m_s2;
  const T by_lift = math::sqrt(lift_max_m_s2 * lift_max_m_s2 - f_z_max * f_z_max);
  const T horizontal_max = by_tilt < by_lift ? by_tilt : by_lift;
  return b.horizontal_m_s2 <= k * horizontal_max;
}

/// Configures `reference` with `params` if the guidance accepts them and the result is within
/// the authority; otherwise leaves it unchanged and says why. `candidate` is the caller's
/// scratch (configured over): a reference is several hundred bytes, too large for the stack of
/// the flight image's 1 kHz interrupt, so the mode machine passes a member. What configure()
/// does not set for the kind (the waypoint path of a helix) may hold an earlier command's;
/// nothing reads it for that kind.
template <typename T>
CommandResult admit_reference(const typename ReferenceTrajectory<T>::Params& params, const FlightModeConfig<T>& c,
                              ReferenceTrajectory<T>& reference, ReferenceTrajectory<T>& candidate) {
  if (params.kind == ReferenceKind::kPaperHelix) return CommandResult::kNotRelative;
  if (candidate.configure(params) != ReferenceTrajectory<T>::ConfigureResult::kOk) {
    return CommandResult::kReferenceRefused;
  }
  if (!within_authority(peak_acceleration_bound(candidate), c)) return CommandResult::kBeyondAuthority;
  reference = candidate;
  return CommandResult::kAccepted;
}

/// The same with a scratch of its own (on the stack).
template <typename T>
CommandResult admit_reference(const typename ReferenceTrajectory<T>::Params& params, const FlightModeConfig<T>& c,
                              ReferenceTrajectory<T>& reference) {
  ReferenceTrajectory<T> candidate;
  return admit_reference(params, c, reference, candidate);
}

}  // namespace fc::app
