// The references a flight can track, by name (command lines, logs, summaries).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string_view>

namespace fc {

enum class ReferenceKind : std::uint8_t {
  kPaperHelix,  ///< The paper's helix from its own t = 0 point, whatever the vehicle's start.
  kHelix,       ///< The paper's helix shape, from rest at the start point (docs/derivation.md §20).
  kLemniscate,  ///< A horizontal figure eight (Gerono) from rest at the start point.
  kHover,       ///< Hold the start point and the start yaw.
  kWaypoints,   ///< Rest-to-rest minimum-jerk segments through up to 8 waypoints.
};

inline constexpr std::size_t kReferenceKindCount = 5;

/// "paper-helix", "helix", "lemniscate", "hover", "waypoints"; "unknown" for a value
/// outside the enum (a corrupted byte), never a null pointer.
constexpr std::string_view reference_kind_name(ReferenceKind kind) {
  switch (kind) {
    case ReferenceKind::kPaperHelix:
      return "paper-helix";
    case ReferenceKind::kHelix:
      return "helix";
    case ReferenceKind::kLemniscate:
      return "lemniscate";
    case ReferenceKind::kHover:
      return "hover";
    case ReferenceKind::kWaypoints:
      return "waypoints";
  }
  return "unknown";
}

/// Sets `kind` and returns true for one of the five names (exact, case-sensitive);
/// returns false and leaves `kind` unchanged otherwise.
constexpr bool parse_reference_kind(std::string_view name, ReferenceKind& kind) {
  constexpr ReferenceKind kAll[kReferenceKindCount] = {ReferenceKind::kPaperHelix, ReferenceKind::kHelix,
                                                      ReferenceKind::kLemniscate, ReferenceKind::kHover,
                                                      ReferenceKind::kWaypoints};
  for (const ReferenceKind candidate : kAll) {
    if (reference_kind_name(candidate) == name) {
      kind = candidate;
      return true;
    }
  }
  return false;
}

}  // namespace fc
