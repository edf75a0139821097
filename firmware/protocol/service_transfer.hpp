// DroneCAN (UAVCAN v0) service transfers: the service frame ID, and the encoder and the
// reassembler of multi-frame transfers for the request/response services of the node
// (param.GetSet, param.ExecuteOpcode, GetNodeInfo).
//
// Service frame ID (DroneCAN spec, "CAN bus transport layer", libcanard's canardRequestOrRespond):
//   bits 28..24 priority, 23..16 service type ID (uint8), bit 15 request-not-response,
//   bits 14..8 destination node ID, bit 7 service-not-message = 1, bits 6..0 source node ID.
// Transfer payload (same for messages and services): a payload of at most 7 bytes is a
// single frame (no CRC); a longer one is split into frames of 7 data bytes + the tail byte,
// the first two data bytes of the first frame being the transfer CRC (transfer_crc.hpp,
// little-endian), the last frame possibly shorter; toggle 0 in the first frame, alternating.
// A response carries the request's transfer ID and priority.
//
// Fixed size, no heap, no exceptions; the receiver holds one transfer open at a time (the
// node serves one ground tool at a time; a second client's start drops the open one, counted).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "firmware/protocol/can_frame.hpp"
#include "firmware/protocol/dronecan_id.hpp"
#include "firmware/protocol/tail_byte.hpp"
#include "firmware/protocol/transfer_crc.hpp"

namespace fc::protocol {

struct ServiceId {
  std::uint8_t priority = 0;
  std::uint8_t service_type_id = 0;
  bool request = true;  ///< request-not-response bit
  std::uint8_t destination_node_id = 0;
  std::uint8_t source_node_id = 0;
};

constexpr std::uint32_t make_service_id(const ServiceId& s) {
  return ((static_cast<std::uint32_t>(s.priority) & 0x1FU) << 24) |
         (static_cast<std::uint32_t>(s.service_type_id) << 16) | (s.request ? 1U << 15 : 0U) |
         ((static_cast<std::uint32_t>(s.destination_node_id) & 0x7FU) << 8) | (1U << 7) |
         (static_cast<std::uint32_t>(s.source_node_id) & 0x7FU);
}

/// The fields of a service frame ID; false when `id` is not one (a message frame, or > 29 bits).
constexpr bool decode_service_id(std::uint32_t id, ServiceId& out) {
  if ((id & ~kCanIdMask29) != 0U || ((id >> 7) & 1U) == 0U) return false;
  out.priority = static_cast<std::uint8_t>((id >> 24) & 0x1FU);
  out.service_type_id = static_cast<std::uint8_t>((id >> 16) & 0xFFU);
  out.request = ((id >> 15) & 1U) != 0U;
  out.destination_node_id = static_cast<std::uint8_t>((id >> 8) & 0x7FU);
  out.source_node_id = static_cast<std::uint8_t>(id & 0x7FU);
  return true;
}

inline constexpr std::size_t kFrameDataBytes = 7;  ///< data bytes of a classic frame before the tail byte

/// Frames a payload of `bytes` takes.
constexpr std::size_t transfer_frame_count(std::size_t bytes) {
  return bytes <= kFrameDataBytes ? 1U : (bytes + 2U + kFrameDataBytes - 1U) / kFrameDataBytes;
}

/// Splits a payload into classic frames. Returns the frame count, 0 (nothing written) when
/// `out` is too small.
template <std::size_t N>
constexpr std::size_t encode_transfer(std::uint32_t can_id, std::uint64_t signature, const std::uint8_t* payload,
                                      std::size_t bytes, std::uint8_t transfer_id, std::array<CanFrame, N>& out) {
  const std::size_t frames = transfer_frame_count(bytes);
  if (frames > N) return 0;
  if (frames == 1U) {
    CanFrame& f = out[0];
    f = CanFrame{};
    f.id = can_id;
    for (std::size_t i = 0; i < bytes; ++i) f.data[i] = payload[i];
    f.data[bytes] = encode_tail_byte(TailByte{true, true, false, transfer_id});
    f.dlc = static_cast<std::uint8_t>(bytes + 1U);
    return 1;
  }
  const std::uint16_t crc = transfer_crc(signature, payload, bytes);
  // The stream the frames carry: CRC (little-endian), then the payload.
  const auto stream_byte = [&](std::size_t k) -> std::uint8_t {
    if (k == 0U) return static_cast<std::uint8_t>(crc & 0xFFU);
    if (k == 1U) return static_cast<std::uint8_t>(crc >> 8);
    return payload[k - 2U];
  };
  const std::size_t total = bytes + 2U;
  std::size_t k = 0;
  for (std::size_t n = 0; n < frames; ++n) {
    CanFrame& f = out[n];
    f = CanFrame{};
    f.id = can_id;
    std::size_t used = 0;
    while (used < kFrameDataBytes && k < total) f.data[used++] = stream_byte(k++);
    f.data[used] = encode_tail_byte(TailByte{n == 0U, n + 1U == frames, (n % 2U) == 1U, transfer_id});
    f.dlc = static_cast<std::uint8_t>(used + 1U);
  }
  return frames;
}

/// A reassembled service transfer (the payload without the CRC).
template <std::size_t MaxPayload>
struct ServiceTransfer {
  ServiceId id{};
  std::uint8_t transfer_id = 0;
  std::size_t length = 0;
  std::array<std::uint8_t, MaxPayload> payload{};
};

struct ServiceReceiverCounters {
  std::uint32_t accepted = 0;
  std::uint32_t not_service_frame = 0;    ///< 11-bit, a message frame, or not a request
  std::uint32_t not_for_this_node = 0;    ///< a request to another destination
  std::uint32_t anonymous_source = 0;     ///< source node 0: the spec forbids anonymous service transfers
  std::uint32_t unknown_source_frames = 0;    ///< from a node not among the allowed clients
  std::uint32_t unknown_source_requests = 0;  ///< ... of which start-of-transfer frames (one per request)
  std::uint32_t unknown_service = 0;      ///< a service type this node does not serve
  std::uint32_t empty_frame = 0;          ///< DLC 0: no tail byte
  std::uint32_t missing_start = 0;        ///< a continuation without its open transfer
  std::uint32_t wrong_toggle = 0;
  std::uint32_t malformed_transfer = 0;   ///< a start with toggle 1, a short non-last frame, a multi-frame transfer of <= 7 bytes
  std::uint32_t dropped_transfer = 0;     ///< an open transfer replaced by a new start
  std::uint32_t transfer_timeout = 0;
  std::uint32_t too_long = 0;             ///< more payload than the largest request served
  std::uint32_t bad_crc = 0;

