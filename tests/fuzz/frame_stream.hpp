// The frame-stream format of the receiver harnesses, shared with the seed generator so
// that a corpus written by the project's encoders is read back frame for frame.
//
// One record per received frame:
//   byte 0      flags: bit 0 standard (11-bit) frame, bit 1 time steps backwards,
//               bit 2 CAN FD format, bit 3 bit-rate switch
//   bytes 1..2  time step [us], little-endian (added to, or with bit 1 subtracted from,
//               the receive clock, which starts at 1 s)
//   bytes 3..6  CAN ID, little-endian (any 32-bit value: ids beyond 29 bits included)
//   byte 7      length (classic: taken mod 9; FD: mod 65, any byte count the harness
//               passes through unchanged, invalid FD lengths included)
//   then        kClassicData (8) or kFdData (64) data bytes, by the harness's format
#pragma once

#include <cstdint>
#include <string>

#include "firmware/protocol/can_frame.hpp"
#include "tests/fuzz/fuzz_input.hpp"

namespace fc::fuzz {

inline constexpr std::size_t kClassicData = 8;
inline constexpr std::size_t kFdData = 64;

struct StreamFrame {
  protocol::CanAnyFrame frame;
  std::uint64_t time_us = 0;
};

class FrameStream {
 public:
  FrameStream(FuzzInput& in, std::size_t data_bytes) : in_(in), data_bytes_(data_bytes) {}

  bool next(StreamFrame& out) {
    if (in_.empty()) return false;
    const auto flags = in_.take<std::uint8_t>();
    const auto step_us = in_.take<std::uint16_t>();
    time_us_ = (flags & 2U) != 0 ? time_us_ - step_us : time_us_ + step_us;
    out.time_us = time_us_;
    out.frame = protocol::CanAnyFrame{};
    out.frame.extended = (flags & 1U) == 0;
    out.frame.fd = (flags & 4U) != 0;
    out.frame.bit_rate_switch = (flags & 8U) != 0;
    out.frame.id = in_.take<std::uint32_t>();
    out.frame.length = static_cast<std::uint8_t>(in_.take<std::uint8_t>() % (data_bytes_ + 1));
    for (std::size_t i = 0; i < data_bytes_; ++i) out.frame.data[i] = in_.take<std::uint8_t>();
    return true;
  }

 private:
  FuzzInput& in_;
  std::size_t data_bytes_;
  std::uint64_t time_us_ = 1'000'000;
};

/// Appends one record (the generator's side).
inline void append_record(std::string& out, const protocol::CanAnyFrame& f, std::uint16_t step_us, std::size_t data_bytes,
                          bool backwards = false) {
  std::uint8_t flags = 0;
  if (!f.extended) flags |= 1U;
  if (backwards) flags |= 2U;
  if (f.fd) flags |= 4U;
  if (f.bit_rate_switch) flags |= 8U;
  out.push_back(static_cast<char>(flags));
  out.push_back(static_cast<char>(step_us & 0xFFU));
  out.push_back(static_cast<char>(step_us >> 8U));
  for (unsigned i = 0; i < 4; ++i) out.push_back(static_cast<char>((f.id >> (8U * i)) & 0xFFU));
  out.push_back(static_cast<char>(f.length));
  for (std::size_t i = 0; i < data_bytes; ++i) out.push_back(static_cast<char>(f.data[i]));
}

}  // namespace fc::fuzz
