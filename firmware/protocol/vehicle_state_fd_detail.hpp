// Internals shared by the VehicleStateFD encoder (vehicle_state_fd.cpp, plant side,
// double) and receiver (vehicle_state_fd_receiver.cpp, controller side, float), which
// live in separate files so the flight image links no encoder code.
//
// Every field is byte-aligned, so the DSDL bit order (dsdl_bits.hpp) puts each value's
// little-endian bytes in order; the codecs use dsdl_bits.hpp, which assembles values from
// bytes explicitly and so does not depend on the host's byte order.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "firmware/protocol/transfer_crc.hpp"
#include "firmware/protocol/vehicle_state_common.hpp"
#include "firmware/protocol/vehicle_state_fd.hpp"

namespace fc::protocol::detail {

inline constexpr std::size_t kFdSampleTimeBit = 0;       ///< uint56 in bytes 0..6
inline constexpr std::size_t kFdFirstValueByte = 7;      ///< 12 float32 in bytes 7..54
inline constexpr std::size_t kFdTailByte = kVehicleStateFdLength - 1U;
/// The canonical quiet NaN (sign 0, exponent all ones, quiet bit): what the sender writes
/// for an invalid value. Written as bits, so it does not depend on the toolchain's NaN.
inline constexpr std::uint32_t kFdQuietNanBits = 0x7FC00000U;

constexpr std::size_t fd_value_bit(std::size_t i) { return (kFdFirstValueByte + 4U * i) * 8U; }

static_assert(kFdFirstValueByte * 8U == 56U, "sample_time_us is a uint56");
static_assert(kFdFirstValueByte + 4U * kVehicleStateValueCount == kVehicleStateFdPayloadBytes,
              "the payload is 7 + 12 x 4 bytes");
static_assert(kVehicleStateFdCrcFirstByte == kVehicleStateFdPayloadBytes, "the CRC follows the payload");
static_assert(kVehicleStateFdCrcFirstByte + 2U < kFdTailByte, "zero padding between the CRC and the tail byte");

/// The frame CRC of a 64-byte frame (vehicle_state_fd.hpp): seeded with the signature, over
/// every byte but the two CRC bytes, in order.
constexpr std::uint16_t fd_frame_crc(const std::uint8_t* data) {
  TransferCrc crc;
  crc.add_signature(kVehicleStateFdSignature);
  crc.add(data, kVehicleStateFdCrcFirstByte);
  constexpr std::size_t after_crc = kVehicleStateFdCrcFirstByte + 2U;
  crc.add(data + after_crc, kVehicleStateFdLength - after_crc);
  return crc.value();
}
constexpr std::uint16_t fd_stored_crc(const std::uint8_t* data) {
  return static_cast<std::uint16_t>(data[kVehicleStateFdCrcFirstByte] |
                                    (static_cast<unsigned>(data[kVehicleStateFdCrcFirstByte + 1U]) << 8U));
}
constexpr void fd_store_crc(std::uint8_t* data) {
  const std::uint16_t crc = fd_frame_crc(data);
  data[kVehicleStateFdCrcFirstByte] = static_cast<std::uint8_t>(crc & 0xFFU);
  data[kVehicleStateFdCrcFirstByte + 1U] = static_cast<std::uint8_t>(crc >> 8U);
}

/// |value i| must not exceed entry i (wire order, vehicle_state_common.hpp). The yaw
/// entry holds for every wrapped angle; it is here so the receiver checks it too.
template <typename Scalar>
constexpr VehicleStateValues<Scalar> fd_value_limits() {
  using L = VehicleStateFdLimits;
  constexpr VehicleStateValues<double> limits{L::kPositionM,    L::kPositionM,     L::kPositionM,    L::kVelocityMS,
                                              L::kVelocityMS,   L::kVelocityMS,    L::kRollPitchRad, L::kRollPitchRad,
                                              L::kYawRad,       L::kBodyRateRadS,  L::kBodyRateRadS, L::kBodyRateRadS};
  VehicleStateValues<Scalar> out{};
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = static_cast<Scalar>(limits[i]);
  return out;
}

}  // namespace fc::protocol::detail