  std::uint32_t rejected() const {
    return not_service_frame + not_for_this_node + anonymous_source + unknown_source_frames + unknown_service + empty_frame + missing_start +
           wrong_toggle + malformed_transfer + dropped_transfer + transfer_timeout + too_long + bad_crc;
  }
};

/// One service this node serves: its type ID and data type signature (for the CRC).
struct ServedService {
  std::uint8_t service_type_id;
  std::uint64_t signature;
};

inline constexpr std::size_t kMaxAllowedClients = 4;

/// The nodes whose requests are served; node 0 never (anonymous), unused slots are 0.
struct AllowedClients {
  std::array<std::uint8_t, kMaxAllowedClients> node_ids{};
  constexpr bool contains(std::uint8_t node) const {
    if (node == 0U) return false;
    for (const std::uint8_t n : node_ids) {
      if (n == node) return true;
    }
    return false;
  }
};

/// Reassembles requests to `own_node_id` from the allowed clients only: a frame from another
/// node is counted and dropped before it can touch the open transfer (an unknown node cannot
/// break a ground station's request by starting its own).
template <std::size_t MaxPayload, std::size_t ServiceCount>
class ServiceRequestReceiver {
 public:
  /// Transfers of the same client leave it back to back; one open longer than this is broken.
  static constexpr std::uint64_t kTransferTimeoutUs = 100'000;

  constexpr ServiceRequestReceiver(std::uint8_t own_node_id, const AllowedClients& clients,
                                   const std::array<ServedService, ServiceCount>& services)
      : own_node_id_(own_node_id), clients_(clients), services_(services) {}

