// Bit offsets of uavcan.equipment.ahrs.RawIMU (raw_imu.hpp), shared by its encoder
// (raw_imu.cpp, plant side) and receiver (raw_imu_receiver.cpp, controller side).
#pragma once

#include <cstddef>

#include "firmware/protocol/raw_imu.hpp"

namespace fc::protocol::detail {

inline constexpr std::size_t kRawImuIntervalBit = 56;
inline constexpr std::size_t kRawImuGyroLatestBit = 88;
inline constexpr std::size_t kRawImuGyroIntegralBit = 136;
inline constexpr std::size_t kRawImuAccelLatestBit = 232;
inline constexpr std::size_t kRawImuAccelIntegralBit = 280;
inline constexpr std::size_t kRawImuCovarianceLengthBit = kRawImuFixedPayloadBits;
inline constexpr std::size_t kRawImuCovarianceBit = kRawImuFixedPayloadBits + kRawImuCovarianceLengthBits;
inline constexpr std::size_t kRawImuTailByte = kRawImuFrameLength - 1U;
inline constexpr std::uint32_t kFloat32QuietNanBits = 0x7FC00000U;
inline constexpr std::uint16_t kFloat16QuietNanBits = 0x7E00U;

static_assert(kRawImuAccelIntegralBit + 96U == kRawImuFixedPayloadBits, "the fixed part is 376 bits");
static_assert(kRawImuCovarianceBit + 16U * kRawImuMaxCovarianceInFrame <= 8U * kRawImuTailByte,
              "the covariance entries the receiver reads lie before the tail byte");
static_assert(kRawImuCovarianceBit + 16U * (kRawImuMaxCovarianceInFrame + 1U) > 8U * kRawImuTailByte,
              "one more entry would not fit the frame");

}  // namespace fc::protocol::detail
