// Controller side of ppcfc.VehicleStateFD: BasicVehicleStateFdReceiver (one CAN FD frame
// in, float or double state out). No double arithmetic in the float instantiation: the
// values are checked as the float32 they are on the wire, against float limits.
//
// Every frame is either accepted or rejected under exactly one reason; a rejection never
// touches the last good sample. Checks, in order:
//   1. extended (29-bit) frame                                  -> not_extended
//   2. a message frame (not a service frame) of data type 20401 -> unknown_id
//   3. from config.source_node_id                               -> wrong_source_node
//      (1-3: accept_message_id(), shared with vehicle_state_receiver.cpp)
//   4. CAN FD format (a classic frame with this ID is not ours) -> not_fd
//   5. length exactly 64 (DLC 15)                               -> wrong_length
//   6. tail byte (byte 63) start = 1, end = 1, toggle = 0       -> not_single_frame
//   7. frame CRC (bytes 55..56) over the rest of the frame     -> bad_crc
//      (after the format checks: the CRC is defined for this frame layout only; before the
//      transfer ID: a corrupted tail byte must not count as a duplicate or stale transfer)
//   8. transfer ID order (transfer_id.hpp), only while the last accepted sample is
//      younger than config.transfer_id_timeout_us by receive time (unsigned difference:
//      a clock that went backwards counts as older; accept_transfer_id_order(), shared
//      with vehicle_state_receiver.cpp)     -> duplicate_transfer_id / stale_transfer_id
//   9. all twelve values finite and within VehicleStateFdLimits -> invalid_value
//      (recorded as latest_invalid_sample() when its sample time passes 10 and 11)
//  10. sample time not older than the last accepted one, in the same window as 8 (after
//      it any sample time is accepted: a sender that restarted its clock, or one far-future
//      stamp, must not lock the receiver out for good)      -> sample_time_backwards
//  11. sample time not ahead of the last accepted one by more than the receive time
//      elapsed + kVehicleStateFdSampleTimeAheadMarginUs (vehicle_state_fd.hpp says why
//      5 ms), in the same window (after it any time is accepted) -> sample_time_ahead
// The frame is judged as a whole before its sample time is trusted: a frame carrying an
// invalid value is counted as invalid_value even if its sample time also went backwards
// or jumped ahead.
// Accepted: a sample time equal to the last one is a repeated sample (counted, and
// latest_is_repeat()), e.g. the sender retransmitting its last state.
#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdint>

#include "firmware/protocol/dronecan_id.hpp"
#include "firmware/protocol/dsdl_bits.hpp"
#include "firmware/protocol/tail_byte.hpp"
#include "firmware/protocol/transfer_id.hpp"
#include "firmware/protocol/vehicle_state_common.hpp"
#include "firmware/protocol/vehicle_state_fd.hpp"
#include "firmware/protocol/vehicle_state_fd_detail.hpp"

namespace fc::protocol {
namespace {

// Float limits for both receivers: the values travel as float32, and the sender checks
// them in double before rounding, so a value it sent at a limit (e.g. roll = pi/2 rounds
// to float(pi/2) > pi/2) is accepted by the float and the double receiver alike.
constexpr VehicleStateValues<float> kLimits = detail::fd_value_limits<float>();

}  // namespace

template <typename Scalar>
bool BasicVehicleStateFdReceiver<Scalar>::accept(const CanAnyFrame& frame, std::uint64_t receive_time_us) {
  invalid_sample_ = InvalidSample{};
  if (!accept_message_id(frame.extended, frame.id, kVehicleStateFdDataTypeId, config_.source_node_id, counters_)) {
    return false;
  }
  if (!frame.fd) {
    saturating_bump(counters_.not_fd);
    return false;
  }
  if (frame.length != kVehicleStateFdLength) {
    saturating_bump(counters_.wrong_length);
    return false;
  }
  const TailByte tail = decode_tail_byte(frame.data[detail::kFdTailByte]);
  if (!tail.start_of_transfer || !tail.end_of_transfer || tail.toggle) {
    saturating_bump(counters_.not_single_frame);
    return false;
  }
  const std::uint8_t* const data = frame.data.data();
  if (detail::fd_stored_crc(data) != detail::fd_frame_crc(data)) {
    saturating_bump(counters_.bad_crc);
    return false;
  }
  if (!accept_transfer_id_order(has_state_, latest_receive_time_us_, latest_transfer_id_, receive_time_us,
                                tail.transfer_id, config_.transfer_id_timeout_us, counters_)) {
    return false;
  }

  const std::size_t size = frame.data.size();
  const std::uint64_t sample_time_us =
      static_cast<std::uint64_t>(dsdl_read_unsigned(data, size, detail::kFdSampleTimeBit, 32)) |
      (static_cast<std::uint64_t>(dsdl_read_unsigned(data, size, detail::kFdSampleTimeBit + 32U, 24)) << 32U);
  const bool behind = has_state_ && sample_time_us < latest_sample_time_us_;
  const bool in_window = has_state_ && receive_time_us - latest_receive_time_us_ < config_.transfer_id_timeout_us;
  // In the window receive_time_us - latest_receive_time_us_ < 2^32, so the sum cannot wrap.
  const bool ahead = in_window && !behind &&
                     sample_time_us - latest_sample_time_us_ >
                         (receive_time_us - latest_receive_time_us_) + kVehicleStateFdSampleTimeAheadMarginUs;
  VehicleStateValues<Scalar> values{};
  for (std::size_t i = 0; i < values.size(); ++i) {
    const float v = std::bit_cast<float>(dsdl_read_unsigned(data, size, detail::fd_value_bit(i), 32));
    // Written so that NaN fails it too.
    if (!(std::fabs(v) <= kLimits[i])) {
      saturating_bump(counters_.invalid_value);
      if (!behind && !ahead) invalid_sample_ = InvalidSample{true, sample_time_us, tail.transfer_id};
      return false;
    }
    values[i] = static_cast<Scalar>(v);
  }

  if (behind && in_window) {
    saturating_bump(counters_.sample_time_backwards);
    return false;
  }
  if (ahead) {
    saturating_bump(counters_.sample_time_ahead);
    return false;
  }

  latest_is_repeat_ = has_state_ && sample_time_us == latest_sample_time_us_ && in_window;
  if (latest_is_repeat_) saturating_bump(counters_.repeated_samples);
  state_ = unflatten_state(values);
  latest_transfer_id_ = tail.transfer_id;
  latest_receive_time_us_ = receive_time_us;
  latest_sample_time_us_ = sample_time_us;
  has_state_ = true;
  saturating_bump(counters_.accepted);
  return true;
}

template class BasicVehicleStateFdReceiver<float>;
template class BasicVehicleStateFdReceiver<double>;

}  // namespace fc::protocol
