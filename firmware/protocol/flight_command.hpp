// ppcfc.FlightCommand (data type ID 20402, firmware/protocol/dsdl/ppcfc/20402.FlightCommand.uavcan):
// the ground station's commands to the mode machine, one classic single-frame transfer.
//
// Layout (DSDL v0 bit order, dsdl_bits.hpp): target_node_id uint7 at bit 0, kind uint4 at 7,
// reference uint3 at 11, position int14[3] at 14, 28, 42; tail byte in byte 7.
// Integer codes only: the protocol layer does not know the app's enums or metres' scalar
// type; firmware/app/flight_command_from_bus.hpp maps a decoded message to a FlightCommand.
// Header-only, constexpr, no heap; the receiver's state is one transfer ID and one time.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "firmware/protocol/can_frame.hpp"
#include "firmware/protocol/dronecan_id.hpp"
#include "firmware/protocol/dsdl_bits.hpp"
#include "firmware/protocol/tail_byte.hpp"

namespace fc::protocol {

/// Vendor range [20000, 21000), next to ppcfc.VehicleState (20400) and VehicleStateFD (20401).
inline constexpr std::uint16_t kFlightCommandDataTypeId = 20402;
/// The ground station: clear of the flight controller (10), the plant (20) and of 126/127,
/// which tools use for themselves by convention.
inline constexpr std::uint8_t kGroundStationNodeId = 100;
/// Below the state and the rotor commands: a command is not part of the 1 kHz loop.
inline constexpr std::uint8_t kFlightCommandPriority = 20;
inline constexpr std::uint8_t kFlightCommandDlc = 8;  ///< 56 bits = 7 bytes + tail byte
inline constexpr std::uint8_t kFlightCommandKindCount = 10;      ///< codes 0..9
inline constexpr std::uint8_t kFlightCommandReferenceCount = 5;  ///< codes 0..4
inline constexpr std::int32_t kFlightCommandPositionMaxCode = 8191;
inline constexpr std::int32_t kFlightCommandPositionInvalidCode = -8192;
/// 2^-8 m: +-31.996 m in int14, 3.9 mm steps.
inline constexpr double kFlightCommandPositionLsbM = 1.0 / 256.0;
/// The DroneCAN default transfer-ID timeout (2 s): the same ID from the same node within it
/// is a retransmission.
inline constexpr std::uint64_t kFlightCommandTransferIdTimeoutUs = 2'000'000;

/// The fields as codes (see the DSDL for their meaning).
struct FlightCommandMessage {
  std::uint8_t target_node_id = 0;
  std::uint8_t kind = 0;
  std::uint8_t reference = 0;
  std::array<std::int16_t, 3> position_code{};
};

/// Every field masked to its width (position codes clamped to -8192..8191), one frame.
constexpr CanFrame encode_flight_command(const FlightCommandMessage& m, std::uint8_t transfer_id,
                                         std::uint8_t source_node_id) {
  CanFrame f;
  f.id = make_message_id(kFlightCommandPriority, kFlightCommandDataTypeId, source_node_id);
  f.extended = true;
  f.dlc = kFlightCommandDlc;
  std::uint8_t* p = f.data.data();
  constexpr std::size_t kBytes = kFlightCommandDlc - 1U;
  dsdl_write_unsigned(p, kBytes, 0, m.target_node_id, 7);
  dsdl_write_unsigned(p, kBytes, 7, m.kind, 4);
  dsdl_write_unsigned(p, kBytes, 11, m.reference, 3);
  for (std::size_t i = 0; i < 3; ++i) {
    // int14 holds -8192..8191: beyond it, clamped (-8192 is the invalid code a receiver refuses).
    const std::int32_t c = m.position_code[i];
    const std::int32_t clamped = c > kFlightCommandPositionMaxCode      ? kFlightCommandPositionMaxCode
                                 : c < kFlightCommandPositionInvalidCode ? kFlightCommandPositionInvalidCode
                                                                         : c;
    dsdl_write_signed(p, kBytes, 14 + 14 * i, clamped, 14);
  }
  f.data[kBytes] = encode_tail_byte(TailByte{true, true, false, transfer_id});
  return f;
}

enum class FlightCommandDecodeStatus : std::uint8_t {
  kOk,
  kNotExtended,        ///< an 11-bit frame
  kUnknownId,          ///< not a message frame of data type 20402
  kUnknownSourceNode,  ///< a FlightCommand, but not from the ground station's node
  kWrongDlc,           ///< not 8 bytes
  kNotSingleFrame,     ///< tail byte not start = end = 1, toggle 0
  kNotForThisNode,     ///< target_node_id is another node
  kUnknownKind,        ///< kind code 10..15
  kUnknownReference,   ///< reference code 5..7
  kInvalidPosition,    ///< a position code of -8192
  kRetransmission,     ///< the last accepted transfer ID again, within the timeout
};
inline constexpr std::size_t kFlightCommandDecodeStatusCount = 11;

/// Decodes and counts every frame it is given (per status). Stateful only for the
/// retransmission check.
class FlightCommandReceiver {
 public:
  constexpr FlightCommandReceiver(std::uint8_t own_node_id, std::uint8_t ground_station_node_id)
      : own_node_id_(own_node_id), ground_station_node_id_(ground_station_node_id) {}

