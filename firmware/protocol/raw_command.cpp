// Flight-controller side of RawCommand: rotor speeds (float) to the frame.
#include "firmware/protocol/raw_command.hpp"

#include <limits>

#include "firmware/protocol/dsdl_bits.hpp"
#include "firmware/protocol/raw_command_detail.hpp"
#include "firmware/protocol/tail_byte.hpp"

namespace fc::protocol {
using detail::saturating_increment;
constexpr std::uint8_t kPayloadBytes = detail::kRawCommandPayloadBytes;

std::array<std::int16_t, kRotorCount> rotor_speeds_to_raw_command(const RotorCommand<float>& cmd,
                                                                  const RawCommandScaling& scaling,
                                                                  RawCommandEncodeFlags* flags) {
  RawCommandEncodeFlags local;
  std::array<std::int16_t, kRotorCount> codes{};
  if (!detail::valid_rotor_speed_scale(scaling.max_rotor_speed_rad_s)) {
    local.invalid_scaling = true;  // codes stay 0: stop is the only safe command
  } else {
    const float codes_per_rad_s = static_cast<float>(kRawCommandMax) / scaling.max_rotor_speed_rad_s;
    for (std::size_t i = 0; i < kRotorCount; ++i) {
      const float w = cmd.rotor_speed_rad_s[i];
      if (w != w) {
        local.nan_count = saturating_increment(local.nan_count);
        codes[i] = 0;
      } else if (w < 0.0F) {
        local.clamped_count = saturating_increment(local.clamped_count);
        codes[i] = 0;
      } else if (w > scaling.max_rotor_speed_rad_s) {
        local.clamped_count = saturating_increment(local.clamped_count);
        codes[i] = static_cast<std::int16_t>(kRawCommandMax);
      } else {
        // 0 <= x <= 8191 (plus rounding): round half up, then cap for the w == max case.
        const float x = w * codes_per_rad_s + 0.5F;
        const auto code = static_cast<std::int32_t>(x);
        codes[i] = static_cast<std::int16_t>(code > kRawCommandMax ? kRawCommandMax : code);
      }
    }
  }
  if (flags != nullptr) *flags = local;
  return codes;
}

CanFrame make_raw_command_frame(const std::array<std::int16_t, kRotorCount>& codes, std::uint8_t transfer_id,
                                std::uint8_t source_node_id, RawCommandEncodeFlags* flags) {
  CanFrame frame;
  frame.extended = true;
  if (!is_valid_node_id(source_node_id)) {
    if (flags != nullptr) flags->invalid_node_id = true;
    frame.dlc = 0;  // not a DroneCAN frame: drivers and receivers drop it
    return frame;
  }
  frame.id = make_message_id(kRawCommandPriority, kRawCommandDataTypeId, source_node_id);
  for (std::size_t i = 0; i < kRotorCount; ++i) {
    std::int32_t c = codes[i];
    c = c > kRawCommandMax ? kRawCommandMax : (c < kRawCommandMin ? kRawCommandMin : c);
    dsdl_write_signed(frame.data.data(), kPayloadBytes, i * kRawCommandBits, c, kRawCommandBits);
  }
  frame.data[kPayloadBytes] = encode_tail_byte(TailByte{true, true, false, transfer_id});
  frame.dlc = kRawCommandDlc;
  return frame;
}

CanFrame encode_raw_command(const RotorCommand<float>& cmd, const RawCommandScaling& scaling,
                            std::uint8_t transfer_id, std::uint8_t source_node_id, RawCommandEncodeFlags* flags) {
  RawCommandEncodeFlags local;
  const std::array<std::int16_t, kRotorCount> codes = rotor_speeds_to_raw_command(cmd, scaling, &local);
  const CanFrame frame = make_raw_command_frame(codes, transfer_id, source_node_id, &local);
  if (flags != nullptr) *flags = local;
  return frame;
}

}  // namespace fc::protocol
