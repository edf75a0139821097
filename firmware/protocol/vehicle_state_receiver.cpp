#include "firmware/protocol/vehicle_state_receiver.hpp"

#include "firmware/protocol/tail_byte.hpp"
#include "firmware/protocol/transfer_crc.hpp"
#include "firmware/protocol/transfer_id.hpp"
#include "firmware/protocol/vehicle_state_common.hpp"

namespace fc::protocol {
namespace {

constexpr std::uint8_t kFrameDlc = 8;
constexpr std::uint8_t kFramesPerTransfer = 3;
constexpr std::size_t kPiece = kFrameDlc - 1U;  // data bytes per frame before the tail byte

static_assert(kFramesPerTransfer * kPiece == 2 + kVehicleStatePayloadBytes, "three full frames per transfer");

constexpr TransferCrc kCrcSeed = transfer_crc_seed(kVehicleStateSignature);  // folded at compile time

void bump(std::uint32_t& counter) { saturating_bump(counter); }  // vehicle_state_common.hpp

}  // namespace

template <typename Scalar>
bool BasicVehicleStateReceiver<Scalar>::accept(const CanFrame& frame, std::uint64_t timestamp_us) {
  if (!accept_message_id(frame.extended, frame.id, kVehicleStateDataTypeId, config_.source_node_id, counters_)) {
    return false;
  }
  if (frame.dlc != kFrameDlc) {
    bump(counters_.wrong_dlc);
    return false;
  }
  // Unsigned difference: a clock that went backwards reads as "very old" (dropped).
  if (open_ && timestamp_us - open_timestamp_us_ > config_.transfer_timeout_us) {
    bump(counters_.transfer_timeout);
    open_ = false;
  }

  const TailByte tail = decode_tail_byte(frame.data[kPiece]);
  if (tail.start_of_transfer) {
    if (open_ && tail.transfer_id == open_transfer_id_) {
      bump(counters_.wrong_toggle);  // the start frame again: keep the transfer it started
      return false;
    }
    if (open_) {
      bump(counters_.missing_frame);
      open_ = false;
    }
    if (tail.end_of_transfer || tail.toggle) {
      bump(counters_.malformed_transfer);
      return false;
    }
    open_ = true;
    open_transfer_id_ = tail.transfer_id;
    open_timestamp_us_ = timestamp_us;
    frames_received_ = 1;
    next_toggle_ = true;
    for (std::size_t i = 0; i < kPiece; ++i) buffer_[i] = frame.data[i];
    return false;
  }

  if (!open_ || tail.transfer_id != open_transfer_id_) {
    bump(counters_.missing_start);
    return false;
  }
  if (tail.toggle != next_toggle_) {
    bump(counters_.wrong_toggle);
    return false;
  }
  for (std::size_t i = 0; i < kPiece; ++i) buffer_[frames_received_ * kPiece + i] = frame.data[i];
  frames_received_ = static_cast<std::uint8_t>(frames_received_ + 1U);
  next_toggle_ = !next_toggle_;

  const bool last_expected = frames_received_ == kFramesPerTransfer;
  if (tail.end_of_transfer != last_expected) {
    bump(counters_.malformed_transfer);
    open_ = false;
    return false;
  }
  if (!last_expected) return false;
  open_ = false;
  return complete_transfer(timestamp_us);
}

template <typename Scalar>
bool BasicVehicleStateReceiver<Scalar>::complete_transfer(std::uint64_t timestamp_us) {
  VehicleStatePayload payload{};
  for (std::size_t i = 0; i < payload.size(); ++i) payload[i] = buffer_[2 + i];
  const auto received_crc = static_cast<std::uint16_t>(buffer_[0] | (buffer_[1] << 8));
  if (transfer_crc_from_seed(kCrcSeed, payload.data(), payload.size()) != received_crc) {
    bump(counters_.bad_crc);
    return false;
  }
  if (!accept_transfer_id_order(has_state_, latest_timestamp_us_, latest_transfer_id_, timestamp_us, open_transfer_id_,
                                config_.transfer_id_timeout_us, counters_)) {
    return false;
  }
  VehicleState<Scalar> decoded{};
  if (!unpack_vehicle_state(payload, decoded)) {
    bump(counters_.invalid_value);
    return false;
  }
  state_ = decoded;
  latest_timestamp_us_ = timestamp_us;
  latest_transfer_id_ = open_transfer_id_;
  has_state_ = true;
  bump(counters_.accepted);
  return true;
}

template class BasicVehicleStateReceiver<float>;
template class BasicVehicleStateReceiver<double>;

}  // namespace fc::protocol
