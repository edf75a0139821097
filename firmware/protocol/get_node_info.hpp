// uavcan.protocol.GetNodeInfo (standard service type 1, signature 0xEE468A8121C46A9E): a
// monitor's request (empty) and the node's response, a multi-frame service transfer:
//   NodeStatus status (7 bytes, node_status.hpp)
//   SoftwareVersion: uint8 major, uint8 minor, uint8 optional_field_flags (1: vcs_commit,
//     2: image_crc), uint32 vcs_commit, uint64 image_crc                      (15 bytes)
//   HardwareVersion: uint8 major, uint8 minor, uint8[16] unique_id,
//     uint8[<=255] certificate_of_authenticity (8-bit length, not the last field) (19 bytes here)
//   uint8[<=80] name (the last field: no length, it runs to the end)
// Service frame ID (DroneCAN 4.1): priority 28..24, service type 23..16, request 15,
// destination 14..8, service-not-message 7 (= 1), source 6..0. Multi-frame: the transfer CRC
// (transfer_crc.hpp, over the signature then the payload) little-endian first, then 7 data
// bytes per frame with the tail byte's toggle alternating (service_transfer.hpp's encoder).
// One payload encoder (get_node_info_payload) for both who answer: fc_node (frames from
// encode_get_node_info_response) and ParameterService (its own service transfer, the
// request's priority). Header-only, no heap.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "firmware/protocol/can_frame.hpp"
#include "firmware/protocol/dronecan_id.hpp"
#include "firmware/protocol/node_status.hpp"
#include "firmware/protocol/service_transfer.hpp"
#include "firmware/protocol/tail_byte.hpp"
#include "firmware/protocol/transfer_crc.hpp"

namespace fc::protocol {

inline constexpr std::uint8_t kGetNodeInfoServiceId = 1;
inline constexpr std::uint64_t kGetNodeInfoSignature = 0xEE468A8121C46A9EULL;
inline constexpr std::uint8_t kGetNodeInfoPriority = 30;  // a monitor's query: lowest but one
inline constexpr std::size_t kNodeNameMaxLength = 80;
inline constexpr std::size_t kGetNodeInfoMaxPayload = 7 + 15 + 19 + kNodeNameMaxLength;
/// What the payload encoder produces at most: no certificate, an 80-byte name (121 bytes).
inline constexpr std::size_t kGetNodeInfoResponseMaxBytes = kGetNodeInfoMaxPayload;
inline constexpr std::size_t kGetNodeInfoMaxFrames = transfer_frame_count(kGetNodeInfoMaxPayload);

struct NodeInfo {
  NodeStatusMessage status{};
  std::uint8_t software_major = 0, software_minor = 0;
  bool has_vcs_commit = false;
  std::uint32_t vcs_commit = 0;
  std::uint8_t hardware_major = 0, hardware_minor = 0;
  std::array<std::uint8_t, 16> unique_id{};
  std::array<char, kNodeNameMaxLength> name{};
  std::size_t name_length = 0;
};

/// The name (truncated beyond 80 bytes).
constexpr void set_node_name(NodeInfo& info, std::string_view name) {
  info.name_length = name.size() < kNodeNameMaxLength ? name.size() : kNodeNameMaxLength;
  for (std::size_t i = 0; i < info.name_length; ++i) info.name[i] = name[i];
}

constexpr std::uint32_t make_service_id(std::uint8_t priority, std::uint8_t service_type, bool request,
                                        std::uint8_t destination, std::uint8_t source) {
  return make_service_id(ServiceId{priority, service_type, request, destination, source});
}

/// Service frames of one type to (request) or from (response) one node, any priority.
constexpr AcceptanceFilter service_filter(std::uint8_t service_type, bool request, std::uint8_t destination) {
  return AcceptanceFilter{make_service_id(0, service_type, request, destination, 0), 0x00FFFF80U};
}

/// The request: empty payload, one frame (the tail byte only).
constexpr CanFrame encode_get_node_info_request(std::uint8_t destination, std::uint8_t transfer_id, std::uint8_t source) {
  CanFrame f;
  f.id = make_service_id(kGetNodeInfoPriority, kGetNodeInfoServiceId, true, destination, source);
  f.extended = true;
  f.dlc = 1;
  f.data[0] = encode_tail_byte(TailByte{true, true, false, transfer_id});
  return f;
}

/// A GetNodeInfo request for `own_node`: true, with who asked and the transfer ID to answer with.
constexpr bool is_get_node_info_request(const CanFrame& f, std::uint8_t own_node, std::uint8_t& requester,
                                        std::uint8_t& transfer_id) {
  if (!f.extended || f.dlc < 1 || (f.id & ~kCanIdMask29) != 0U) return false;
  if (((f.id >> 7) & 1U) == 0U || ((f.id >> 15) & 1U) == 0U) return false;  // a message, or a response
  if (((f.id >> 16) & 0xFFU) != kGetNodeInfoServiceId || ((f.id >> 8) & 0x7FU) != own_node) return false;
  const TailByte tail = decode_tail_byte(f.data[f.dlc - 1U]);
  if (!tail.start_of_transfer || !tail.end_of_transfer) return false;
  requester = static_cast<std::uint8_t>(f.id & 0x7FU);
  transfer_id = tail.transfer_id;
  return requester != 0;
}

/// The response payload's bytes (out holds kGetNodeInfoMaxPayload); returns its length.
constexpr std::size_t get_node_info_payload(const NodeInfo& info, std::uint8_t* out) {
  const CanFrame status = encode_node_status(info.status, 0, 1);
  std::size_t n = 0;
  for (std::size_t i = 0; i < 7; ++i) out[n++] = status.data[i];
  out[n++] = info.software_major;
  out[n++] = info.software_minor;
  out[n++] = info.has_vcs_commit ? 1U : 0U;
  for (int s = 0; s < 32; s += 8) out[n++] = static_cast<std::uint8_t>(info.vcs_commit >> s);
  for (int i = 0; i < 8; ++i) out[n++] = 0;  // image_crc: not set (flag bit 1 clear)
  out[n++] = info.hardware_major;
  out[n++] = info.hardware_minor;
  for (std::uint8_t b : info.unique_id) out[n++] = b;
  out[n++] = 0;  // certificate_of_authenticity: none
  const std::size_t name_length = info.name_length < kNodeNameMaxLength ? info.name_length : kNodeNameMaxLength;
  for (std::size_t i = 0; i < name_length; ++i) out[n++] = static_cast<std::uint8_t>(info.name[i]);
  return n;
}

/// The payload into a buffer of `capacity` bytes; returns its length, 0 when it does not fit.
constexpr std::size_t encode_get_node_info_response(const NodeInfo& info, std::uint8_t* out, std::size_t capacity) {
  const std::size_t name_length = info.name_length < kNodeNameMaxLength ? info.name_length : kNodeNameMaxLength;
  if (capacity < kGetNodeInfoMaxPayload - kNodeNameMaxLength + name_length) return 0;
  return get_node_info_payload(info, out);
}

/// The response's frames (at most kGetNodeInfoMaxFrames); returns how many.
constexpr std::size_t encode_get_node_info_response(const NodeInfo& info, std::uint8_t destination,
                                                    std::uint8_t transfer_id, std::uint8_t source, CanFrame* frames) {
  std::array<std::uint8_t, kGetNodeInfoMaxPayload> payload{};
  const std::size_t n = get_node_info_payload(info, payload.data());
  std::array<CanFrame, kGetNodeInfoMaxFrames> out{};
  const std::size_t count =
      encode_transfer(make_service_id(kGetNodeInfoPriority, kGetNodeInfoServiceId, false, destination, source),
                      kGetNodeInfoSignature, payload.data(), n, transfer_id, out);
  for (std::size_t i = 0; i < count; ++i) frames[i] = out[i];
  return count;
}

/// Reassembles one response (frames in order, from one node); kDone once the CRC checked.
class GetNodeInfoResponseReader {
 public:
  enum class Result : std::uint8_t { kMore, kDone, kBad };

