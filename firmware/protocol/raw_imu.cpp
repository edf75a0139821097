// Plant side of uavcan.equipment.ahrs.RawIMU (double in, one CAN FD frame out). Apart from
// the receiver so the flight image links none of this double-precision code.
#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>

#include "firmware/protocol/dsdl_bits.hpp"
#include "firmware/protocol/float16.hpp"
#include "firmware/protocol/raw_imu.hpp"
#include "firmware/protocol/raw_imu_layout.hpp"
#include "firmware/protocol/tail_byte.hpp"

namespace fc::protocol {
namespace {

// The float32 integral whose quotient by the float32 interval, in float32 as the receiver
// computes it, is float32(sample): among the float32 values within 2 ulp of
// sample x interval, the nearest one that divides back exactly; none of them: the nearest.
// So the receiver hands the estimator exactly what the in-process run's cast gives, and
// the integral is still the sample held over the interval to within 2 ulp.
float integral_that_divides_back(float sample, float interval) {
  const float nearest = static_cast<float>(static_cast<double>(sample) * static_cast<double>(interval));
  if (nearest / interval == sample) return nearest;
  float down = nearest;
  float up = nearest;
  for (int step = 0; step < 2; ++step) {
    down = std::nextafter(down, -std::numeric_limits<float>::infinity());
    up = std::nextafter(up, std::numeric_limits<float>::infinity());
    if (up / interval == sample) return up;
    if (down / interval == sample) return down;
  }
  return nearest;
}

}  // namespace

bool encode_raw_imu(const ImuSample<double>& sample, std::uint64_t timestamp_us, double integration_interval_s,
                    const RawImuCovariance& covariance, std::uint8_t transfer_id, std::uint8_t source_node_id,
                    CanAnyFrame& out, RawImuEncodeReport* report) {
  RawImuEncodeReport local;
  if (!is_valid_node_id(source_node_id)) {
    local.invalid_node_id = true;
    if (report != nullptr) *report = local;
    return false;
  }
  CanAnyFrame f;  // zero-initialised: the padding
  f.id = make_message_id(kRawImuPriority, kRawImuDataTypeId, source_node_id);
  f.extended = true;
  f.fd = true;
  f.bit_rate_switch = true;
  f.length = kRawImuFrameLength;
  std::uint8_t* const data = f.data.data();
  const std::size_t size = f.data.size();

  constexpr std::uint64_t kMaxTimestamp = (std::uint64_t{1} << 56) - 1U;
  if (timestamp_us > kMaxTimestamp) {
    timestamp_us = kMaxTimestamp;
    local.timestamp_clamped = true;
  }
  write_uint56(data, 0, timestamp_us);
  // NaN lands in the "not available" branch too: the receiver then reads the float16 values.
  const bool integrals = integration_interval_s > 0.0 &&
                         integration_interval_s <= static_cast<double>(RawImuLimits::kMaxIntegrationIntervalS);
  const float interval_f = static_cast<float>(integration_interval_s);
  dsdl_write_unsigned(data, size, detail::kRawImuIntervalBit,
                      std::bit_cast<std::uint32_t>(std::isfinite(interval_f) ? interval_f : 0.0F), 32);
  if (!sample.valid) local.invalid_sample = true;
  for (std::size_t i = 0; i < 6; ++i) {
    const bool gyro = i < 3;
    const std::size_t axis = gyro ? i : i - 3;
    const double v = gyro ? sample.gyro_rad_s[axis] : sample.specific_force_m_s2[axis];
    const double limit = static_cast<double>(gyro ? RawImuLimits::kRateRadS : RawImuLimits::kAccelMS2);
    std::uint16_t latest = detail::kFloat16QuietNanBits;
    std::uint32_t integral = detail::kFloat32QuietNanBits;
    // Written so that NaN lands in the invalid branch.
    if (sample.valid && std::fabs(v) <= limit) {
      latest = float16_bits_from_float(static_cast<float>(v));
      integral = std::bit_cast<std::uint32_t>(
          integrals ? integral_that_divides_back(static_cast<float>(v), interval_f) : 0.0F);
    } else {
      local.invalid_field_mask = static_cast<std::uint8_t>(local.invalid_field_mask | (1U << i));
    }
    const std::size_t latest_bit = (gyro ? detail::kRawImuGyroLatestBit : detail::kRawImuAccelLatestBit) + 16U * axis;
    const std::size_t integral_bit =
        (gyro ? detail::kRawImuGyroIntegralBit : detail::kRawImuAccelIntegralBit) + 32U * axis;
    dsdl_write_unsigned(data, size, latest_bit, latest, 16);
    dsdl_write_unsigned(data, size, integral_bit, integral, 32);
  }
  dsdl_write_unsigned(data, size, detail::kRawImuCovarianceLengthBit, kRawImuSentCovarianceCount,
                      static_cast<unsigned>(kRawImuCovarianceLengthBits));
  for (std::size_t i = 0; i < kRawImuSentCovarianceCount; ++i) {
    const double c = covariance.diagonal[i];
    // A variance that is not >= 0 and finite is unknown: NaN (the receiver refuses it).
    const std::uint16_t bits =
        c >= 0.0 && std::isfinite(c) ? float16_bits_from_float(static_cast<float>(c)) : detail::kFloat16QuietNanBits;
    dsdl_write_unsigned(data, size, detail::kRawImuCovarianceBit + 16U * i, bits, 16);
  }
  data[detail::kRawImuTailByte] = encode_tail_byte(TailByte{true, true, false, transfer_id});
  out = f;
  if (report != nullptr) *report = local;
  return true;
}

}  // namespace fc::protocol
