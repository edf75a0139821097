// A decoded ppcfc.FlightCommand (firmware/protocol/flight_command.hpp) as the mode machine's
// FlightCommand. The bus codes are the enums' values; the static_asserts keep them so.
// The receiver has already refused unknown kinds, references and invalid positions; the
// machine checks the rest (mode, ranges, authority) and answers with a CommandResult.
#pragma once

#include "firmware/app/flight_mode.hpp"
#include "firmware/math/scalar_math.hpp"
#include "firmware/protocol/flight_command.hpp"

namespace fc::app {

static_assert(protocol::kFlightCommandKindCount == kCommandKindCount);
static_assert(static_cast<int>(CommandKind::kArm) == 1 && static_cast<int>(CommandKind::kDisarm) == 2 &&
              static_cast<int>(CommandKind::kKill) == 3 && static_cast<int>(CommandKind::kTakeoff) == 4 &&
              static_cast<int>(CommandKind::kHold) == 5 && static_cast<int>(CommandKind::kGoTo) == 6 &&
              static_cast<int>(CommandKind::kStartReference) == 7 && static_cast<int>(CommandKind::kLand) == 8 &&
              static_cast<int>(CommandKind::kAcknowledgeBootFaults) == 9);
static_assert(protocol::kFlightCommandReferenceCount == kReferenceKindCount);
static_assert(static_cast<int>(ReferenceKind::kPaperHelix) == 0 && static_cast<int>(ReferenceKind::kHelix) == 1 &&
              static_cast<int>(ReferenceKind::kLemniscate) == 2 && static_cast<int>(ReferenceKind::kHover) == 3 &&
              static_cast<int>(ReferenceKind::kWaypoints) == 4);

template <typename T>
FlightCommand<T> to_flight_command(const protocol::FlightCommandMessage& m) {
  FlightCommand<T> c;
  c.kind = static_cast<CommandKind>(m.kind);
  c.reference = static_cast<ReferenceKind>(m.reference);
  const T lsb_m = T(protocol::kFlightCommandPositionLsbM);
  c.position_m = Vec3<T>(T(m.position_code[0]) * lsb_m, T(m.position_code[1]) * lsb_m, T(m.position_code[2]) * lsb_m);
  c.height_m = -c.position_m.z();
  return c;
}

/// The codes for a command (the ground tool's side): positions rounded to the 2^-8 m grid; a
/// non-finite one or one beyond +-8191 codes is sent as the invalid code, so the receiver
/// refuses the command (kInvalidPosition) instead of flying somewhere else. The height of a
/// takeoff goes into z as -height.
template <typename T>
protocol::FlightCommandMessage to_flight_command_message(const FlightCommand<T>& c, std::uint8_t target_node_id) {
  protocol::FlightCommandMessage m;
  m.target_node_id = target_node_id;
  m.kind = static_cast<std::uint8_t>(c.kind);
  m.reference = c.kind == CommandKind::kStartReference ? static_cast<std::uint8_t>(c.reference) : 0U;
  Vec3<T> p = c.position_m;
  if (c.kind == CommandKind::kTakeoff) p = Vec3<T>(T(0), T(0), -c.height_m);
  const T max_code = T(protocol::kFlightCommandPositionMaxCode);
  for (int i = 0; i < 3; ++i) {
    const T code = p[i] / T(protocol::kFlightCommandPositionLsbM);
    // Round half away from zero (the facade has floor, no lround).
    const T rounded = code >= T(0) ? math::floor(code + T(0.5)) : -math::floor(-code + T(0.5));
    const bool representable = math::is_finite(rounded) && math::abs(rounded) <= max_code;
    m.position_code[static_cast<std::size_t>(i)] =
        representable ? static_cast<std::int16_t>(rounded)
                      : static_cast<std::int16_t>(protocol::kFlightCommandPositionInvalidCode);
  }
  return m;
}

}  // namespace fc::app
