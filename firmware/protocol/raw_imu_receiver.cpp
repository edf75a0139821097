// Controller side of uavcan.equipment.ahrs.RawIMU: one CAN FD frame in, ImuSample<float or
// double> out. No double arithmetic in the float instantiation: the values are checked as
// the float32/float16 they are on the wire, against float limits. Order of the checks:
// raw_imu.hpp; every frame is accepted or rejected under exactly one reason.
#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdint>

#include "firmware/protocol/dsdl_bits.hpp"
#include "firmware/protocol/float16.hpp"
#include "firmware/protocol/raw_imu.hpp"
#include "firmware/protocol/raw_imu_layout.hpp"

namespace fc::protocol {
namespace {

float read_f32(const std::uint8_t* data, std::size_t size, std::size_t bit) {
  return std::bit_cast<float>(dsdl_read_unsigned(data, size, bit, 32));
}
float read_f16(const std::uint8_t* data, std::size_t size, std::size_t bit) {
  return float_from_float16_bits(static_cast<std::uint16_t>(dsdl_read_unsigned(data, size, bit, 16)));
}

}  // namespace

template <typename Scalar>
bool BasicRawImuReceiver<Scalar>::accept(const CanAnyFrame& frame, std::uint64_t receive_time_us) {
  invalid_sample_ = InvalidSample{};
  std::uint8_t transfer_id = 0;
  if (!accept_fd_single_frame(frame, kRawImuDataTypeId, config_.source_node_id, kRawImuFrameLength, history_,
                              receive_time_us, config_.transfer_id_timeout_us, counters_, transfer_id)) {
    return false;
  }
  const std::uint8_t* const data = frame.data.data();
  const std::size_t size = kRawImuFrameLength - 1U;  // the payload ends before the tail byte

  const auto count = static_cast<std::size_t>(dsdl_read_unsigned(
      data, size, detail::kRawImuCovarianceLengthBit, static_cast<unsigned>(kRawImuCovarianceLengthBits)));
  if (count != 0U && count != 1U && count != 6U) {
    saturating_bump(counters_.bad_covariance);
    return false;
  }
  for (std::size_t i = 0; i < count; ++i) {
    const float c = read_f16(data, size, detail::kRawImuCovarianceBit + 16U * i);
    if (!(c >= 0.0F) || !std::isfinite(c)) {
      saturating_bump(counters_.bad_covariance);
      return false;
    }
  }

  const std::uint64_t timestamp_us = read_uint56(data, 0);
  const bool behind = history_.has_last && timestamp_us < latest_timestamp_us_;
  const float interval = read_f32(data, size, detail::kRawImuIntervalBit);
  const bool use_integrals = interval > 0.0F;
  ImuSample<Scalar> s;
  bool valid = !(interval > RawImuLimits::kMaxIntegrationIntervalS) && !std::isnan(interval);
  for (std::size_t i = 0; i < 6 && valid; ++i) {
    const bool gyro = i < 3;
    const std::size_t axis = gyro ? i : i - 3;
    const float limit = gyro ? RawImuLimits::kRateRadS : RawImuLimits::kAccelMS2;
    const float latest =
        read_f16(data, size, (gyro ? detail::kRawImuGyroLatestBit : detail::kRawImuAccelLatestBit) + 16U * axis);
    const float integral = read_f32(
        data, size, (gyro ? detail::kRawImuGyroIntegralBit : detail::kRawImuAccelIntegralBit) + 32U * axis);
    const float v = use_integrals ? integral / interval : latest;
    // Both representations must be plausible (written so that NaN fails).
    valid = std::fabs(latest) <= limit && (!use_integrals || std::fabs(v) <= limit);
    if (gyro) {
      s.gyro_rad_s[axis] = static_cast<Scalar>(v);
    } else {
      s.specific_force_m_s2[axis] = static_cast<Scalar>(v);
    }
  }
  if (!valid) {
    saturating_bump(counters_.invalid_value);
    if (!behind) invalid_sample_ = InvalidSample{true, timestamp_us, transfer_id};
    return false;
  }
  const bool in_window = history_.has_last &&
                         receive_time_us - history_.last_receive_time_us < config_.transfer_id_timeout_us;
  if (behind && in_window) {
    saturating_bump(counters_.sample_time_backwards);
    return false;
  }
  latest_is_repeat_ = history_.has_last && in_window && timestamp_us == latest_timestamp_us_;
  if (latest_is_repeat_) saturating_bump(counters_.repeated_samples);
  if (!use_integrals) saturating_bump(counters_.from_float16);
  s.valid = true;
  sample_ = s;
  latest_timestamp_us_ = timestamp_us;
  history_ = FdSingleFrameHistory{true, receive_time_us, transfer_id};
  saturating_bump(counters_.accepted);
  return true;
}

template class BasicRawImuReceiver<float>;
template class BasicRawImuReceiver<double>;

}  // namespace fc::protocol
