// fc_node's vehicle-state input: the single-frame CAN FD message (ppcfc.VehicleStateFD,
// the SIL default) or the classic three-frame transfer (ppcfc.VehicleState), chosen at
// start, behind one interface for the node's loops (docs/can-protocol.md).
//
// The sample clock: the FD message carries the sender's sample time; the classic one does
// not, so its clock is the count of accepted transfers x 1 ms (the plant's period). In
// lockstep that clock is the controller's time (the plant is the time master).
#pragma once

#include <cstdint>
#include <cstdio>

#include "firmware/interfaces/vehicle_io.hpp"
#include "firmware/protocol/can_frame.hpp"
#include "firmware/protocol/dronecan_id.hpp"
#include "firmware/protocol/vehicle_state_fd.hpp"
#include "firmware/protocol/vehicle_state_receiver.hpp"

namespace fc::app::linux_node {

enum class StateFormat : std::uint8_t { kFd, kClassic };

inline const char* state_format_name(StateFormat f) { return f == StateFormat::kFd ? "fd" : "classic"; }

template <typename T>
class StateLink {
 public:
  StateLink(StateFormat format, std::uint32_t transfer_timeout_us, std::uint32_t transfer_id_timeout_us)
      : format_(format),
        classic_(fc::protocol::VehicleStateReceiverConfig{fc::protocol::kPlantNodeId, transfer_timeout_us,
                                                          transfer_id_timeout_us}),
        fd_(fc::protocol::VehicleStateFdReceiverConfig{fc::protocol::kPlantNodeId, transfer_id_timeout_us}) {}

  StateFormat format() const { return format_; }
  bool needs_fd_frames() const { return format_ == StateFormat::kFd; }
  fc::protocol::AcceptanceFilter filter() const {
    return format_ == StateFormat::kFd ? fc::protocol::kFlightControllerFdRxFilter
                                       : fc::protocol::kFlightControllerRxFilter;
  }

  /// One received frame; true when it completed a valid sample.
  bool accept(const fc::protocol::CanAnyFrame& frame, std::uint64_t receive_time_us) {
    if (format_ == StateFormat::kFd) return fd_.accept(frame, receive_time_us);
    fc::protocol::CanFrame classic;
    if (!fc::protocol::to_classic(frame, classic)) {
      ++fd_frames_on_classic_link_;  // an FD frame with the classic state's ID
      return false;
    }
    return classic_.accept(classic, receive_time_us);
  }

  const VehicleState<T>& latest_state() const {
    return format_ == StateFormat::kFd ? fd_.latest_state() : classic_.latest_state();
  }
  bool has_state() const { return format_ == StateFormat::kFd ? fd_.has_state() : classic_.has_state(); }
  std::uint64_t latest_receive_time_us() const {
    return format_ == StateFormat::kFd ? fd_.latest_timestamp_us() : classic_.latest_timestamp_us();
  }
  std::uint8_t latest_transfer_id() const {
    return format_ == StateFormat::kFd ? fd_.latest_transfer_id() : classic_.latest_transfer_id();
  }
  std::uint64_t latest_sample_time_us() const {
    return format_ == StateFormat::kFd ? fd_.latest_sample_time_us()
                                       : std::uint64_t{classic_.counters().accepted} * 1000U;
  }
  std::uint32_t accepted() const {
    return format_ == StateFormat::kFd ? fd_.counters().accepted : classic_.counters().accepted;
  }
  std::uint32_t rejected() const {
    return format_ == StateFormat::kFd ? fd_.counters().rejected()
                                       : classic_.counters().rejected() + fd_frames_on_classic_link_;
  }
  std::uint32_t repeated_samples() const { return format_ == StateFormat::kFd ? fd_.counters().repeated_samples : 0U; }

  /// The last frame was a sample rejected only for an invalid value (FD only: the classic
  /// transfer's sample time is not on the wire): its sample time and transfer ID.
  bool latest_invalid_sample(std::uint64_t& sample_time_us, std::uint8_t& transfer_id) const {
    if (format_ != StateFormat::kFd || !fd_.latest_invalid_sample().present) return false;
    sample_time_us = fd_.latest_invalid_sample().sample_time_us;
    transfer_id = fd_.latest_invalid_sample().transfer_id;
    return true;
  }

  /// `"rejected": {...}` with this format's reasons (for fc_node.json); false when the
  /// stream refused it.
  bool write_rejected_json(std::FILE* f) const {
    if (format_ == StateFormat::kFd) {
      const auto& c = fd_.counters();
      return std::fprintf(f,
                   "\"rejected\": {\"not_extended\": %u, \"unknown_id\": %u, \"wrong_source_node\": %u, \"not_fd\": %u,"
                   " \"wrong_length\": %u, \"not_single_frame\": %u, \"duplicate_transfer_id\": %u,"
                   " \"stale_transfer_id\": %u, \"sample_time_backwards\": %u, \"invalid_value\": %u}",
                   c.not_extended, c.unknown_id, c.wrong_source_node, c.not_fd, c.wrong_length, c.not_single_frame,
                   c.duplicate_transfer_id, c.stale_transfer_id, c.sample_time_backwards, c.invalid_value) >= 0;
    }
    const auto& c = classic_.counters();
    return std::fprintf(f,
                 "\"rejected\": {\"not_extended\": %u, \"unknown_id\": %u, \"wrong_source_node\": %u, \"wrong_dlc\": %u,"
                 " \"missing_start\": %u, \"wrong_toggle\": %u, \"missing_frame\": %u, \"malformed_transfer\": %u,"
                 " \"transfer_timeout\": %u, \"bad_crc\": %u, \"duplicate_transfer_id\": %u, \"stale_transfer_id\": %u,"
                 " \"invalid_value\": %u, \"fd_frame\": %u}",
                 c.not_extended, c.unknown_id, c.wrong_source_node, c.wrong_dlc, c.missing_start, c.wrong_toggle,
                 c.missing_frame, c.malformed_transfer, c.transfer_timeout, c.bad_crc, c.duplicate_transfer_id,
                 c.stale_transfer_id, c.invalid_value, fd_frames_on_classic_link_) >= 0;
  }

 private:
  StateFormat format_;
  fc::protocol::BasicVehicleStateReceiver<T> classic_;
  fc::protocol::BasicVehicleStateFdReceiver<T> fd_;
  std::uint32_t fd_frames_on_classic_link_ = 0;
};

}  // namespace fc::app::linux_node
