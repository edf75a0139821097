// The single classic frame the single-frame codec harnesses (fuzz_raw_command.cpp,
// fuzz_arming_status.cpp) read first, shared with the seed generator so that a corpus
// written by the project's encoders is read back as the frame it was written from:
//   byte 0       the harness's flags: bit 0 standard (11-bit) frame, bit 1 the ID kept as
//                any 32-bit value (else masked to 29 bits, the usual case); bits 2..7 the
//                harness's own
//   bytes 1..4   CAN ID, little-endian
//   byte 5       DLC (taken mod 9)
//   bytes 6..13  the 8 data bytes (all of them, whatever the DLC)
// Apart from fuzz_input.hpp so that the harnesses of no CAN protocol need not include it.
#pragma once

#include <cstdint>
#include <string>

#include "firmware/protocol/can_frame.hpp"
#include "tests/fuzz/fuzz_input.hpp"

namespace fc::fuzz {

/// Bytes 1..13 of the layout above, as a frame; `flags` is byte 0, taken by the harness.
inline protocol::CanFrame take_can_frame(FuzzInput& in, std::uint8_t flags) {
  protocol::CanFrame frame;
  frame.extended = (flags & 1U) == 0;
  frame.id = in.take<std::uint32_t>();
  if ((flags & 2U) == 0) frame.id &= 0x1FFFFFFFU;  // mostly 29-bit ids, sometimes not
  frame.dlc = static_cast<std::uint8_t>(in.take<std::uint8_t>() % 9);
  for (auto& b : frame.data) b = in.take<std::uint8_t>();
  return frame;
}

/// Appends bytes 1..13 of the layout above (the generator's side; byte 0 is the harness's).
inline void append_can_frame(std::string& out, const protocol::CanFrame& f) {
  for (unsigned i = 0; i < 4; ++i) out.push_back(static_cast<char>((f.id >> (8U * i)) & 0xFFU));
  out.push_back(static_cast<char>(f.dlc));
  for (const std::uint8_t b : f.data) out.push_back(static_cast<char>(b));
}

}  // namespace fc::fuzz
