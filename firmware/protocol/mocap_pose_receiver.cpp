// Controller side of ppcfc.MocapPose: one CAN FD frame in, PoseFix<float or double> out.
// Checks in order: the transport (fd_single_frame.hpp: ID, source, FD, length 48, tail
// byte, transfer-ID order), the values (finite, |position| <= 1000 m, | |q|^2 - 1 | <=
// 1e-3, in float32 as on the wire), the capture-time order within the transfer-ID window.
// Every frame is accepted or rejected under exactly one reason; a rejection never touches
// the last good fix.
#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdint>

#include "firmware/protocol/dsdl_bits.hpp"
#include "firmware/protocol/mocap_pose.hpp"

namespace fc::protocol {

template <typename Scalar>
bool BasicMocapPoseReceiver<Scalar>::accept(const CanAnyFrame& frame, std::uint64_t receive_time_us) {
  std::uint8_t transfer_id = 0;
  if (!accept_fd_single_frame(frame, kMocapPoseDataTypeId, config_.source_node_id, kMocapPoseFrameLength, history_,
                              receive_time_us, config_.transfer_id_timeout_us, counters_, transfer_id)) {
    return false;
  }
  const std::uint8_t* const data = frame.data.data();
  const std::size_t size = kMocapPoseFrameLength - 1U;
  std::array<float, 7> v{};
  bool valid = true;
  for (std::size_t i = 0; i < v.size(); ++i) {
    v[i] = std::bit_cast<float>(dsdl_read_unsigned(data, size, 56U + 32U * i, 32));
    valid = valid && std::isfinite(v[i]);
  }
  for (std::size_t i = 0; i < 3 && valid; ++i) valid = std::fabs(v[i]) <= MocapPoseLimits::kPositionM;
  if (valid) {
    const float n2 = v[3] * v[3] + v[4] * v[4] + v[5] * v[5] + v[6] * v[6];
    valid = std::fabs(n2 - 1.0F) <= MocapPoseLimits::kQuaternionNormSquaredTolerance;
  }
  if (!valid) {
    saturating_bump(counters_.invalid_value);
    return false;
  }
  const std::uint64_t capture_time_us = read_uint56(data, 0);
  const bool in_window = history_.has_last &&
                         receive_time_us - history_.last_receive_time_us < config_.transfer_id_timeout_us;
  if (in_window && capture_time_us < latest_capture_time_us_) {
    saturating_bump(counters_.sample_time_backwards);
    return false;
  }
  latest_is_repeat_ = in_window && capture_time_us == latest_capture_time_us_;
  if (latest_is_repeat_) saturating_bump(counters_.repeated_samples);
  PoseFix<Scalar> fix;
  for (std::size_t i = 0; i < 3; ++i) fix.position_m[i] = static_cast<Scalar>(v[i]);
  for (std::size_t i = 0; i < 4; ++i) fix.attitude_wxyz[i] = static_cast<Scalar>(v[3 + i]);
  fix.valid = true;
  fix_ = fix;
  latest_capture_time_us_ = capture_time_us;
  history_ = FdSingleFrameHistory{true, receive_time_us, transfer_id};
  saturating_bump(counters_.accepted);
  return true;
}

template class BasicMocapPoseReceiver<float>;
template class BasicMocapPoseReceiver<double>;

}  // namespace fc::protocol
