// What the FPU-less Cortex-M3 images and their host twin share (docs/fixed-point.md,
// "On the Cortex-M3"): the controller's configuration, the reference's time base, the
// plant -> controller conversion of the state and the layout and hash of the recorded
// flight that the bit-exactness test replays. One definition for both sides: a host
// build and the emulated image can only agree bit for bit if they start from the same
// configuration and the same inputs.
//
// Everything here is harness, not tick: it runs between ticks on the target and may use
// the (soft-float) double of the plant. The core's own path (FlightController<T>::tick)
// is checked free of floating point by tools/fpu_free_check.py.
#pragma once

#include <cstdint>
#include <cstring>

#include "firmware/app/flight_controller.hpp"
#include "firmware/guidance/helix_trajectory.hpp"
#include "firmware/interfaces/vehicle_io.hpp"
#include "firmware/math/fixed_point.hpp"

namespace fc::target {

enum class M3Profile : std::uint32_t { kPaper = 0, kFlight = 1 };

inline const char* profile_name(M3Profile p) { return p == M3Profile::kFlight ? "flight" : "paper"; }

/// PPC+NDIC+HDO with the project's feasible envelope: the paper's configuration, or
/// FlightControllerConfig::flight() (which already uses the feasible decay rates). Built
/// from compile-time constants only (Q32 has no runtime double constructor).
template <typename T>
FlightControllerConfig<T> m3_config(M3Profile profile) {
  FlightControllerConfig<T> c =
      profile == M3Profile::kFlight ? FlightControllerConfig<T>::flight() : FlightControllerConfig<T>::paper();
  c.position_law = PositionLawKind::kPpcNdicHdo;
  c.set_decay_rates(FlightControllerConfig<T>::kFeasibleDecayRates);
  return c;
}

/// The reference's time at 1 kHz tick k: k / 1000 s, correctly rounded in T.
template <typename T>
T tick_time_s(std::uint64_t k) {
  if constexpr (math::kIsFixed<T>) {
    return T(static_cast<std::int64_t>(k)) / T(1000);
  } else {
    return static_cast<T>(k) / T(1000);
  }
}

template <typename T>
PositionReference<T> m3_reference(std::uint64_t k) {
  return HelixTrajectory<T>{}.sample(tick_time_s<T>(k));
}

/// round(v 2^32) (ties away from zero), saturating at the rails: the plant's double state
/// into Q31.32 from its IEEE-754 bits, with integer operations only, so the host and the
/// Cortex-M3 (no FPU; long double is double there) convert identically. Equals
/// fixed_point_host.hpp's from_double_host for every double (tested on the host).
inline Q32 q32_from_double_bits(double v) {
  std::uint64_t bits = 0;
  std::memcpy(&bits, &v, sizeof bits);
  const bool negative = (bits >> 63) != 0U;
  const int biased = static_cast<int>((bits >> 52) & 0x7FFU);
  const std::uint64_t fraction = bits & ((std::uint64_t{1} << 52) - 1U);
  if (biased == 0x7FF) {  // inf saturates, NaN maps to 0 (both counted, as on the host)
    if (fraction != 0U) {
      math::fixed_detail::note_overflow();
      return Q32{};
    }
    return Q32::from_magnitude(Q32::kMaxMagnitude + 1U, negative);
  }
  if (biased == 0) return Q32{};  // zero and subnormals (< 2^-1022) round to 0
  const std::uint64_t mantissa = fraction | (std::uint64_t{1} << 52);  // value = m 2^(biased - 1075)
  const int shift = biased - 1075 + 32;  // raw = m 2^shift
  std::uint64_t mag = 0;
  if (shift >= 0) {
    if (shift > 10) return Q32::from_magnitude(Q32::kMaxMagnitude + 1U, negative);  // >= 2^63
    mag = mantissa << shift;  // < 2^63 for shift <= 10
  } else if (shift > -64) {
    const int s = -shift;
    mag = (mantissa >> s) + ((mantissa >> (s - 1)) & 1U);  // round half away from zero
  }
  return Q32::from_magnitude(mag, negative);
}

/// The plant's state in the controller's scalar.
template <typename T>
VehicleState<T> state_from_plant(const VehicleState<double>& s) {
  if constexpr (math::kIsFixed<T>) {
    VehicleState<T> out;
    for (std::size_t i = 0; i < 3; ++i) {
      out.position_m[i] = q32_from_double_bits(s.position_m[i]);
      out.velocity_m_s[i] = q32_from_double_bits(s.velocity_m_s[i]);
      out.euler_rad[i] = q32_from_double_bits(s.euler_rad[i]);
      out.body_rate_rad_s[i] = q32_from_double_bits(s.body_rate_rad_s[i]);
    }
    return out;
  } else {
    return cast_state<T>(s);
  }
}

/// A rotor speed back to the plant: raw 2^-32, exact for |raw| < 2^53.
template <typename T>
double to_plant(T v) {
  if constexpr (math::kIsFixed<T>) {
    return static_cast<double>(v.raw()) * 0x1p-32;
  } else {
    return static_cast<double>(v);
  }
}

// --- The recorded flight (tests/target/fixed_replay_record.cpp writes it, the emulated
// image emulated_fixed_replay reads it through semihosting) -------------------------
//
// Little-endian, as both machines are. Header, then per tick the controller's input
// state (12 raw Q31.32 values: position, velocity, Euler angles, body rates) and the host
// build's rotor command for it (4 raw values).
inline constexpr std::uint32_t kReplayMagic = 0x31335146U;  // "FQ31"
inline constexpr std::uint32_t kReplayVersion = 1;
inline constexpr std::size_t kReplayStateWords = 12;
inline constexpr std::size_t kReplayCommandWords = 4;

struct ReplayHeader {
  std::uint32_t magic = kReplayMagic;
  std::uint32_t version = kReplayVersion;
  std::uint32_t profile = 0;  ///< M3Profile
  std::uint32_t ticks = 0;    ///< records that follow, ticks 0 .. ticks - 1
};

struct ReplayRecord {
  std::int64_t state_raw[kReplayStateWords] = {};
  std::int64_t command_raw[kReplayCommandWords] = {};
};
static_assert(sizeof(ReplayHeader) == 16 && sizeof(ReplayRecord) == 128, "the file layout is fixed");

inline void pack_state(const VehicleState<Q32>& s, ReplayRecord& r) {
  for (std::size_t i = 0; i < 3; ++i) {
    r.state_raw[i] = s.position_m[i].raw();
    r.state_raw[3 + i] = s.velocity_m_s[i].raw();
    r.state_raw[6 + i] = s.euler_rad[i].raw();
    r.state_raw[9 + i] = s.body_rate_rad_s[i].raw();
  }
}

inline VehicleState<Q32> unpack_state(const ReplayRecord& r) {
  VehicleState<Q32> s;
  for (std::size_t i = 0; i < 3; ++i) {
    s.position_m[i] = Q32::from_raw(r.state_raw[i]);
    s.velocity_m_s[i] = Q32::from_raw(r.state_raw[3 + i]);
    s.euler_rad[i] = Q32::from_raw(r.state_raw[6 + i]);
    s.body_rate_rad_s[i] = Q32::from_raw(r.state_raw[9 + i]);
  }
  return s;
}

/// FNV-1a over the 8 little-endian bytes of each raw command value, tick after tick.
struct CommandHash {
  std::uint64_t value = 0xcbf29ce484222325ULL;
  void add(const RotorCommand<Q32>& cmd) {
    for (const Q32 w : cmd.rotor_speed_rad_s) {
      const auto raw = static_cast<std::uint64_t>(w.raw());
      for (int byte = 0; byte < 8; ++byte) {
        value ^= (raw >> (8 * byte)) & 0xFFU;
        value *= 0x100000001b3ULL;
      }
    }
  }
};

}  // namespace fc::target
