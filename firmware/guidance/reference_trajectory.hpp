// One reference object for every kind of flight (ReferenceKind), of fixed size, no heap,
// no virtual calls: a tagged class whose sample() switches on the configured kind.
//
//   kPaperHelix  the paper's HelixTrajectory, bit for bit while |w t| <= kPaperHelixExactPhaseRad
//                (ignores the start point); beyond, the same formulas at the phase reduced to
//                [-pi, pi] (periodic_phase.hpp), so a sample costs the same after an hour.
//   kHelix       the paper's helix shape shifted to start at the start point, run on the
//                start ramp's warped time (start_ramp.hpp): at rest, zero acceleration at t = 0.
//   kLemniscate  a horizontal figure eight at the start altitude, same warp and start.
//   kHover       the start point and the start yaw, for ever.
//   kWaypoints   minimum-jerk rest-to-rest segments through up to 8 waypoints (offsets from
//                the start point), then the last waypoint held.
// Equations: docs/derivation.md §20. t_s is the time since the reference began (s); for every
// kind but kPaperHelix a negative t_s gives the start point at rest.
// Cost: bounded for any t_s (one sin/cos pair of an argument in [-pi, pi] -- or, for
// kPaperHelix below kPaperHelixExactPhaseRad, of at most that -- or at most 8 comparisons);
// no loop over time.
// Bad input: configure() refuses bad parameters (ConfigureResult) and keeps the previous
// configuration; a non-finite t_s returns the sample at t = 0 (the start point at rest, a
// place the vehicle has been) and counts in rejected_time_count().
// A default-constructed object is configured as kPaperHelix.
#pragma once

#include <cstdint>

#include "firmware/guidance/helix_shape.hpp"
#include "firmware/guidance/helix_trajectory.hpp"
#include "firmware/guidance/lemniscate_shape.hpp"
#include "firmware/guidance/minimum_jerk_path.hpp"
#include "firmware/guidance/periodic_phase.hpp"
#include "firmware/guidance/reference_kind.hpp"
#include "firmware/guidance/start_ramp.hpp"

namespace fc {

template <typename T>
class ReferenceTrajectory {
 public:
  struct Params {
    ReferenceKind kind = ReferenceKind::kPaperHelix;
    Vec3<T> start_position_m = Vec3<T>::Zero();  ///< Where the vehicle starts (not used by kPaperHelix).
    T start_yaw_rad = T(0);
    T ramp_time_s = T(4);  ///< Start ramp of kHelix and kLemniscate (not a paper constant).
    HelixShape<T> helix{};
    LemniscateShape<T> lemniscate{};
    WaypointList<T> waypoints = WaypointList<T>::default_square();
    MinimumJerkLimits<T> waypoint_limits{};
  };

  enum class ConfigureResult : std::uint8_t {
    kOk,
    kUnknownKind,          ///< A value outside ReferenceKind.
    kNonFiniteStart,       ///< start_position_m or start_yaw_rad not finite.
    kBadRampTime,          ///< ramp_time_s not finite and > 0 (kHelix, kLemniscate).
    kBadHelixShape,        ///< HelixShape::valid() false (kHelix).
    kBadLemniscateShape,   ///< LemniscateShape::valid() false (kLemniscate).
    kNoWaypoints,          ///< kWaypoints with count 0.
    kTooManyWaypoints,     ///< count > kMaxWaypoints.
    kWaypointOutOfRange,   ///< A non-finite offset or one beyond kMaxWaypointOffsetM.
    kBadSpeedLimit,        ///< waypoint_limits.max_speed_m_s not finite and > 0.
    kBadAccelLimit,        ///< waypoint_limits.max_accel_m_s2 not finite and > 0.
  };

  ReferenceTrajectory() = default;

  /// Checks only what the chosen kind uses; on any error nothing changes.
  ConfigureResult configure(const Params& params) {
    const ConfigureResult checked = check(params);
    if (checked != ConfigureResult::kOk) return checked;
    if (params.kind == ReferenceKind::kWaypoints) {
      MinimumJerkPath<T> path;
      const ConfigureResult built = to_configure_result(path.build(params.waypoints, params.waypoint_limits));
      if (built != ConfigureResult::kOk) return built;
      waypoint_path_ = path;
    }
    params_ = params;
    return ConfigureResult::kOk;
  }

  PositionReference<T> sample(T t_s) const {
    if (!math::is_finite(t_s)) {
      ++rejected_time_count_;
      t_s = T(0);
    }
    switch (params_.kind) {
      case ReferenceKind::kPaperHelix:
        if (math::abs(paper_helix_.angular_rate_rad_s * t_s) <= T(kPaperHelixExactPhaseRad)) {
          return paper_helix_.sample(t_s);
        }
        return paper_helix_reduced(t_s);
      case ReferenceKind::kHelix: {
        const WarpedTime<T> warp = start_ramp_warp(t_s, params_.ramp_time_s);
        return compose_warped(params_.start_position_m, params_.start_yaw_rad, params_.helix.point(warp.tau_s), warp);
      }
      case ReferenceKind::kLemniscate: {
        const WarpedTime<T> warp = start_ramp_warp(t_s, params_.ramp_time_s);
        return compose_warped(params_.start_position_m, params_.start_yaw_rad, params_.lemniscate.point(warp.tau_s),
                              warp);
      }
      case ReferenceKind::kWaypoints:
        return compose_warped(params_.start_position_m, params_.start_yaw_rad, waypoint_path_.point(t_s),
                              kUnitWarp);
      case ReferenceKind::kHover:
        break;
    }
    PositionReference<T> hold;
    hold.position_m = params_.start_position_m;
    hold.yaw_rad = params_.start_yaw_rad;
    return hold;
  }

