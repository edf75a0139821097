// Controller side of uavcan.equipment.esc.Status (esc_status.hpp): reassembles the
// three-frame transfers of one vehicle node from any stream of classic frames and hands out
// each complete, valid status.
//
// Every frame that is not part of a valid transfer is counted under exactly one reason (a
// frame that ends a transfer counts once, for that transfer); the last good status is never
// touched by a rejection. Checks, in order:
//   per frame:  extended? -> a message frame of data type 1034? -> from the configured node?
//               -> DLC 1..8 (a tail byte, at most 7 data bytes)? -> an open transfer older
//               than transfer_timeout_us is dropped (counted), the frame then judged alone
//               -> tail byte:
//     start:    the open transfer's start again (same transfer ID) is a wrong toggle; another
//               start drops the open transfer (missing frame); start = end (this type is
//               never a single frame), toggle 1, or fewer than 7 data bytes: malformed;
//     other:    no open transfer with this transfer ID: missing start; wrong toggle: the frame
//               is dropped, the transfer kept; a non-last frame with fewer than 7 data bytes,
//               or more payload than 16 bytes: malformed; the end with a length other than
//               16 (CRC + 14): malformed.
//   per transfer: CRC -> transfer ID order (transfer_id.hpp) within transfer_id_timeout_us of
//               the last accepted one (one counter for every ESC behind this node: the sender
//               counts transfer IDs per data type and node) -> esc_index below esc_count ->
//               values: voltage, current and temperature not infinite, voltage and
//               temperature not negative (NaN is taken as "not measured": the DSDL has no
//               other way to say it; counted in not_measured_values, never used as a number).
// A vehicle with one DroneCAN node per ESC takes one receiver per node.
// Fixed size, no heap, no exceptions; one call per received frame.
#pragma once

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>

#include "firmware/protocol/can_frame.hpp"
#include "firmware/protocol/dronecan_id.hpp"
#include "firmware/protocol/esc_status.hpp"
#include "firmware/protocol/tail_byte.hpp"
#include "firmware/protocol/transfer_crc.hpp"
#include "firmware/protocol/vehicle_state_common.hpp"

namespace fc::protocol {

struct EscStatusReceiverCounters {
  std::uint32_t accepted = 0;
  std::uint32_t not_measured_values = 0;    ///< of those: a NaN voltage, current or temperature
  // Frames rejected on their own:
  std::uint32_t not_extended = 0;
  std::uint32_t unknown_id = 0;             ///< not a message frame of data type 1034
  std::uint32_t wrong_source_node = 0;
  std::uint32_t wrong_dlc = 0;              ///< DLC 0 (no tail byte) or above 8
  std::uint32_t missing_start = 0;
  std::uint32_t wrong_toggle = 0;
  // Transfers dropped before completion:
  std::uint32_t missing_frame = 0;          ///< a new start while a transfer was open
  std::uint32_t malformed_transfer = 0;
  std::uint32_t transfer_timeout = 0;
  // Complete transfers rejected:
  std::uint32_t bad_crc = 0;
  std::uint32_t duplicate_transfer_id = 0;
  std::uint32_t stale_transfer_id = 0;
  std::uint32_t unknown_esc_index = 0;      ///< esc_index >= the configured ESC count
  std::uint32_t invalid_value = 0;          ///< an infinite value, a negative voltage or temperature

  constexpr std::uint32_t rejected() const {
    return not_extended + unknown_id + wrong_source_node + wrong_dlc + missing_start + wrong_toggle + missing_frame +
           malformed_transfer + transfer_timeout + bad_crc + duplicate_transfer_id + stale_transfer_id +
           unknown_esc_index + invalid_value;
  }
};

struct EscStatusReceiverConfig {
  std::uint8_t source_node_id = kPlantNodeId;
  std::uint8_t esc_count = static_cast<std::uint8_t>(kEscCount);
  /// The three frames leave the sender back to back; one transfer open this long is broken.
  std::uint32_t transfer_timeout_us = 100'000;
  /// Transfer ID order is trusted for 1 s after the last accepted status (40 transfers at 4 x
  /// 10 Hz: more than 16 lost in a row would make a new one look stale), later any is new.
  std::uint32_t transfer_id_timeout_us = 1'000'000;
};

class EscStatusReceiver {
 public:
  EscStatusReceiver() = default;
  explicit EscStatusReceiver(const EscStatusReceiverConfig& config) : config_(config) {}

