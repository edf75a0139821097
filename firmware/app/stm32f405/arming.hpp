// The arming state machine of the flight image: platform-free (no HAL, no clock of its
// own: the caller passes the time), so a host test can drive it with synthetic times.
//
//   kDisarmed --(valid state for kArmAfterUs continuously)--> kArmed
//   kArmed    --(no valid state for more than kStateTimeoutUs)--> kFailsafe
//   kFailsafe --(valid state AND attitude near level AND the vehicle still, all for
//                kRearmAfterUs continuously)--> kArmed
//
// "Valid state" at time t: a state sample was accepted (the protocol receiver checked
// it), all its values are finite, and it was received no more than kStateTimeoutUs
// before t. The continuity of a run is judged on every update (every 1 kHz tick): one
// invalid update restarts it.
//
// While not armed the flight image commands every rotor to 0 rad/s (stop): without a
// state the controller cannot stabilise anything, and idling rotors neither hold the
// vehicle nor are safe to approach. Every entry into kArmed starts a new flight (the
// controller is reset, flight time and the reference restart at 0). kFailsafe never
// arms on its own timing alone: it wants the vehicle to report itself near level and still,
// so a link that comes back while the vehicle tumbles does not hand it a controller starting
// from a wild attitude, nor while it falls with its rotors stopped (a vehicle in free fall
// with no torque on it stays level: level alone re-armed one in a real-time SIL run).
#pragma once

#include <cstdint>

namespace fc::app {

enum class ArmingState : std::uint8_t { kDisarmed, kArmed, kFailsafe };

struct ArmingInput {
  std::uint64_t now_us = 0;
  bool has_state = false;          ///< a finite, accepted state sample exists
  std::uint64_t state_time_us = 0;  ///< when it was received
  bool level = false;              ///< its roll and pitch are within kLevelLimitRad
  bool still = false;              ///< its speed is within kStillSpeedLimit_m_s
};

struct ArmingCounters {
  std::uint32_t arms = 0;           ///< kDisarmed -> kArmed
  std::uint32_t failsafes = 0;      ///< kArmed -> kFailsafe
  std::uint32_t rearms = 0;         ///< kFailsafe -> kArmed
  std::uint32_t invalid_updates = 0;  ///< updates without valid state (any state)
};

class ArmingStateMachine {
 public:
  static constexpr std::uint64_t kArmAfterUs = 500'000;
  static constexpr std::uint64_t kStateTimeoutUs = 50'000;
  static constexpr std::uint64_t kRearmAfterUs = 1'000'000;
  /// 10 deg: a vehicle standing on its legs or hovering calmly.
  static constexpr float kLevelLimitRad = 0.17453293F;
  /// The mode machine's FlightModeConfig::still_speed_m_s default: a vehicle at rest.
  static constexpr float kStillSpeedLimit_m_s = 0.1F;

  /// Roll and pitch [rad] near level (non-finite is not level).
  static constexpr bool is_level(float roll_rad, float pitch_rad) {
    return roll_rad >= -kLevelLimitRad && roll_rad <= kLevelLimitRad && pitch_rad >= -kLevelLimitRad &&
           pitch_rad <= kLevelLimitRad;
  }

  /// The speed [m/s] within kStillSpeedLimit_m_s, the mode machine's pre-arm rule on the
  /// velocity's norm (compared squared; non-finite is not still).
  static constexpr bool is_still(float vx_m_s, float vy_m_s, float vz_m_s) {
    const float speed_squared = vx_m_s * vx_m_s + vy_m_s * vy_m_s + vz_m_s * vz_m_s;
    return speed_squared <= kStillSpeedLimit_m_s * kStillSpeedLimit_m_s;
  }

  /// One update; returns the state after it.
  ArmingState update(const ArmingInput& in) {
    // A receive time after now_us (a frame stamped by a preempting interrupt) is age 0.
    const std::uint64_t age_us = in.now_us > in.state_time_us ? in.now_us - in.state_time_us : 0U;
    const bool valid = in.has_state && age_us <= kStateTimeoutUs;
    if (!valid) ++counters_.invalid_updates;
    valid_run_.update(valid, in.now_us);
    at_rest_run_.update(valid && in.level && in.still, in.now_us);
    switch (state_) {
      case ArmingState::kDisarmed:
        if (valid_run_.lasted(in.now_us, kArmAfterUs)) {
          state_ = ArmingState::kArmed;
          ++counters_.arms;
        }
        break;
      case ArmingState::kArmed:
        if (!valid) {
          state_ = ArmingState::kFailsafe;
          ++counters_.failsafes;
        }
        break;
      case ArmingState::kFailsafe:
        if (at_rest_run_.lasted(in.now_us, kRearmAfterUs)) {
          state_ = ArmingState::kArmed;
          ++counters_.rearms;
        }
        break;
    }
    return state_;
  }

  ArmingState state() const { return state_; }
  const ArmingCounters& counters() const { return counters_; }

 private:
  /// Since when a condition has held without interruption.
  struct Run {
    bool holding = false;
    std::uint64_t since_us = 0;
    void update(bool holds, std::uint64_t now_us) {
      if (holds && !holding) since_us = now_us;
      holding = holds;
    }
    bool lasted(std::uint64_t now_us, std::uint64_t duration_us) const {
      return holding && now_us - since_us >= duration_us;
    }
  };

  ArmingState state_ = ArmingState::kDisarmed;
  Run valid_run_{};
  Run at_rest_run_{};
  ArmingCounters counters_{};
};

}  // namespace fc::app
