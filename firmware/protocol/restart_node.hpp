// uavcan.protocol.RestartNode (standard service type 5, signature 0x569E05394A3017F0):
//   request:  uint40 magic_number   (MAGIC_NUMBER = 0xACCE551B1E; any other value: refused)
//   response: bool ok
// Both single frames (5 bytes + tail, 1 byte + tail): no transfer CRC, so the signature never
// enters a frame. The response carries the request's priority and transfer ID (service
// frame ID: service_transfer.hpp). What fc_node does with it: firmware/app/restart_node_policy.hpp.
// Header-only, constexpr, no heap.
#pragma once

#include <cstdint>

#include "firmware/protocol/can_frame.hpp"
#include "firmware/protocol/dsdl_bits.hpp"
#include "firmware/protocol/service_transfer.hpp"
#include "firmware/protocol/tail_byte.hpp"

namespace fc::protocol {

inline constexpr std::uint8_t kRestartNodeServiceId = 5;
inline constexpr std::uint64_t kRestartNodeSignature = 0x569E05394A3017F0ULL;
inline constexpr std::uint64_t kRestartNodeMagic = 0xACCE551B1EULL;
inline constexpr std::uint8_t kRestartNodeRequestDlc = 6;
inline constexpr std::uint8_t kRestartNodeResponseDlc = 2;
/// A ground tool's request: as its parameter requests (low priority: never in the loop's way).
inline constexpr std::uint8_t kRestartNodePriority = 30;

constexpr CanFrame encode_restart_node_request(std::uint64_t magic, std::uint8_t destination, std::uint8_t transfer_id,
                                               std::uint8_t source, std::uint8_t priority = kRestartNodePriority) {
  CanFrame f;
  f.id = make_service_id(ServiceId{priority, kRestartNodeServiceId, true, destination, source});
  f.extended = true;
  f.dlc = kRestartNodeRequestDlc;
  dsdl_write_unsigned(f.data.data(), 5, 0, static_cast<std::uint32_t>(magic & 0xFFFFFFFFU), 32);
  dsdl_write_unsigned(f.data.data(), 5, 32, static_cast<std::uint32_t>((magic >> 32U) & 0xFFU), 8);
  f.data[5] = encode_tail_byte(TailByte{true, true, false, transfer_id});
  return f;
}

enum class RestartRequestDecode : std::uint8_t {
  kOk,
  kNotRestartRequest,  ///< another frame (not a service request of type 5 to this node): not ours
  kMalformed,          ///< type 5 to this node, but not one single frame of 5 bytes (or anonymous)
};

struct RestartNodeRequest {
  ServiceId id{};
  std::uint8_t transfer_id = 0;
  std::uint64_t magic = 0;
};

constexpr RestartRequestDecode decode_restart_node_request(const CanFrame& f, std::uint8_t own_node,
                                                           RestartNodeRequest& out) {
  ServiceId id{};
  if (!f.extended || !decode_service_id(f.id, id) || !id.request || id.service_type_id != kRestartNodeServiceId ||
      id.destination_node_id != own_node) {
    return RestartRequestDecode::kNotRestartRequest;
  }
  if (f.dlc != kRestartNodeRequestDlc || id.source_node_id == 0U) return RestartRequestDecode::kMalformed;
  const TailByte tail = decode_tail_byte(f.data[kRestartNodeRequestDlc - 1U]);
  if (!tail.start_of_transfer || !tail.end_of_transfer || tail.toggle) return RestartRequestDecode::kMalformed;
  out.id = id;
  out.transfer_id = tail.transfer_id;
  out.magic = static_cast<std::uint64_t>(dsdl_read_unsigned(f.data.data(), 5, 0, 32)) |
              (static_cast<std::uint64_t>(dsdl_read_unsigned(f.data.data(), 5, 32, 8)) << 32U);
  return RestartRequestDecode::kOk;
}

/// The answer to `request`, from `own_node`.
constexpr CanFrame encode_restart_node_response(const RestartNodeRequest& request, std::uint8_t own_node, bool ok) {
  CanFrame f;
  f.id = make_service_id(
      ServiceId{request.id.priority, kRestartNodeServiceId, false, request.id.source_node_id, own_node});
  f.extended = true;
  f.dlc = kRestartNodeResponseDlc;
  f.data[0] = ok ? 0x80U : 0x00U;  // bool: the first stream bit is the byte's most significant
  f.data[1] = encode_tail_byte(TailByte{true, true, false, request.transfer_id});
  return f;
}

/// A RestartNode response from `node` to `to`: true with `ok` and its transfer ID.
constexpr bool decode_restart_node_response(const CanFrame& f, std::uint8_t node, std::uint8_t to, bool& ok,
                                            std::uint8_t& transfer_id) {
  ServiceId id{};
  if (!f.extended || !decode_service_id(f.id, id) || id.request || id.service_type_id != kRestartNodeServiceId ||
      id.source_node_id != node || id.destination_node_id != to || f.dlc != kRestartNodeResponseDlc) {
    return false;
  }
  const TailByte tail = decode_tail_byte(f.data[1]);
  if (!tail.start_of_transfer || !tail.end_of_transfer || tail.toggle) return false;
  ok = (f.data[0] & 0x80U) != 0U;
  transfer_id = tail.transfer_id;
  return true;
}

}  // namespace fc::protocol