  /// Feeds one frame; true when it completes a request to this node (then `out` holds it).
  constexpr bool accept(const CanFrame& frame, std::uint64_t now_us, ServiceTransfer<MaxPayload>& out) {
    ServiceId id{};
    if (!frame.extended || !decode_service_id(frame.id, id) || !id.request) return reject(counters_.not_service_frame);
    if (id.destination_node_id != own_node_id_) return reject(counters_.not_for_this_node);
    if (id.source_node_id == 0U) return reject(counters_.anonymous_source);
    if (frame.dlc == 0U || frame.dlc > 8U) return reject(counters_.empty_frame);
    const std::size_t data = frame.dlc - 1U;
    const TailByte tail = decode_tail_byte(frame.data[data]);
    if (!clients_.contains(id.source_node_id)) {
      if (tail.start_of_transfer) ++counters_.unknown_source_requests;
      return reject(counters_.unknown_source_frames);
    }
    const ServedService* service = find(id.service_type_id);
    if (service == nullptr) return reject(counters_.unknown_service);

    if (open_ && now_us - open_since_us_ > kTransferTimeoutUs) {  // unsigned: a clock gone back is "old"
      ++counters_.transfer_timeout;
      open_ = false;
    }
    if (tail.start_of_transfer) {
      if (tail.toggle) return reject(counters_.malformed_transfer);
      if (open_) {
        ++counters_.dropped_transfer;
        open_ = false;
      }
      if (tail.end_of_transfer) {  // single frame: no CRC
        out.id = id;
        out.transfer_id = tail.transfer_id;
        out.length = data;
        for (std::size_t i = 0; i < data; ++i) out.payload[i] = frame.data[i];
        ++counters_.accepted;
        return true;
      }
      if (data != kFrameDataBytes) return reject(counters_.malformed_transfer);
      open_ = true;
      open_id_ = id;
      open_transfer_id_ = tail.transfer_id;
      open_since_us_ = now_us;
      open_signature_ = service->signature;
      next_toggle_ = true;
      crc_ = static_cast<std::uint16_t>(frame.data[0] | (frame.data[1] << 8));
      length_ = 0;
      append(frame.data.data() + 2, data - 2U);  // 5 bytes: always fits
      return false;
    }
    if (!open_ || tail.transfer_id != open_transfer_id_ || id.source_node_id != open_id_.source_node_id ||
        id.service_type_id != open_id_.service_type_id) {
      return reject(counters_.missing_start);
    }
    if (tail.toggle != next_toggle_) return reject(counters_.wrong_toggle);
    next_toggle_ = !next_toggle_;
    if (!tail.end_of_transfer && data != kFrameDataBytes) {
      open_ = false;
      return reject(counters_.malformed_transfer);
    }
    if (!append(frame.data.data(), data)) return false;
    if (!tail.end_of_transfer) return false;
    open_ = false;
    // A payload that fits one frame is sent as a single frame: a multi-frame one is malformed.
    if (length_ <= kFrameDataBytes) return reject(counters_.malformed_transfer);
    if (transfer_crc(open_signature_, buffer_.data(), length_) != crc_) return reject(counters_.bad_crc);
    out.id = open_id_;
    out.transfer_id = open_transfer_id_;
    out.length = length_;
    for (std::size_t i = 0; i < length_; ++i) out.payload[i] = buffer_[i];
    ++counters_.accepted;
    return true;
  }

  constexpr const ServiceReceiverCounters& counters() const { return counters_; }

 private:
  static constexpr bool reject(std::uint32_t& counter) {
    ++counter;
    return false;
  }
  constexpr const ServedService* find(std::uint8_t type) const {
    for (const ServedService& s : services_) {
      if (s.service_type_id == type) return &s;
    }
    return nullptr;
  }
  /// false (transfer dropped, counted) when the payload would exceed MaxPayload.
  constexpr bool append(const std::uint8_t* bytes, std::size_t count) {
    if (length_ + count > MaxPayload) {
      open_ = false;
      return reject(counters_.too_long);
    }
    for (std::size_t i = 0; i < count; ++i) buffer_[length_ + i] = bytes[i];
    length_ += count;
    return true;
  }

  std::uint8_t own_node_id_;
  AllowedClients clients_;
  std::array<ServedService, ServiceCount> services_;
  ServiceReceiverCounters counters_{};
  bool open_ = false;
  ServiceId open_id_{};
  std::uint8_t open_transfer_id_ = 0;
  std::uint64_t open_since_us_ = 0;
  std::uint64_t open_signature_ = 0;
  bool next_toggle_ = false;
  std::uint16_t crc_ = 0;
  std::size_t length_ = 0;
  std::array<std::uint8_t, MaxPayload> buffer_{};
};

}  // namespace fc::protocol
