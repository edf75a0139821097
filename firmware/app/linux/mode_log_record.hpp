// One row of fc_node's mode log (mode_log.csv, --flight commanded): per 1 kHz tick, the mode,
// what the rotors got and the reference the controller tracked, keyed by the tick's time
// (lockstep: the plant's sample time of the state the tick answered), so a test joins it with
// the plant's truth. Plain data (trivially copyable) for SpscRing; written between ticks.
#pragma once

#include <array>
#include <cstdint>
#include <cstdio>
#include <type_traits>

namespace fc::app::linux_node {

struct ModeLogRecord {
  std::uint64_t tick_time_us = 0;
  std::uint8_t mode = 0;   ///< FlightMode
  std::uint8_t drive = 0;  ///< RotorDrive
  std::array<float, 3> reference_m{};  ///< NaN unless closed loop
  std::array<float, 3> envelope_m{};   ///< the PPC envelope half-width per axis; NaN unless closed loop
  std::array<float, 4> rotor_command_rad_s{};
};
static_assert(std::is_trivially_copyable_v<ModeLogRecord>);

inline constexpr const char* kModeLogHeader =
    "tick_time_us,mode,drive,ref_x_m,ref_y_m,ref_z_m,env_x_m,env_y_m,env_z_m,w1_cmd,w2_cmd,w3_cmd,w4_cmd\n";

/// Writes one row; false on a write error.
inline bool write_mode_log_row(std::FILE* f, const ModeLogRecord& r) {
  const auto d = [](float v) { return static_cast<double>(v); };  // printf's promotion, stated
  return std::fprintf(f, "%llu,%u,%u,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g\n",
                      static_cast<unsigned long long>(r.tick_time_us), r.mode, r.drive, d(r.reference_m[0]),
                      d(r.reference_m[1]), d(r.reference_m[2]), d(r.envelope_m[0]), d(r.envelope_m[1]),
                      d(r.envelope_m[2]), d(r.rotor_command_rad_s[0]), d(r.rotor_command_rad_s[1]),
                      d(r.rotor_command_rad_s[2]), d(r.rotor_command_rad_s[3])) > 0;
}

}  // namespace fc::app::linux_node
