// Plant side of ppcfc.VehicleStateFD (double in, one CAN FD frame out). Apart from the
// receiver so the flight image links none of this double-precision code.
#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdint>

#include "firmware/protocol/dronecan_id.hpp"
#include "firmware/protocol/dsdl_bits.hpp"
#include "firmware/protocol/tail_byte.hpp"
#include "firmware/protocol/vehicle_state_common.hpp"
#include "firmware/protocol/vehicle_state_fd.hpp"
#include "firmware/protocol/vehicle_state_fd_detail.hpp"

namespace fc::protocol {
namespace {

constexpr VehicleStateValues<double> kLimits = detail::fd_value_limits<double>();

}  // namespace

bool encode_vehicle_state_fd(const VehicleState<double>& state, std::uint64_t sample_time_us,
                             std::uint8_t transfer_id, std::uint8_t source_node_id, CanAnyFrame& out,
                             VehicleStateFdEncodeReport* report) {
  VehicleStateFdEncodeReport local;
  if (!is_valid_node_id(source_node_id)) {
    local.invalid_node_id = true;
    if (report != nullptr) *report = local;
    return false;
  }

  CanAnyFrame f;  // data zero-initialised: the padding
  f.id = make_message_id(kVehicleStatePriority, kVehicleStateFdDataTypeId, source_node_id);
  f.extended = true;
  f.fd = true;
  f.bit_rate_switch = true;
  f.length = kVehicleStateFdLength;
  std::uint8_t* const data = f.data.data();
  const std::size_t size = f.data.size();

  if (sample_time_us > kVehicleStateFdMaxSampleTimeUs) {
    sample_time_us = kVehicleStateFdMaxSampleTimeUs;
    local.sample_time_clamped = true;
  }
  dsdl_write_unsigned(data, size, detail::kFdSampleTimeBit, static_cast<std::uint32_t>(sample_time_us & 0xFFFFFFFFU),
                      32);
  dsdl_write_unsigned(data, size, detail::kFdSampleTimeBit + 32U, static_cast<std::uint32_t>(sample_time_us >> 32U),
                      24);

  VehicleStateValues<double> values = flatten_state(state);
  for (std::size_t i = kFirstAngleIndex; i < kFirstAngleIndex + 3U; ++i) values[i] = wrap_angle_rad(values[i]);
  for (std::size_t i = 0; i < values.size(); ++i) {
    std::uint32_t bits = detail::kFdQuietNanBits;
    // Written so that NaN (and the NaN an infinite angle wraps to) lands in the invalid branch.
    if (std::fabs(values[i]) <= kLimits[i]) {
      bits = std::bit_cast<std::uint32_t>(static_cast<float>(values[i]));
    } else {
      local.invalid_field_mask = static_cast<std::uint16_t>(local.invalid_field_mask | (1U << i));
    }
    dsdl_write_unsigned(data, size, detail::fd_value_bit(i), bits, 32);
  }

  data[detail::kFdTailByte] = encode_tail_byte(TailByte{true, true, false, transfer_id});
  detail::fd_store_crc(data);  // last: it covers the tail byte too
  out = f;
  if (report != nullptr) *report = local;
  return true;
}

void reseal_vehicle_state_fd(CanAnyFrame& frame) {
  if (frame.length != kVehicleStateFdLength) return;
  detail::fd_store_crc(frame.data.data());
}

}  // namespace fc::protocol