  /// Feeds one frame (any ID). True when it completes a valid status (then `out` holds it).
  bool accept(const CanFrame& frame, std::uint64_t now_us, EscStatusMessage& out) {
    if (!accept_message_id(frame.extended, frame.id, kEscStatusDataTypeId, config_.source_node_id, counters_)) {
      return false;
    }
    if (frame.dlc == 0U || frame.dlc > 8U) return reject(counters_.wrong_dlc);
    if (open_ && now_us - open_since_us_ > config_.transfer_timeout_us) {  // unsigned: a clock gone back is "old"
      saturating_bump(counters_.transfer_timeout);
      open_ = false;
    }
    const std::size_t data = frame.dlc - 1U;
    const TailByte tail = decode_tail_byte(frame.data[data]);
    if (tail.start_of_transfer) {
      if (open_ && tail.transfer_id == open_transfer_id_) return reject(counters_.wrong_toggle);
      if (open_) {
        saturating_bump(counters_.missing_frame);
        open_ = false;
      }
      if (tail.end_of_transfer || tail.toggle || data != kFrameDataBytes) return reject(counters_.malformed_transfer);
      open_ = true;
      open_transfer_id_ = tail.transfer_id;
      open_since_us_ = now_us;
      next_toggle_ = true;
      length_ = 0;
      append(frame.data.data(), data);
      return false;
    }
    if (!open_ || tail.transfer_id != open_transfer_id_) return reject(counters_.missing_start);
    if (tail.toggle != next_toggle_) return reject(counters_.wrong_toggle);
    next_toggle_ = !next_toggle_;
    if ((!tail.end_of_transfer && data != kFrameDataBytes) || length_ + data > kStreamBytes) {
      open_ = false;
      return reject(counters_.malformed_transfer);
    }
    append(frame.data.data(), data);
    if (!tail.end_of_transfer) return false;
    open_ = false;
    if (length_ != kStreamBytes) return reject(counters_.malformed_transfer);
    return complete(now_us, out);
  }

  const EscStatusReceiverCounters& counters() const { return counters_; }
  const EscStatusReceiverConfig& config() const { return config_; }

 private:
  static constexpr std::size_t kStreamBytes = 2U + kEscStatusPayloadBytes;  ///< CRC, then payload
  static constexpr TransferCrc kCrcSeed = transfer_crc_seed(kEscStatusSignature);

  static bool reject(std::uint32_t& counter) {
    saturating_bump(counter);
    return false;
  }
  void append(const std::uint8_t* bytes, std::size_t count) {
    for (std::size_t i = 0; i < count; ++i) stream_[length_ + i] = bytes[i];
    length_ += count;
  }

  bool complete(std::uint64_t now_us, EscStatusMessage& out) {
    EscStatusPayload payload{};
    for (std::size_t i = 0; i < payload.size(); ++i) payload[i] = stream_[2U + i];
    const auto crc = static_cast<std::uint16_t>(stream_[0] | (stream_[1] << 8U));
    if (transfer_crc_from_seed(kCrcSeed, payload.data(), payload.size()) != crc) return reject(counters_.bad_crc);
    if (!accept_transfer_id_order(has_last_, last_time_us_, last_transfer_id_, now_us, open_transfer_id_,
                                  config_.transfer_id_timeout_us, counters_)) {
      return false;
    }
    const EscStatusMessage m = unpack_esc_status(payload);
    if (m.esc_index >= config_.esc_count) return reject(counters_.unknown_esc_index);
    const float values[3] = {m.voltage_v, m.current_a, m.temperature_k};
    bool not_measured = false;
    for (const float v : values) {
      if (std::isinf(v)) return reject(counters_.invalid_value);
      not_measured = not_measured || std::isnan(v);
    }
    if (m.voltage_v < 0.0F || m.temperature_k < 0.0F) return reject(counters_.invalid_value);  // NaN compares false
    if (not_measured) saturating_bump(counters_.not_measured_values);
    has_last_ = true;
    last_time_us_ = now_us;
    last_transfer_id_ = open_transfer_id_;
    saturating_bump(counters_.accepted);
    out = m;
    return true;
  }

  EscStatusReceiverConfig config_{};
  EscStatusReceiverCounters counters_{};
  bool has_last_ = false;
  std::uint64_t last_time_us_ = 0;
  std::uint8_t last_transfer_id_ = 0;
  bool open_ = false;
  std::uint8_t open_transfer_id_ = 0;
  std::uint64_t open_since_us_ = 0;
  bool next_toggle_ = false;
  std::size_t length_ = 0;
  std::array<std::uint8_t, kStreamBytes> stream_{};
};

}  // namespace fc::protocol
