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
    ++frames_;
    return true;
  }

  /// Records read so far (the frames fed, for the frame accounting below).
  std::uint64_t frames() const { return frames_; }

 private:
  FuzzInput& in_;
  std::size_t data_bytes_;
  std::uint64_t time_us_ = 1'000'000;
  std::uint64_t frames_ = 0;
};

/// A record as the classic frame the classic receivers take (its length is 0..8 already).
inline protocol::CanFrame classic_frame(const StreamFrame& sf) {
  protocol::CanFrame frame;
  frame.id = sf.frame.id;
  frame.extended = sf.frame.extended;
  frame.dlc = sf.frame.length;
  for (std::size_t i = 0; i < frame.data.size(); ++i) frame.data[i] = sf.frame.data[i];
  return frame;
}

/// A classic multi-frame receiver's verdicts (transfers of N frames under the transfer CRC),
/// as its counters group them for the frame accounting.
struct TransferVerdicts {
  std::uint64_t own = 0;          ///< frames counted alone: id, source, DLC, missing start, toggle
  std::uint64_t whole = 0;        ///< transfers judged whole (N frames): accepted, bad CRC, transfer ID, value
  std::uint64_t dropped_short = 0;  ///< transfers dropped short (1 to N-1 frames): missing frame, timeout
  std::uint64_t malformed = 0;    ///< malformed transfers (1 to N frames)
};

/// Frame accounting: every frame fed is counted alone, or belongs to a transfer that was
/// counted (N frames for a whole one, 1 to N-1 for one dropped short, 1 to N for a malformed
/// one), or to the open transfer (0 to N-1 frames).
inline void check_frame_accounting(std::uint64_t frames, const TransferVerdicts& v, std::uint64_t frames_per_transfer) {
  const std::uint64_t n = frames_per_transfer;
  FUZZ_CHECK(frames >= v.own + n * v.whole);
  const std::uint64_t in_transfers = frames - v.own - n * v.whole;  // dropped ones and the open one
  FUZZ_CHECK(in_transfers >= v.dropped_short + v.malformed);
  FUZZ_CHECK(in_transfers <= (n - 1U) * (v.dropped_short + 1U) + n * v.malformed);
}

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
