// RawCommand (firmware/protocol/raw_command.hpp), both directions.
//
// Input: a frame as received (flags, id, dlc, 8 data bytes: fuzz_can_frame.hpp), the
// plant's scaling (any float bit pattern), then four rotor speeds and a scaling for the
// encoder (any class).
// Invariants:
//   decode: ok() iff status kOk; not ok -> every speed 0; ok -> every speed finite and in
//           [0, max_rotor_speed_rad_s], negative_count = the number of negative raw codes,
//           re-encoding the decoded speeds gives back the (non-negative) codes received.
//   encode: a frame of DLC 8 (0 only for an invalid node) that decodes again; every code
//           in 0..8191; NaN -> 0 and counted; out of range -> clamped and counted; an
//           invalid scaling -> all four 0 and flagged.
#include <cmath>
#include <cstdint>

#include "firmware/protocol/raw_command.hpp"
#include "tests/fuzz/fuzz_can_frame.hpp"
#include "tests/fuzz/fuzz_input.hpp"

namespace {
using namespace fc::protocol;

// The documented rule: > 0, finite, and 8191 / scale finite (a denormal scale is refused).
bool valid_scale(float s) { return s > 0.0F && std::isfinite(s) && std::isfinite(8191.0F / s); }

void check_decode(const CanFrame& frame, const RawCommandScaling& scaling) {
  const RawCommandDecodeResult r = decode_raw_command(frame, scaling);
  FUZZ_CHECK(r.ok() == (r.status == RawCommandDecodeStatus::kOk));
  if (r.status == RawCommandDecodeStatus::kInvalidScaling) FUZZ_CHECK(!valid_scale(scaling.max_rotor_speed_rad_s));
  if (!r.ok()) {
    for (double w : r.command.rotor_speed_rad_s) FUZZ_CHECK(w == 0.0);
    return;
  }
  FUZZ_CHECK(frame.extended && frame.dlc == kRawCommandDlc);
  unsigned negatives = 0;
  for (std::size_t i = 0; i < fc::kRotorCount; ++i) {
    const double w = r.command.rotor_speed_rad_s[i];
    FUZZ_CHECK(std::isfinite(w));
    FUZZ_CHECK(w >= 0.0 && w <= static_cast<double>(scaling.max_rotor_speed_rad_s) * (1.0 + 1e-12));
    FUZZ_CHECK(r.raw[i] >= kRawCommandMin && r.raw[i] <= kRawCommandMax);
    if (r.raw[i] < 0) ++negatives;
  }
  FUZZ_CHECK(r.negative_count == negatives);
  // Round trip: the decoded speed of code c re-encodes to c (the float scaling rounds
  // the speed, but never by half a code).
  fc::RotorCommand<float> back;
  for (std::size_t i = 0; i < fc::kRotorCount; ++i) back.rotor_speed_rad_s[i] = static_cast<float>(r.command.rotor_speed_rad_s[i]);
  const auto codes = rotor_speeds_to_raw_command(back, scaling);
  if (scaling.max_rotor_speed_rad_s >= 1e-3F && scaling.max_rotor_speed_rad_s <= 1e30F) {
    for (std::size_t i = 0; i < fc::kRotorCount; ++i) {
      FUZZ_CHECK(codes[i] == (r.raw[i] < 0 ? 0 : r.raw[i]));
    }
  }
}

void check_encode(const fc::RotorCommand<float>& cmd, const RawCommandScaling& scaling, std::uint8_t transfer_id,
                  std::uint8_t node) {
  RawCommandEncodeFlags flags;
  const CanFrame frame = encode_raw_command(cmd, scaling, transfer_id, node, &flags);
  const bool node_ok = node >= 1 && node <= 127;
  FUZZ_CHECK(flags.invalid_node_id == !node_ok);
  if (!node_ok) {
    FUZZ_CHECK(frame.dlc == 0);
    return;
  }
  FUZZ_CHECK(frame.dlc == kRawCommandDlc);
  FUZZ_CHECK(flags.invalid_scaling == !valid_scale(scaling.max_rotor_speed_rad_s));
  RawCommandScaling any_scale;  // decode with a valid scale: only the codes matter here
  const RawCommandDecodeResult r = decode_raw_command(frame, any_scale, node);
  FUZZ_CHECK(r.ok());
  FUZZ_CHECK(r.transfer_id == (transfer_id & 31U));
  unsigned nans = 0, clamped = 0;
  for (std::size_t i = 0; i < fc::kRotorCount; ++i) {
    const float w = cmd.rotor_speed_rad_s[i];
    const std::int16_t code = r.raw[i];
    FUZZ_CHECK(code >= 0 && code <= kRawCommandMax);
    if (flags.invalid_scaling) {
      FUZZ_CHECK(code == 0);
      continue;
    }
    const float max = scaling.max_rotor_speed_rad_s;
    if (std::isnan(w)) {
      ++nans;
      FUZZ_CHECK(code == 0);
    } else if (w < 0.0F) {
      ++clamped;
      FUZZ_CHECK(code == 0);
    } else if (w > max) {
      ++clamped;
      FUZZ_CHECK(code == kRawCommandMax);
    } else {
      // Linear mapping, rounded: within half a code (plus float rounding) of 8191 w / max.
      const double exact = 8191.0 * static_cast<double>(w) / static_cast<double>(max);
      FUZZ_CHECK(std::fabs(static_cast<double>(code) - exact) <= 0.5 + 1e-3 * (1.0 + exact));
    }
  }
  if (!flags.invalid_scaling) {
    FUZZ_CHECK(flags.nan_count == nans);
    FUZZ_CHECK(flags.clamped_count == clamped);
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  fc::fuzz::FuzzInput in(data, size);
  const std::uint8_t flags = in.take<std::uint8_t>();
  const CanFrame frame = fc::fuzz::take_can_frame(in, flags);
  RawCommandScaling decode_scaling;
  if ((flags & 4U) != 0) decode_scaling.max_rotor_speed_rad_s = fc::fuzz::take_scalar<float>(in, 500.0F);
  check_decode(frame, decode_scaling);

  fc::RotorCommand<float> cmd;
  for (float& w : cmd.rotor_speed_rad_s) w = fc::fuzz::take_scalar<float>(in, 600.0F);
  RawCommandScaling encode_scaling;
  if ((flags & 8U) != 0) encode_scaling.max_rotor_speed_rad_s = fc::fuzz::take_scalar<float>(in, 500.0F);
  const std::uint8_t transfer_id = in.take<std::uint8_t>();
  const std::uint8_t node = (flags & 16U) != 0 ? in.take<std::uint8_t>() : kFlightControllerNodeId;
  check_encode(cmd, encode_scaling, transfer_id, node);
  return 0;
}
