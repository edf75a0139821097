// What the flight controller says about its modes in uavcan.protocol.NodeStatus
// (firmware/protocol/node_status.hpp): the 16-bit vendor-specific status code and the
// health, so that any DroneCAN monitor shows the node and a ground tool reads the mode and
// the answer to its last command from the heartbeat alone.
//
// vendor_specific_status_code:
//   bits 0..3   FlightMode (0 disarmed .. 7 failsafe-descent)
//   bits 4..7   CommandKind of the last command judged (0: none yet)
//   bits 8..12  CommandResult of that command (0 accepted, 3 state-stale, ..., 18
//               esc-errors-rising; flight_mode.hpp)
//   bits 13..15 answer count mod 8: a new value means a new answer (the node also sends a
//               NodeStatus at once after each command it judges, besides the 1 Hz ones)
// health: OK, WARNING in failsafe-hold (link lost), ERROR in failsafe-descent (state lost).
#pragma once

#include <cstdint>

#include "firmware/app/flight_mode.hpp"
#include "firmware/protocol/node_status.hpp"

namespace fc::app {

struct FlightStatusCode {
  FlightMode mode = FlightMode::kDisarmed;
  CommandKind last_command = CommandKind::kNone;
  CommandResult last_result = CommandResult::kNoCommand;
  std::uint8_t answer_count = 0;  ///< mod 8
};

static_assert(kFlightModeCount <= 16 && kCommandKindCount <= 16 && kCommandResultCount <= 32);

constexpr std::uint16_t pack_flight_status(const FlightStatusCode& s) {
  return static_cast<std::uint16_t>((static_cast<unsigned>(s.mode) & 0xFU) |
                                    ((static_cast<unsigned>(s.last_command) & 0xFU) << 4U) |
                                    ((static_cast<unsigned>(s.last_result) & 0x1FU) << 8U) |
                                    ((static_cast<unsigned>(s.answer_count) & 0x7U) << 13U));
}

/// False when a field holds a code outside its enum (not this node's format).
constexpr bool unpack_flight_status(std::uint16_t code, FlightStatusCode& out) {
  const unsigned mode = code & 0xFU;
  const unsigned kind = (code >> 4U) & 0xFU;
  const unsigned result = (code >> 8U) & 0x1FU;
  if (mode >= kFlightModeCount || kind >= kCommandKindCount || result >= kCommandResultCount) return false;
  out.mode = static_cast<FlightMode>(mode);
  out.last_command = static_cast<CommandKind>(kind);
  out.last_result = static_cast<CommandResult>(result);
  out.answer_count = static_cast<std::uint8_t>((code >> 13U) & 0x7U);
  return true;
}

constexpr protocol::NodeHealth node_health_of(FlightMode mode) {
  return mode == FlightMode::kFailsafeDescent ? protocol::NodeHealth::kError
         : mode == FlightMode::kFailsafeHold  ? protocol::NodeHealth::kWarning
                                              : protocol::NodeHealth::kOk;
}

/// A command was judged: its kind and answer, and the answer count advanced (mod 8).
constexpr void note_answer(FlightStatusCode& s, CommandKind kind, CommandResult result) {
  s.last_command = kind;
  s.last_result = result;
  s.answer_count = static_cast<std::uint8_t>((s.answer_count + 1U) & 7U);
}

/// The NodeStatus of a flight controller node: `uptime_us` since its boot (or restart), the
/// health of its mode, operational, the status code above.
constexpr protocol::NodeStatusMessage flight_node_status(const FlightStatusCode& s, std::uint64_t uptime_us) {
  protocol::NodeStatusMessage m;
  m.uptime_s = static_cast<std::uint32_t>(uptime_us / 1'000'000U);
  m.health = node_health_of(s.mode);
  m.mode = protocol::NodeMode::kOperational;
  m.vendor_specific_status_code = pack_flight_status(s);
  return m;
}

/// When a flight controller node sends its NodeStatus, on its tick clock: at its first tick,
/// then every kNodeStatusPeriodUs (after a gap in the clock: a period after the tick that ends
/// it), and besides at once with each answer to a command (not moving the 1 Hz schedule).
class NodeStatusSchedule {
 public:
  /// Whether to send one at this tick.
  constexpr bool send_now(std::uint64_t now_us, bool answered) {
    const bool due = !started_ || now_us >= next_us_;
    if (!due) return answered;
    next_us_ = (started_ ? next_us_ : now_us) + protocol::kNodeStatusPeriodUs;
    if (next_us_ <= now_us) next_us_ = now_us + protocol::kNodeStatusPeriodUs;
    started_ = true;
    return true;
  }
  /// A restarted node sends on its next tick.
  constexpr void restart() { started_ = false; }

 private:
  bool started_ = false;
  std::uint64_t next_us_ = 0;
};

}  // namespace fc::app
