// Internals shared by the RawCommand encoder (raw_command.cpp, flight controller) and
// decoder (raw_command_decode.cpp, plant/ESC side), which live in separate files so the
// flight image links no decoder code.
#pragma once

#include <cstdint>
#include <limits>

#include "firmware/protocol/raw_command.hpp"

namespace fc::protocol::detail {

inline constexpr std::uint8_t kRawCommandPayloadBytes = kRawCommandDlc - 1U;

// NaN compares false with everything, so this sends NaN to the "not finite" branch
// rather than to a clamp.
inline bool positive_finite(float x) { return x > 0.0F && x <= std::numeric_limits<float>::max(); }
/// A speed scale the int14 codes can use: positive, finite, and large enough that
/// 8191 / scale is finite too (a denormal scale made it infinite, then 0 x inf a NaN code).
inline bool valid_rotor_speed_scale(float max_rad_s) {
  return positive_finite(max_rad_s) && positive_finite(8191.0F / max_rad_s);
}

inline std::uint8_t saturating_increment(std::uint8_t n) {
  return n == 0xFFU ? n : static_cast<std::uint8_t>(n + 1U);
}

}  // namespace fc::protocol::detail
