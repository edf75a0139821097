// uavcan.equipment.esc.Status (standard data type 1034, signature 0xA9AF28AEA2FBB254): what
// an ESC reports about itself. The SIL plant's four ESCs send it (sil/nodes/plant_node_main.cpp)
// and fc_node's pre-arm check reads it (firmware/app/esc_health_monitor.hpp).
//
// DSDL (DroneCAN dsdl, uavcan/equipment/esc/1034.Status.uavcan), bit offsets here:
//     0  uint32  error_count       resets on the ESC's restart
//    32  float16 voltage           V
//    48  float16 current           A
//    64  float16 temperature       K
//    80  int18   rpm               negative: reverse
//    98  uint7   power_rating_pct  instant demand, percent of the maximum power (0..127)
//   105  uint5   esc_index         which ESC (the RawCommand's array index)
// 110 bits = 14 bytes. A classic frame carries at most 7 payload bytes, so this is a
// multi-frame transfer (DroneCAN transport: the 2-byte transfer CRC over the signature and
// the payload, little-endian, then the payload, 7 bytes per frame): 16 bytes in 3 frames of
// 8, 8 and 3 bytes (DLC including the tail byte). Not 2 frames: 14 + 2 = 16 > 2 x 7.
// Header-only, constexpr, no heap. The receiver: esc_status_receiver.hpp.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "firmware/protocol/can_frame.hpp"
#include "firmware/protocol/dronecan_id.hpp"
#include "firmware/protocol/dsdl_bits.hpp"
#include "firmware/protocol/float16.hpp"
#include "firmware/protocol/service_transfer.hpp"

namespace fc::protocol {

inline constexpr std::uint16_t kEscStatusDataTypeId = 1034;
inline constexpr std::uint64_t kEscStatusSignature = 0xA9AF28AEA2FBB254ULL;
/// Telemetry: below the loop's messages (8, 16), the commands (20) and NodeStatus (24).
inline constexpr std::uint8_t kEscStatusPriority = 26;
inline constexpr std::size_t kEscStatusPayloadBits = 110;
inline constexpr std::size_t kEscStatusPayloadBytes = (kEscStatusPayloadBits + 7U) / 8U;  // 14
inline constexpr std::size_t kEscStatusFrameCount = transfer_frame_count(kEscStatusPayloadBytes);  // 3
/// The vehicle's ESCs (RawCommand's four rotors).
inline constexpr std::size_t kEscCount = 4;
inline constexpr std::int32_t kEscRpmMax = (1 << 17) - 1;   ///< int18
inline constexpr std::uint8_t kEscPowerRatingMaxPct = 127;  ///< uint7
inline constexpr std::uint8_t kEscIndexMax = 31;            ///< uint5

static_assert(kEscStatusPayloadBytes == 14 && kEscStatusFrameCount == 3);

struct EscStatusMessage {
  std::uint32_t error_count = 0;
  float voltage_v = 0.0F;
  float current_a = 0.0F;
  float temperature_k = 0.0F;
  std::int32_t rpm = 0;                ///< saturated to +-131071 on encode
  std::uint8_t power_rating_pct = 0;   ///< saturated to 127 on encode
  std::uint8_t esc_index = 0;          ///< masked to 5 bits on encode
};

namespace esc_detail {
inline constexpr std::size_t kErrorCountBit = 0;
inline constexpr std::size_t kVoltageBit = 32;
inline constexpr std::size_t kCurrentBit = 48;
inline constexpr std::size_t kTemperatureBit = 64;
inline constexpr std::size_t kRpmBit = 80;
inline constexpr std::size_t kPowerRatingBit = 98;
inline constexpr std::size_t kEscIndexBit = 105;
static_assert(kEscIndexBit + 5U == kEscStatusPayloadBits);
}  // namespace esc_detail

using EscStatusPayload = std::array<std::uint8_t, kEscStatusPayloadBytes>;

constexpr EscStatusPayload pack_esc_status(const EscStatusMessage& m) {
  using namespace esc_detail;
  EscStatusPayload p{};
  std::uint8_t* b = p.data();
  const std::size_t n = p.size();
  const std::int32_t rpm = m.rpm > kEscRpmMax ? kEscRpmMax : (m.rpm < -kEscRpmMax - 1 ? -kEscRpmMax - 1 : m.rpm);
  const std::uint8_t power = m.power_rating_pct > kEscPowerRatingMaxPct ? kEscPowerRatingMaxPct : m.power_rating_pct;
  dsdl_write_unsigned(b, n, kErrorCountBit, m.error_count, 32);
  dsdl_write_unsigned(b, n, kVoltageBit, float16_bits_from_float(m.voltage_v), 16);
  dsdl_write_unsigned(b, n, kCurrentBit, float16_bits_from_float(m.current_a), 16);
  dsdl_write_unsigned(b, n, kTemperatureBit, float16_bits_from_float(m.temperature_k), 16);
  dsdl_write_signed(b, n, kRpmBit, rpm, 18);
  dsdl_write_unsigned(b, n, kPowerRatingBit, power, 7);
  dsdl_write_unsigned(b, n, kEscIndexBit, m.esc_index, 5);
  return p;
}

constexpr EscStatusMessage unpack_esc_status(const EscStatusPayload& p) {
  using namespace esc_detail;
  const std::uint8_t* b = p.data();
  const std::size_t n = p.size();
  EscStatusMessage m;
  m.error_count = dsdl_read_unsigned(b, n, kErrorCountBit, 32);
  m.voltage_v = float_from_float16_bits(static_cast<std::uint16_t>(dsdl_read_unsigned(b, n, kVoltageBit, 16)));
  m.current_a = float_from_float16_bits(static_cast<std::uint16_t>(dsdl_read_unsigned(b, n, kCurrentBit, 16)));
  m.temperature_k = float_from_float16_bits(static_cast<std::uint16_t>(dsdl_read_unsigned(b, n, kTemperatureBit, 16)));
  m.rpm = dsdl_read_signed(b, n, kRpmBit, 18);
  m.power_rating_pct = static_cast<std::uint8_t>(dsdl_read_unsigned(b, n, kPowerRatingBit, 7));
  m.esc_index = static_cast<std::uint8_t>(dsdl_read_unsigned(b, n, kEscIndexBit, 5));
  return m;
}

using EscStatusFrames = std::array<CanFrame, kEscStatusFrameCount>;

/// The three frames of one transfer. Returns the frame count (3), 0 (nothing written) for a
/// source node outside 1..127 (a multi-frame transfer cannot be anonymous).
constexpr std::size_t encode_esc_status(const EscStatusMessage& m, std::uint8_t transfer_id, std::uint8_t source_node_id,
                                        EscStatusFrames& out) {
  if (!is_valid_node_id(source_node_id)) return 0;
  const EscStatusPayload p = pack_esc_status(m);
  const std::size_t n = encode_transfer(make_message_id(kEscStatusPriority, kEscStatusDataTypeId, source_node_id),
                                        kEscStatusSignature, p.data(), p.size(), transfer_id, out);
  for (std::size_t i = 0; i < n; ++i) out[i].extended = true;
  return n;
}

/// What the flight controller hears from the vehicle node's ESCs.
inline constexpr AcceptanceFilter kFlightControllerEscStatusRxFilter = message_filter(kEscStatusDataTypeId, kPlantNodeId);

}  // namespace fc::protocol
