// The flight modes, the commands that move between them and the reasons a command is
// refused: plain enums and one command struct, shared by the mode machine
// (flight_mode_machine.hpp), its tests, and whatever carries commands (the bus decoder).
// The diagram and the full transition table: firmware/app/README.md.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string_view>

#include "firmware/guidance/reference_kind.hpp"
#include "firmware/math/linear_algebra.hpp"

namespace fc::app {

enum class FlightMode : std::uint8_t {
  kDisarmed,         ///< rotors stopped; only an arm command leaves it
  kArmed,            ///< on the ground, rotors at idle, waiting for takeoff
  kTakeoff,          ///< closed loop, climbing rest-to-rest to the takeoff point
  kHover,            ///< closed loop, holding the hover point
  kTrajectory,       ///< closed loop, flying a reference (a go-to segment or a guidance reference)
  kLand,             ///< closed loop, descending until touchdown is confirmed
  kFailsafeHold,     ///< ground-station link lost: holding the point, then landing
  kFailsafeDescent,  ///< state stale or invalid: open-loop level descent, then rotors stopped;
                     ///< position lost with the IMU healthy: attitude-held descent to touchdown
};

inline constexpr std::size_t kFlightModeCount = 8;

constexpr std::string_view flight_mode_name(FlightMode mode) {
  switch (mode) {
    case FlightMode::kDisarmed: return "disarmed";
    case FlightMode::kArmed: return "armed";
    case FlightMode::kTakeoff: return "takeoff";
    case FlightMode::kHover: return "hover";
    case FlightMode::kTrajectory: return "trajectory";
    case FlightMode::kLand: return "land";
    case FlightMode::kFailsafeHold: return "failsafe-hold";
    case FlightMode::kFailsafeDescent: return "failsafe-descent";
  }
  return "unknown";
}

/// What the rotors are given on a tick.
enum class RotorDrive : std::uint8_t {
  kStopped,     ///< 0 rad/s on every rotor
  kIdle,        ///< every rotor at the configured idle speed (armed on the ground)
  kClosedLoop,  ///< the flight controller tracks FlightModeOutput::reference
  kOpenLoop,    ///< FlightModeOutput::open_loop_command (the failsafe descent), no controller
  kAttitudeHeld,  ///< the controller's attitude loop alone flies FlightModeOutput::attitude_setpoint
                  ///< (the pose-loss descent, pose_loss_descent.hpp); no position loop
};

enum class CommandKind : std::uint8_t {
  kNone,            ///< no command this tick
  kArm,
  kDisarm,          ///< accepted on the ground only (armed idle); in the air use land or kill
  kKill,            ///< rotors stopped this tick, from every mode, never refused
  kTakeoff,         ///< climb by `height_m` above the arming point
  kHold,            ///< hover where the reference is now (ends a running trajectory)
  kGoTo,            ///< fly rest-to-rest to `position_m` (absolute), then hover there
  kStartReference,  ///< start `reference` (a guidance kind) from the hover point
  kLand,
  /// Disarmed only (rotors stopped): the operator has read the boot's fault record and seen its watchdog reset
  /// (appended after kLand: the codes on the bus stay those of the earlier releases). Clears the
  /// pre-arm refusals kFaultRecordUnread and kWatchdogResetUnacknowledged until the next fault.
  kAcknowledgeBootFaults,
};

inline constexpr std::size_t kCommandKindCount = 10;

constexpr std::string_view command_kind_name(CommandKind kind) {
  switch (kind) {
    case CommandKind::kNone: return "none";
    case CommandKind::kArm: return "arm";
    case CommandKind::kDisarm: return "disarm";
    case CommandKind::kKill: return "kill";
    case CommandKind::kTakeoff: return "takeoff";
    case CommandKind::kHold: return "hold";
    case CommandKind::kGoTo: return "goto";
    case CommandKind::kStartReference: return "start-reference";
    case CommandKind::kLand: return "land";
    case CommandKind::kAcknowledgeBootFaults: return "acknowledge-faults";
  }
  return "unknown";
}

/// One command. Fields a kind does not use are ignored (and not checked).
template <typename T>
struct FlightCommand {
  CommandKind kind = CommandKind::kNone;
  T height_m = T(0);                           ///< kTakeoff: > 0, up from the arming point
  Vec3<T> position_m = Vec3<T>::Zero();        ///< kGoTo: the target (inertial frame, z down)
  ReferenceKind reference = ReferenceKind::kHover;  ///< kStartReference
};

/// The answer to a command. kAccepted or the first check that failed, in this order for an
/// arm command (the pre-arm checks): mode, state, attitude, motion, boot health, parameters,
/// ESCs reporting, ESC errors (the last appended after kUnknownCommand: the codes on the bus,
/// flight_status_code.hpp, stay those of the earlier releases).
enum class CommandResult : std::uint8_t {
  kAccepted,
  kNoCommand,                    ///< kNone: nothing was asked (not counted as a refusal)
  kWrongMode,                    ///< not allowed in the current mode (table in README.md)
  kStateStale,                   ///< no state sample, or the newest older than the timeout
  kStateImplausible,             ///< non-finite or beyond the controller's plausibility bounds
  kNotLevel,                     ///< roll or pitch beyond the level limit
  kNotStill,                     ///< speed or body rate beyond the stillness limits
  kFaultRecordUnread,            ///< the previous run's fault record was not read
  kCrystalNotRunning,            ///< the clock fell back from the crystal (HSE) to the RC oscillator
  kWatchdogResetUnacknowledged,  ///< a watchdog reset happened since the last acknowledge
  kParametersInvalid,            ///< the flight parameters did not configure
  kEscsNotReporting,             ///< not every ESC has reported within its timeout
  kBadArgument,                  ///< a non-finite or out-of-range field (height, target, kind)
  kNotSettled,                   ///< not within the arrival tolerance of the hover point, at rest
  kReferenceRefused,             ///< the guidance reference refused its parameters
  kNotRelative,                  ///< paper-helix starts at its own point, not at the vehicle
  kBeyondAuthority,              ///< its peak acceleration exceeds the tilt/lift authority share
  kUnknownCommand,               ///< a kind outside CommandKind (a corrupted byte)
  kEscErrorsRising,              ///< an ESC's error count rose within the monitor's window
};

inline constexpr std::size_t kCommandResultCount = 19;

constexpr std::string_view command_result_name(CommandResult result) {
  switch (result) {
    case CommandResult::kAccepted: return "accepted";
    case CommandResult::kNoCommand: return "no-command";
    case CommandResult::kWrongMode: return "wrong-mode";
    case CommandResult::kStateStale: return "state-stale";
    case CommandResult::kStateImplausible: return "state-implausible";
    case CommandResult::kNotLevel: return "not-level";
    case CommandResult::kNotStill: return "not-still";
    case CommandResult::kFaultRecordUnread: return "fault-record-unread";
    case CommandResult::kCrystalNotRunning: return "crystal-not-running";
    case CommandResult::kWatchdogResetUnacknowledged: return "watchdog-reset-unacknowledged";
    case CommandResult::kParametersInvalid: return "parameters-invalid";
    case CommandResult::kEscsNotReporting: return "escs-not-reporting";
    case CommandResult::kBadArgument: return "bad-argument";
    case CommandResult::kNotSettled: return "not-settled";
    case CommandResult::kReferenceRefused: return "reference-refused";
    case CommandResult::kNotRelative: return "not-relative";
    case CommandResult::kBeyondAuthority: return "beyond-authority";
    case CommandResult::kUnknownCommand: return "unknown-command";
    case CommandResult::kEscErrorsRising: return "esc-errors-rising";
  }
  return "unknown";
}

/// Why the machine left a mode without a command (counted per cause).
enum class AutoTransition : std::uint8_t {
  kIdleTimeout,         ///< armed on the ground without a takeoff for idle_disarm_after_s: disarmed
  kTakeoffComplete,     ///< takeoff -> hover
  kPathComplete,        ///< a go-to or waypoint reference reached its end -> hover
  kTouchdown,           ///< land, or the pose-loss descent, -> disarmed
  kStateLost,           ///< a flying mode -> failsafe-descent (armed idle -> disarmed)
  kLinkLost,            ///< takeoff/hover/trajectory -> failsafe-hold (armed idle -> disarmed)
  kLinkRegained,        ///< failsafe-hold -> hover
  kHoldTimeout,         ///< failsafe-hold -> land
  kStateRecovered,      ///< failsafe-descent -> land (state fresh again for state_recovery_s)
  kDescentComplete,     ///< failsafe-descent -> disarmed (rotors stopped)
  kPoseLost,            ///< a flying mode -> failsafe-descent, attitude held (position dead-reckoned too long)
};

inline constexpr std::size_t kAutoTransitionCount = 11;

}  // namespace fc::app
