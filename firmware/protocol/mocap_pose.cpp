// Plant side of ppcfc.MocapPose (double in, one CAN FD frame out); apart from the receiver
// so the flight image links none of this double-precision code.
#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdint>

#include "firmware/protocol/dsdl_bits.hpp"
#include "firmware/protocol/mocap_pose.hpp"
#include "firmware/protocol/tail_byte.hpp"

namespace fc::protocol {

bool encode_mocap_pose(const PoseFix<double>& fix, std::uint64_t capture_time_us, std::uint8_t transfer_id,
                       std::uint8_t source_node_id, CanAnyFrame& out, MocapPoseEncodeReport* report) {
  MocapPoseEncodeReport local;
  if (!is_valid_node_id(source_node_id)) {
    local.invalid_node_id = true;
    if (report != nullptr) *report = local;
    return false;
  }
  CanAnyFrame f;
  f.id = make_message_id(kMocapPosePriority, kMocapPoseDataTypeId, source_node_id);
  f.extended = true;
  f.fd = true;
  f.bit_rate_switch = true;
  f.length = kMocapPoseFrameLength;
  std::uint8_t* const data = f.data.data();
  const std::size_t size = f.data.size();
  constexpr std::uint64_t kMaxTime = (std::uint64_t{1} << 56) - 1U;
  if (capture_time_us > kMaxTime) {
    capture_time_us = kMaxTime;
    local.capture_time_clamped = true;
  }
  write_uint56(data, 0, capture_time_us);
  for (std::size_t i = 0; i < 7; ++i) {
    const double v = i < 3 ? fix.position_m[i] : fix.attitude_wxyz[i - 3];
    const double limit = i < 3 ? static_cast<double>(MocapPoseLimits::kPositionM) : 1.5;
    std::uint32_t bits = 0x7FC00000U;  // quiet NaN: no value
    if (std::fabs(v) <= limit) {       // written so that NaN is invalid
      bits = std::bit_cast<std::uint32_t>(static_cast<float>(v));
    } else {
      local.invalid_field_mask = static_cast<std::uint8_t>(local.invalid_field_mask | (1U << i));
    }
    dsdl_write_unsigned(data, size, 56U + 32U * i, bits, 32);
  }
  data[kMocapPoseFrameLength - 1U] = encode_tail_byte(TailByte{true, true, false, transfer_id});
  out = f;
  if (report != nullptr) *report = local;
  return true;
}

}  // namespace fc::protocol
