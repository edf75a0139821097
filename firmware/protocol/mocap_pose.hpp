// ppcfc.MocapPose (data type 20403, firmware/protocol/dsdl/ppcfc/20403.MocapPose.uavcan):
// a motion-capture pose fix (position, attitude quaternion, the time it describes) in ONE
// CAN FD frame of 48 bytes, for the flight controller's estimator. No standard DroneCAN
// type carries an external pose (uavcan.equipment.ahrs.Solution has no position,
// gnss.Fix2 is geodetic with metre-level semantics), so a vendor type next to 20400..20402.
//
// Frame: extended ID make_message_id(kMocapPosePriority, 20403, source), FD with bit-rate
// switching, length 48 (DLC 14): 35 payload bytes (below), zero padding, tail byte 47.
//   bytes  0..6   capture_time_us  uint56 little-endian
//   bytes  7..18  position_m[3]    float32 little-endian each
//   bytes 19..34  attitude_wxyz[4] float32
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "firmware/interfaces/inertial_sensors.hpp"
#include "firmware/protocol/can_frame.hpp"
#include "firmware/protocol/dronecan_id.hpp"
#include "firmware/protocol/fd_single_frame.hpp"

namespace fc::protocol {

inline constexpr std::uint16_t kMocapPoseDataTypeId = 20403;
inline constexpr std::uint8_t kMocapPosePriority = 16;
inline constexpr std::uint8_t kMocapPoseFrameLength = 48;
inline constexpr std::uint8_t kMocapPosePayloadBytes = 35;

struct MocapPoseLimits {
  static constexpr float kPositionM = 1000.0F;
  /// | |q|^2 - 1 | above this is not a rotation (float32 rounding of a unit quaternion is
  /// about 1e-7; a mocap bridge normalises its output).
  static constexpr float kQuaternionNormSquaredTolerance = 1e-3F;
};

struct MocapPoseEncodeReport {
  /// Bit i (0..6: position x y z, q w x y z) set when that value was sent as NaN.
  std::uint8_t invalid_field_mask = 0;
  bool invalid_node_id = false;
  bool capture_time_clamped = false;
};

/// Sender side: one frame (fix.valid is not looked at: a fix that is not valid is not
/// sent). Returns false (out untouched) only for an invalid node ID.
bool encode_mocap_pose(const PoseFix<double>& fix, std::uint64_t capture_time_us, std::uint8_t transfer_id,
                       std::uint8_t source_node_id, CanAnyFrame& out, MocapPoseEncodeReport* report = nullptr);

struct MocapPoseReceiverCounters {
  std::uint32_t accepted = 0;
  std::uint32_t repeated_samples = 0;       ///< of those: same capture time as the previous one
  std::uint32_t not_extended = 0;
  std::uint32_t unknown_id = 0;             ///< not a message frame of data type 20403
  std::uint32_t wrong_source_node = 0;
  std::uint32_t not_fd = 0;
  std::uint32_t wrong_length = 0;           ///< FD length other than 48
  std::uint32_t not_single_frame = 0;
  std::uint32_t duplicate_transfer_id = 0;
  std::uint32_t stale_transfer_id = 0;
  std::uint32_t invalid_value = 0;          ///< NaN, infinity, position beyond its limit, not a unit quaternion
  std::uint32_t sample_time_backwards = 0;  ///< capture time older than the last accepted one (in the window)

  constexpr std::uint32_t rejected() const {
    return not_extended + unknown_id + wrong_source_node + not_fd + wrong_length + not_single_frame +
           duplicate_transfer_id + stale_transfer_id + invalid_value + sample_time_backwards;
  }
};

struct MocapPoseReceiverConfig {
  std::uint8_t source_node_id = kPlantNodeId;
  /// 16 mocap frames at 100 Hz: the transfer-ID order is trusted while the last accepted
  /// fix is younger than this (the same 16 transfers as the 1 kHz messages' 16 ms).
  std::uint32_t transfer_id_timeout_us = 160000;
};

template <typename Scalar>
class BasicMocapPoseReceiver {
 public:
  BasicMocapPoseReceiver() = default;
  explicit BasicMocapPoseReceiver(const MocapPoseReceiverConfig& config) : config_(config) {}

  bool accept(const CanAnyFrame& frame, std::uint64_t receive_time_us);

  /// The last accepted fix (valid = true).
  const PoseFix<Scalar>& latest_fix() const { return fix_; }
  bool has_fix() const { return history_.has_last; }
  std::uint64_t latest_capture_time_us() const { return latest_capture_time_us_; }
  std::uint64_t latest_receive_time_us() const { return history_.last_receive_time_us; }
  std::uint8_t latest_transfer_id() const { return history_.last_transfer_id; }
  bool latest_is_repeat() const { return latest_is_repeat_; }
  const MocapPoseReceiverCounters& counters() const { return counters_; }

 private:
  MocapPoseReceiverConfig config_{};
  FdSingleFrameHistory history_{};
  PoseFix<Scalar> fix_{};
  std::uint64_t latest_capture_time_us_ = 0;
  bool latest_is_repeat_ = false;
  MocapPoseReceiverCounters counters_{};
};

using MocapPoseReceiver = BasicMocapPoseReceiver<float>;
using MocapPoseReceiverDouble = BasicMocapPoseReceiver<double>;
extern template class BasicMocapPoseReceiver<float>;
extern template class BasicMocapPoseReceiver<double>;

inline constexpr AcceptanceFilter kFlightControllerPoseRxFilter = message_filter(kMocapPoseDataTypeId, kPlantNodeId);

}  // namespace fc::protocol
