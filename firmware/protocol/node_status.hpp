// uavcan.protocol.NodeStatus (standard data type 341): every DroneCAN node's heartbeat, one
// classic single-frame transfer, published at least once per second (MAX_BROADCASTING_PERIOD_MS
// = 1000, at most every MIN_BROADCASTING_PERIOD_MS = 2 ms). A monitor takes a node as gone
// after OFFLINE_TIMEOUT_MS = 3000 without one.
//
// Layout (DSDL v0 bit order, dsdl_bits.hpp): uint32 uptime_sec at bit 0, uint2 health at 32,
// uint3 mode at 34, uint3 sub_mode at 37, uint16 vendor_specific_status_code at 40; 56 bits
// = 7 bytes, tail byte in byte 7. What this project puts in the vendor code:
// firmware/app/flight_status_code.hpp. Header-only, constexpr, no heap.
#pragma once

#include <cstddef>
#include <cstdint>

#include "firmware/protocol/can_frame.hpp"
#include "firmware/protocol/dronecan_id.hpp"
#include "firmware/protocol/dsdl_bits.hpp"
#include "firmware/protocol/tail_byte.hpp"

namespace fc::protocol {

inline constexpr std::uint16_t kNodeStatusDataTypeId = 341;
/// Below the control loop's messages (8, 16) and the commands (20): a heartbeat can wait.
inline constexpr std::uint8_t kNodeStatusPriority = 24;
inline constexpr std::uint8_t kNodeStatusDlc = 8;
inline constexpr std::uint64_t kNodeStatusPeriodUs = 1'000'000;

enum class NodeHealth : std::uint8_t { kOk = 0, kWarning = 1, kError = 2, kCritical = 3 };
enum class NodeMode : std::uint8_t {
  kOperational = 0,
  kInitialization = 1,
  kMaintenance = 2,
  kSoftwareUpdate = 3,
  kOffline = 7,
};

struct NodeStatusMessage {
  std::uint32_t uptime_s = 0;
  NodeHealth health = NodeHealth::kOk;
  NodeMode mode = NodeMode::kOperational;
  std::uint8_t sub_mode = 0;  ///< 0..7
  std::uint16_t vendor_specific_status_code = 0;
};

constexpr CanFrame encode_node_status(const NodeStatusMessage& m, std::uint8_t transfer_id, std::uint8_t source_node_id) {
  CanFrame f;
  f.id = make_message_id(kNodeStatusPriority, kNodeStatusDataTypeId, source_node_id);
  f.extended = true;
  f.dlc = kNodeStatusDlc;
  std::uint8_t* p = f.data.data();
  constexpr std::size_t kBytes = kNodeStatusDlc - 1U;
  dsdl_write_unsigned(p, kBytes, 0, m.uptime_s, 32);
  dsdl_write_unsigned(p, kBytes, 32, static_cast<std::uint32_t>(m.health), 2);
  dsdl_write_unsigned(p, kBytes, 34, static_cast<std::uint32_t>(m.mode), 3);
  dsdl_write_unsigned(p, kBytes, 37, m.sub_mode, 3);
  dsdl_write_unsigned(p, kBytes, 40, m.vendor_specific_status_code, 16);
  f.data[kBytes] = encode_tail_byte(TailByte{true, true, false, transfer_id});
  return f;
}

/// A NodeStatus from `source_node_id` (0: any node), single frame, 8 bytes; false otherwise.
constexpr bool decode_node_status(const CanFrame& f, std::uint8_t source_node_id, NodeStatusMessage& out,
                                  std::uint8_t* from_node = nullptr) {
  if (!f.extended || f.dlc != kNodeStatusDlc) return false;
  const CanIdFields id = decode_can_id(f.id);
  if (!id.fits_29_bits || id.service_not_message || id.data_type_id != kNodeStatusDataTypeId) return false;
  if (source_node_id != 0 && id.source_node_id != source_node_id) return false;
  constexpr std::size_t kBytes = kNodeStatusDlc - 1U;
  const TailByte tail = decode_tail_byte(f.data[kBytes]);
  if (!tail.start_of_transfer || !tail.end_of_transfer || tail.toggle) return false;
  const std::uint8_t* p = f.data.data();
  out.uptime_s = static_cast<std::uint32_t>(dsdl_read_unsigned(p, kBytes, 0, 32));
  out.health = static_cast<NodeHealth>(dsdl_read_unsigned(p, kBytes, 32, 2));
  out.mode = static_cast<NodeMode>(dsdl_read_unsigned(p, kBytes, 34, 3));
  out.sub_mode = static_cast<std::uint8_t>(dsdl_read_unsigned(p, kBytes, 37, 3));
  out.vendor_specific_status_code = static_cast<std::uint16_t>(dsdl_read_unsigned(p, kBytes, 40, 16));
  if (from_node != nullptr) *from_node = id.source_node_id;
  return true;
}

/// What a ground tool hears from one node: its NodeStatus, at any priority.
constexpr AcceptanceFilter node_status_filter(std::uint8_t source_node_id) {
  return message_filter(kNodeStatusDataTypeId, source_node_id);
}

}  // namespace fc::protocol
