// Up to kMaxWaypoints waypoints, as offsets from the start point (m, the position frame:
// x north, y east, z down). Fixed storage; additions beyond the capacity are refused.
#pragma once

#include <array>
#include <cstddef>
#include <span>

#include "firmware/math/linear_algebra.hpp"

namespace fc {

inline constexpr std::size_t kMaxWaypoints = 8;

template <typename T>
struct WaypointList {
  /// Zeroed, unused entries included: Eigen's default constructor leaves a vector
  /// uninitialised, and a copied list would otherwise copy indeterminate values.
  std::array<Vec3<T>, kMaxWaypoints> offsets_m = zeroed();
  std::size_t count = 0;  ///< configure() refuses a count above kMaxWaypoints.

  /// Appends one waypoint; false (list unchanged) when full.
  bool add(const Vec3<T>& offset_m) {
    if (count >= kMaxWaypoints) return false;
    offsets_m[count] = offset_m;
    ++count;
    return true;
  }

  /// Replaces the list; false (list unchanged) for more than kMaxWaypoints.
  bool assign(std::span<const Vec3<T>> offsets) {
    if (offsets.size() > kMaxWaypoints) return false;
    count = 0;
    for (const Vec3<T>& offset : offsets) offsets_m[count++] = offset;
    return true;
  }

  static std::array<Vec3<T>, kMaxWaypoints> zeroed() {
    std::array<Vec3<T>, kMaxWaypoints> offsets;
    for (Vec3<T>& offset : offsets) offset.setZero();
    return offsets;
  }

  /// The default: a 1 m square, climbing 0.25 m per side (z down), ending 1 m above the start.
  static WaypointList default_square() {
    WaypointList list;
    list.add(Vec3<T>(T(1), T(0), T(-0.25)));
    list.add(Vec3<T>(T(1), T(1), T(-0.5)));
    list.add(Vec3<T>(T(0), T(1), T(-0.75)));
    list.add(Vec3<T>(T(0), T(0), T(-1)));
    return list;
  }
};

}  // namespace fc