  /// Up to this |w t| kPaperHelix is HelixTrajectory::sample() itself (what every recorded
  /// experiment flew); 128 rad is 256 s of the paper's helix, below the 201 rad (2^7 pi / 2)
  /// from which newlib's sinf/cosf leave their cheap argument reduction (the M4F images use
  /// firmware/math/float_trigonometry.hpp, exact to 1e-7 up to 8 192 rad). At the switch the two
  /// differ by the rounding of w t only (float: ulp(128) = 7.6e-6 rad, under 8 um on the 1 m
  /// radius).
  static constexpr double kPaperHelixExactPhaseRad = 128.0;

  /// The argument sample() passes to sin and cos for kPaperHelix at t_s.
  T paper_helix_phase_rad(T t_s) const {
    const T w = paper_helix_.angular_rate_rad_s;
    if (math::abs(w * t_s) <= T(kPaperHelixExactPhaseRad)) return w * t_s;
    return periodic_phase_rad(w, t_s);
  }

  ReferenceKind kind() const { return params_.kind; }
  const Params& params() const { return params_; }
  /// The segment timing of kWaypoints (valid after a kWaypoints configure()).
  const MinimumJerkPath<T>& waypoint_path() const { return waypoint_path_; }
  std::uint32_t rejected_time_count() const { return rejected_time_count_; }

 private:
  // The waypoint segments are already functions of t: identity warp.
  static constexpr WarpedTime<T> kUnitWarp{T(0), T(1), T(0)};

  // HelixTrajectory::sample()'s formulas at the reduced phase (x = R sin, y = R cos, yaw = A cos).
  PositionReference<T> paper_helix_reduced(T t_s) const {
    const HelixTrajectory<T>& h = paper_helix_;
    const T w = h.angular_rate_rad_s;
    const T phase = periodic_phase_rad(w, t_s);
    const T s = math::sin(phase);
    const T c = math::cos(phase);
    PositionReference<T> ref;
    ref.position_m = Vec3<T>(h.radius_m * s, h.radius_m * c, h.start_altitude_z_m + h.climb_rate_z_m_s * t_s);
    ref.velocity_m_s = Vec3<T>(h.radius_m * w * c, -h.radius_m * w * s, h.climb_rate_z_m_s);
    ref.accel_m_s2 = Vec3<T>(-h.radius_m * w * w * s, -h.radius_m * w * w * c, T(0));
    ref.yaw_rad = h.yaw_amplitude_rad * c;
    return ref;
  }

  static ConfigureResult check(const Params& params) {
    if (reference_kind_name(params.kind) == "unknown") return ConfigureResult::kUnknownKind;
    if (params.kind == ReferenceKind::kPaperHelix) return ConfigureResult::kOk;
    if (!math::all_finite(params.start_position_m) || !math::is_finite(params.start_yaw_rad)) {
      return ConfigureResult::kNonFiniteStart;
    }
    const bool ramped = params.kind == ReferenceKind::kHelix || params.kind == ReferenceKind::kLemniscate;
    if (ramped && !(math::is_finite(params.ramp_time_s) && params.ramp_time_s > T(0))) {
      return ConfigureResult::kBadRampTime;
    }
    if (params.kind == ReferenceKind::kHelix && !params.helix.valid()) return ConfigureResult::kBadHelixShape;
    if (params.kind == ReferenceKind::kLemniscate && !params.lemniscate.valid()) {
      return ConfigureResult::kBadLemniscateShape;
    }
    return ConfigureResult::kOk;
  }

  static ConfigureResult to_configure_result(typename MinimumJerkPath<T>::BuildResult result) {
    using Build = typename MinimumJerkPath<T>::BuildResult;
    switch (result) {
      case Build::kOk:
        return ConfigureResult::kOk;
      case Build::kNoWaypoints:
        return ConfigureResult::kNoWaypoints;
      case Build::kTooManyWaypoints:
        return ConfigureResult::kTooManyWaypoints;
      case Build::kWaypointOutOfRange:
        return ConfigureResult::kWaypointOutOfRange;
      case Build::kBadSpeedLimit:
        return ConfigureResult::kBadSpeedLimit;
      case Build::kBadAccelLimit:
        return ConfigureResult::kBadAccelLimit;
    }
    return ConfigureResult::kTooManyWaypoints;
  }

  Params params_{};
  HelixTrajectory<T> paper_helix_{};
  MinimumJerkPath<T> waypoint_path_{};
  // Diagnostics only: sample() stays logically const (the reference does not change).
  mutable std::uint32_t rejected_time_count_ = 0;
};

}  // namespace fc

// Compiled once in fc_core (core_instantiations.cpp; why: firmware/CMakeLists.txt).
#if defined(FC_EXTERN_CORE_INSTANTIATIONS)
namespace fc {
extern template class ReferenceTrajectory<float>;
extern template class ReferenceTrajectory<double>;
}  // namespace fc
#endif
