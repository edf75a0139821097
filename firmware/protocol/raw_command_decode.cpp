// Plant side of RawCommand: kept apart from the encoder so the flight image, which only
// encodes, links no double-precision code (soft-float on the Cortex-M4F).
#include <limits>

#include "firmware/protocol/dsdl_bits.hpp"
#include "firmware/protocol/raw_command_detail.hpp"
#include "firmware/protocol/raw_command.hpp"
#include "firmware/protocol/tail_byte.hpp"

namespace fc::protocol {
using detail::saturating_increment;
constexpr std::uint8_t kPayloadBytes = detail::kRawCommandPayloadBytes;

RawCommandDecodeResult decode_raw_command(const CanFrame& frame, const RawCommandScaling& scaling,
                                          std::uint8_t expected_source_node_id) {
  RawCommandDecodeResult r;
  if (!frame.extended) {
    r.status = RawCommandDecodeStatus::kNotExtended;
    return r;
  }
  const CanIdFields id = decode_can_id(frame.id);
  if (!id.fits_29_bits || id.service_not_message || id.data_type_id != kRawCommandDataTypeId) {
    r.status = RawCommandDecodeStatus::kUnknownId;
    return r;
  }
  if (id.source_node_id != expected_source_node_id) {
    r.status = RawCommandDecodeStatus::kWrongSourceNode;
    return r;
  }
  if (frame.dlc != kRawCommandDlc) {
    r.status = RawCommandDecodeStatus::kWrongDlc;
    return r;
  }
  const TailByte tail = decode_tail_byte(frame.data[kPayloadBytes]);
  if (!tail.start_of_transfer || !tail.end_of_transfer || tail.toggle) {
    r.status = RawCommandDecodeStatus::kNotSingleFrame;
    return r;
  }
  if (!detail::valid_rotor_speed_scale(scaling.max_rotor_speed_rad_s)) {
    r.status = RawCommandDecodeStatus::kInvalidScaling;
    return r;
  }
  r.transfer_id = tail.transfer_id;
  const double rad_s_per_code = static_cast<double>(scaling.max_rotor_speed_rad_s) / kRawCommandMax;
  for (std::size_t i = 0; i < kRotorCount; ++i) {
    const std::int32_t code = dsdl_read_signed(frame.data.data(), kPayloadBytes, i * kRawCommandBits, kRawCommandBits);
    r.raw[i] = static_cast<std::int16_t>(code);
    if (code < 0) {
      r.negative_count = saturating_increment(r.negative_count);
      r.command.rotor_speed_rad_s[i] = 0.0;
    } else {
      r.command.rotor_speed_rad_s[i] = rad_s_per_code * code;
    }
  }
  r.status = RawCommandDecodeStatus::kOk;
  return r;
}

}  // namespace fc::protocol
