// uavcan.protocol.GetNodeInfo (service type 1): the response's payload encoder (the request
// is empty). Layout from the DroneCAN DSDL (dsdl/uavcan/protocol/1.GetNodeInfo.uavcan,
// NodeStatus.uavcan, SoftwareVersion.uavcan, HardwareVersion.uavcan), DSDL v0 bit order:
//
//   NodeStatus status:      uint32 uptime_sec, uint2 health, uint3 mode, uint3 sub_mode,
//                           uint16 vendor_specific_status_code                   (7 bytes)
//   SoftwareVersion:        uint8 major, uint8 minor, uint8 optional_field_flags
//                           (bit 0 vcs_commit set, bit 1 image_crc set), uint32 vcs_commit,
//                           uint64 image_crc                                     (15 bytes)
//   HardwareVersion:        uint8 major, uint8 minor, uint8[16] unique_id,
//                           uint8[<=255] certificate_of_authenticity (length prefix uint8)
//   uint8[<=80] name        (tail array: no length prefix)
//
// Signature 0xEE468A8121C46A9E (published DSDL, libcanard's generated headers).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "firmware/protocol/dsdl_bits.hpp"
#include "firmware/protocol/param_services.hpp"

namespace fc::protocol {

inline constexpr std::uint8_t kGetNodeInfoServiceId = 1;
inline constexpr std::uint64_t kGetNodeInfoSignature = 0xEE468A8121C46A9EULL;
inline constexpr std::size_t kNodeNameMaxBytes = 80;
/// What this encoder produces at most: no certificate (length 0), an 80-byte name.
inline constexpr std::size_t kGetNodeInfoResponseMaxBytes = 7 + 15 + 2 + 16 + 1 + kNodeNameMaxBytes;

struct NodeStatusFields {
  std::uint32_t uptime_s = 0;
  std::uint8_t health = 0;    ///< 0 ok, 1 warning, 2 error, 3 critical
  std::uint8_t mode = 0;      ///< 0 operational, 1 initialization, 2 maintenance, 3 software update, 7 offline
  std::uint8_t sub_mode = 0;
  std::uint16_t vendor_specific_status_code = 0;
};

inline constexpr std::uint8_t kSoftwareVersionVcsCommitSet = 1;
inline constexpr std::uint8_t kSoftwareVersionImageCrcSet = 2;

struct NodeInfo {
  NodeStatusFields status;
  std::uint8_t software_major = 0;
  std::uint8_t software_minor = 0;
  std::uint8_t software_optional_field_flags = 0;
  std::uint32_t software_vcs_commit = 0;
  std::uint64_t software_image_crc = 0;
  std::uint8_t hardware_major = 0;
  std::uint8_t hardware_minor = 0;
  std::array<std::uint8_t, 16> hardware_unique_id{};  ///< STM32: the 96-bit UID, zero-padded
  std::string_view name;  ///< e.g. "org.ppcfc.fc"; truncated beyond 80 bytes
};

/// Returns the payload length, 0 when `capacity` is too small.
constexpr std::size_t encode_get_node_info_response(const NodeInfo& m, std::uint8_t* out, std::size_t capacity) {
  detail::BitWriter w = detail::cleared_writer(out, capacity);
  w.put(m.status.uptime_s, 32);
  w.put(m.status.health, 2);
  w.put(m.status.mode, 3);
  w.put(m.status.sub_mode, 3);
  w.put(m.status.vendor_specific_status_code, 16);
  w.put(m.software_major, 8);
  w.put(m.software_minor, 8);
  w.put(m.software_optional_field_flags, 8);
  w.put(m.software_vcs_commit, 32);
  w.put(m.software_image_crc, 64);
  w.put(m.hardware_major, 8);
  w.put(m.hardware_minor, 8);
  for (const std::uint8_t b : m.hardware_unique_id) w.put(b, 8);
  w.put(0, 8);  // certificate_of_authenticity: empty
  const std::size_t n = m.name.size() < kNodeNameMaxBytes ? m.name.size() : kNodeNameMaxBytes;
  for (std::size_t i = 0; i < n; ++i) w.put(static_cast<std::uint8_t>(m.name[i]), 8);
  return w.ok ? w.bytes() : 0U;
}

}  // namespace fc::protocol