  /// True (and `out` set) for a command for this node; otherwise the reason is counted.
  constexpr bool accept(const CanFrame& frame, std::uint64_t receive_time_us, FlightCommandMessage& out) {
    const FlightCommandDecodeStatus status = decode(frame, receive_time_us, out);
    ++counts_[static_cast<std::size_t>(status)];
    last_status_ = status;
    return status == FlightCommandDecodeStatus::kOk;
  }

  constexpr std::uint32_t count(FlightCommandDecodeStatus s) const { return counts_[static_cast<std::size_t>(s)]; }
  constexpr FlightCommandDecodeStatus last_status() const { return last_status_; }

 private:
  constexpr FlightCommandDecodeStatus decode(const CanFrame& frame, std::uint64_t now_us, FlightCommandMessage& out) {
    using S = FlightCommandDecodeStatus;
    if (!frame.extended) return S::kNotExtended;
    const CanIdFields id = decode_can_id(frame.id);
    if (!id.fits_29_bits || id.service_not_message || id.data_type_id != kFlightCommandDataTypeId) {
      return S::kUnknownId;
    }
    if (id.source_node_id != ground_station_node_id_) return S::kUnknownSourceNode;
    if (frame.dlc != kFlightCommandDlc) return S::kWrongDlc;
    constexpr std::size_t kBytes = kFlightCommandDlc - 1U;
    const TailByte tail = decode_tail_byte(frame.data[kBytes]);
    if (!tail.start_of_transfer || !tail.end_of_transfer || tail.toggle) return S::kNotSingleFrame;
    const std::uint8_t* p = frame.data.data();
    FlightCommandMessage m;
    m.target_node_id = static_cast<std::uint8_t>(dsdl_read_unsigned(p, kBytes, 0, 7));
    m.kind = static_cast<std::uint8_t>(dsdl_read_unsigned(p, kBytes, 7, 4));
    m.reference = static_cast<std::uint8_t>(dsdl_read_unsigned(p, kBytes, 11, 3));
    if (m.target_node_id != own_node_id_) return S::kNotForThisNode;
    if (m.kind >= kFlightCommandKindCount) return S::kUnknownKind;
    if (m.reference >= kFlightCommandReferenceCount) return S::kUnknownReference;
    for (std::size_t i = 0; i < 3; ++i) {
      const std::int32_t c = dsdl_read_signed(p, kBytes, 14 + 14 * i, 14);
      if (c == kFlightCommandPositionInvalidCode) return S::kInvalidPosition;
      m.position_code[i] = static_cast<std::int16_t>(c);
    }
    const bool within_timeout = has_last_ && now_us >= last_time_us_ &&
                                now_us - last_time_us_ < kFlightCommandTransferIdTimeoutUs;
    if (within_timeout && tail.transfer_id == last_transfer_id_) return S::kRetransmission;
    has_last_ = true;
    last_transfer_id_ = tail.transfer_id;
    last_time_us_ = now_us;
    out = m;
    return S::kOk;
  }

  std::uint8_t own_node_id_;
  std::uint8_t ground_station_node_id_;
  bool has_last_ = false;
  std::uint8_t last_transfer_id_ = 0;
  std::uint64_t last_time_us_ = 0;
  std::array<std::uint32_t, kFlightCommandDecodeStatusCount> counts_{};
  FlightCommandDecodeStatus last_status_ = FlightCommandDecodeStatus::kOk;
};

/// The flight controller hears the ground station's commands (a second filter beside the state's).
inline constexpr AcceptanceFilter kFlightControllerCommandRxFilter =
    message_filter(kFlightCommandDataTypeId, kGroundStationNodeId);

}  // namespace fc::protocol
