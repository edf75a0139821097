// Rest-to-rest minimum-jerk segments from the start point through a WaypointList
// (derivation §20.4). Segment i runs from waypoint i-1 (the start point for i = 0) to
// waypoint i over a duration D_i:
//   p = p_a + (p_b - p_a) s(sigma),  sigma = (t - t_i) / D_i,  s = 10 sigma^3 - 15 sigma^4 + 6 sigma^5,
//   v = (p_b - p_a) s'(sigma) / D_i,  a = (p_b - p_a) s''(sigma) / D_i^2.
// s' and s'' vanish at both ends (rest, zero acceleration at every waypoint). Peak speed
// 15/8 L/D (sigma = 1/2), peak acceleration 10/sqrt(3) L/D^2 (sigma = 1/2 -+ sqrt(3)/6),
// so D_i = max(15/8 L / v_max, sqrt(10/sqrt(3) L / a_max)) meets both limits, one of them
// exactly. A zero-length segment (repeated waypoint) has D = 0 and is skipped. After the
// last segment the path holds the last waypoint. Sampling costs at most kMaxWaypoints
// comparisons, whatever the flight time.
#pragma once

#include <cstdint>

#include "firmware/guidance/start_ramp.hpp"
#include "firmware/guidance/waypoint_list.hpp"
#include "firmware/math/scalar_math.hpp"

namespace fc {

template <typename T>
struct MinimumJerkLimits {
  T max_speed_m_s = T(0.5);     ///< About the helix's 0.51 m/s.
  T max_accel_m_s2 = T(0.5);
};

/// Largest accepted |offset| component: a waypoint beyond 1 km of the start is taken for a
/// configuration error (and keeps L^2 finite in float).
inline constexpr double kMaxWaypointOffsetM = 1000.0;

template <typename T>
class MinimumJerkPath {
 public:
  /// 15/8: peak of s'(sigma) = 30 sigma^2 (1 - sigma)^2, at sigma = 1/2.
  static constexpr T kPeakSpeedFactor = T(1.875);
  /// 10/sqrt(3): peak of |s''(sigma)| = |60 sigma (1 - sigma)(1 - 2 sigma)|.
  static constexpr T kPeakAccelFactor = T(5.773502691896257645);

  enum class BuildResult : std::uint8_t {
    kOk,
    kNoWaypoints,
    kTooManyWaypoints,
    kWaypointOutOfRange,  ///< Non-finite or beyond kMaxWaypointOffsetM.
    kBadSpeedLimit,       ///< Not finite and > 0.
    kBadAccelLimit,       ///< Not finite and > 0.
  };

  /// On failure the path is unchanged.
  BuildResult build(const WaypointList<T>& waypoints, const MinimumJerkLimits<T>& limits) {
    if (waypoints.count == 0) return BuildResult::kNoWaypoints;
    if (waypoints.count > kMaxWaypoints) return BuildResult::kTooManyWaypoints;
    for (std::size_t i = 0; i < waypoints.count; ++i) {
      for (int k = 0; k < 3; ++k) {
        const T x = waypoints.offsets_m[i][k];
        if (!math::is_finite(x) || math::abs(x) > T(kMaxWaypointOffsetM)) return BuildResult::kWaypointOutOfRange;
      }
    }
    if (!math::is_finite(limits.max_speed_m_s) || !(limits.max_speed_m_s > T(0))) return BuildResult::kBadSpeedLimit;
    if (!math::is_finite(limits.max_accel_m_s2) || !(limits.max_accel_m_s2 > T(0))) return BuildResult::kBadAccelLimit;
    waypoints_ = waypoints;
    T end_s = T(0);
    for (std::size_t i = 0; i < waypoints.count; ++i) {
      const T length_m = (waypoints.offsets_m[i] - segment_origin_m(i)).norm();
      const T by_speed_s = kPeakSpeedFactor * length_m / limits.max_speed_m_s;
      const T by_accel_s = math::sqrt(kPeakAccelFactor * length_m / limits.max_accel_m_s2);
      duration_s_[i] = by_speed_s > by_accel_s ? by_speed_s : by_accel_s;
      end_s += duration_s_[i];
      end_s_[i] = end_s;
    }
    return BuildResult::kOk;
  }

  std::size_t segment_count() const { return waypoints_.count; }
  T segment_duration_s(std::size_t i) const { return duration_s_[i]; }
  /// Time at which waypoint i is reached (at rest).
  T segment_end_s(std::size_t i) const { return end_s_[i]; }
  T total_duration_s() const { return waypoints_.count == 0 ? T(0) : end_s_[waypoints_.count - 1]; }
  const WaypointList<T>& waypoints() const { return waypoints_; }

  /// Offset from the start point and its time derivatives (already in m/s and m/s^2: the
  /// segments are rest-to-rest and need no start ramp). t <= 0: the start at rest.
  PathPoint<T> point(T t_s) const {
    PathPoint<T> p;
    if (!(t_s > T(0))) return p;
    for (std::size_t i = 0; i < waypoints_.count; ++i) {
      if (t_s < end_s_[i]) return segment_point(i, t_s);
    }
    if (waypoints_.count > 0) p.offset_m = waypoints_.offsets_m[waypoints_.count - 1];
    return p;
  }

 private:
  Vec3<T> segment_origin_m(std::size_t i) const {
    return i == 0 ? Vec3<T>(Vec3<T>::Zero()) : waypoints_.offsets_m[i - 1];
  }

  // Only reached with t in [end_{i-1}, end_i), so D_i > 0.
  PathPoint<T> segment_point(std::size_t i, T t_s) const {
    const T duration_s = duration_s_[i];
    const T start_s = i == 0 ? T(0) : end_s_[i - 1];
    const T sigma = math::clamp((t_s - start_s) / duration_s, T(0), T(1));
    const T sigma2 = sigma * sigma;
    const T one_minus = T(1) - sigma;
    const T s = sigma2 * sigma * (T(10) + sigma * (T(-15) + T(6) * sigma));
    const T s_dot = T(30) * sigma2 * one_minus * one_minus;
    const T s_ddot = T(60) * sigma * one_minus * (T(1) - T(2) * sigma);
    const Vec3<T> origin_m = segment_origin_m(i);
    const Vec3<T> chord_m = waypoints_.offsets_m[i] - origin_m;
    PathPoint<T> p;
    p.offset_m = origin_m + chord_m * s;
    p.d_dtau_m_s = chord_m * (s_dot / duration_s);
    p.d2_dtau2_m_s2 = chord_m * (s_ddot / (duration_s * duration_s));
    return p;
  }

  WaypointList<T> waypoints_{};
  std::array<T, kMaxWaypoints> duration_s_{};
  std::array<T, kMaxWaypoints> end_s_{};
};

}  // namespace fc
