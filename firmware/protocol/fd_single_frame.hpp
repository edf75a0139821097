// The transport checks every single-frame CAN FD message of this project shares
// (ppcfc.VehicleStateFD's rules, docs/can-protocol.md "CAN FD frames"): the ID, the FD
// format, the one frame length the message is sent with, the tail byte of a single-frame
// transfer and the transfer-ID order. Used by the RawIMU and MocapPose receivers; the
// counters are each receiver's own struct with these fields.
#pragma once

#include <cstddef>
#include <cstdint>

#include "firmware/protocol/can_frame.hpp"
#include "firmware/protocol/tail_byte.hpp"
#include "firmware/protocol/vehicle_state_common.hpp"

namespace fc::protocol {

/// The receiver's memory of its last accepted transfer (receive time, transfer ID).
struct FdSingleFrameHistory {
  bool has_last = false;
  std::uint64_t last_receive_time_us = 0;
  std::uint8_t last_transfer_id = 0;
};

/// Checks, in order: extended (not_extended), message of `data_type_id` (unknown_id), from
/// `source_node_id` (wrong_source_node), FD format (not_fd), length == `frame_length`
/// (wrong_length), tail byte (byte frame_length - 1) start 1, end 1, toggle 0
/// (not_single_frame), transfer-ID order within `window_us` of the last accepted one
/// (duplicate_transfer_id / stale_transfer_id). Counts the first failing reason and returns
/// false, or returns true with the transfer ID in `transfer_id`.
template <typename Counters>
bool accept_fd_single_frame(const CanAnyFrame& frame, std::uint16_t data_type_id, std::uint8_t source_node_id,
                            std::uint8_t frame_length, const FdSingleFrameHistory& history,
                            std::uint64_t receive_time_us, std::uint32_t window_us, Counters& counters,
                            std::uint8_t& transfer_id) {
  if (!accept_message_id(frame.extended, frame.id, data_type_id, source_node_id, counters)) return false;
  if (!frame.fd) {
    saturating_bump(counters.not_fd);
    return false;
  }
  if (frame.length != frame_length) {
    saturating_bump(counters.wrong_length);
    return false;
  }
  const TailByte tail = decode_tail_byte(frame.data[static_cast<std::size_t>(frame_length) - 1U]);
  if (!tail.start_of_transfer || !tail.end_of_transfer || tail.toggle) {
    saturating_bump(counters.not_single_frame);
    return false;
  }
  if (!accept_transfer_id_order(history.has_last, history.last_receive_time_us, history.last_transfer_id,
                                receive_time_us, tail.transfer_id, window_us, counters)) {
    return false;
  }
  transfer_id = tail.transfer_id;
  return true;
}

/// uint56 little-endian (DSDL v0, byte-aligned) at byte `first_byte`.
inline std::uint64_t read_uint56(const std::uint8_t* data, std::size_t first_byte) {
  std::uint64_t v = 0;
  for (std::size_t b = 0; b < 7; ++b) v |= static_cast<std::uint64_t>(data[first_byte + b]) << (8U * b);
  return v;
}
inline void write_uint56(std::uint8_t* data, std::size_t first_byte, std::uint64_t v) {
  for (std::size_t b = 0; b < 7; ++b) data[first_byte + b] = static_cast<std::uint8_t>(v >> (8U * b));
}

}  // namespace fc::protocol