  constexpr Result accept(const CanFrame& f) {
    if (f.dlc < 1) return Result::kBad;
    const TailByte tail = decode_tail_byte(f.data[f.dlc - 1U]);
    if (tail.start_of_transfer) {
      length_ = 0;
      toggle_ = false;
      started_ = true;
    }
    if (!started_ || tail.toggle != toggle_) return fail();
    const std::size_t chunk = f.dlc - 1U;
    if (length_ + chunk > stream_.size()) return fail();
    for (std::size_t i = 0; i < chunk; ++i) stream_[length_++] = f.data[i];
    toggle_ = !toggle_;
    if (!tail.end_of_transfer) return Result::kMore;
    started_ = false;
    if (length_ < 2 + 41) return Result::kBad;
    TransferCrc crc;
    crc.add_signature(kGetNodeInfoSignature);
    crc.add(stream_.data() + 2, length_ - 2);
    if (crc.value() != static_cast<std::uint16_t>(stream_[0] | (stream_[1] << 8U))) return Result::kBad;
    return Result::kDone;
  }

  /// The decoded response (after kDone).
  NodeInfo info() const {
    NodeInfo out;
    const std::uint8_t* p = stream_.data() + 2;
    CanFrame status;
    status.extended = true;
    status.dlc = kNodeStatusDlc;
    status.id = make_message_id(0, kNodeStatusDataTypeId, 1);
    for (std::size_t i = 0; i < 7; ++i) status.data[i] = p[i];
    status.data[7] = encode_tail_byte(TailByte{true, true, false, 0});
    decode_node_status(status, 0, out.status);
    out.software_major = p[7];
    out.software_minor = p[8];
    out.has_vcs_commit = (p[9] & 1U) != 0U;
    out.vcs_commit = static_cast<std::uint32_t>(p[10]) | (static_cast<std::uint32_t>(p[11]) << 8U) |
                     (static_cast<std::uint32_t>(p[12]) << 16U) | (static_cast<std::uint32_t>(p[13]) << 24U);
    out.hardware_major = p[22];
    out.hardware_minor = p[23];
    for (std::size_t i = 0; i < 16; ++i) out.unique_id[i] = p[24 + i];
    const std::size_t certificate = p[40];
    const std::size_t name_at = 41 + certificate;
    const std::size_t payload = length_ - 2;
    for (std::size_t i = name_at; i < payload && out.name_length < kNodeNameMaxLength; ++i) {
      out.name[out.name_length++] = static_cast<char>(p[i]);
    }
    return out;
  }

 private:
  constexpr Result fail() {
    started_ = false;
    return Result::kBad;
  }
  std::array<std::uint8_t, 2 + kGetNodeInfoMaxPayload + 7> stream_{};
  std::size_t length_ = 0;
  bool toggle_ = false;
  bool started_ = false;
};

}  // namespace fc::protocol
