// ppcfc.VehicleStateFD (data type 20401): the vehicle state as IEEE-754 float32 values in
// ONE CAN FD frame, with the sender's sample time. The SIL's default state message.
//
// Why it exists (docs/can-protocol.md, "VehicleStateFD"): the composite controllers
// amplify a perturbation of 1e-7 rad in roll/pitch during the first 2 s of the helix to
// about 1 mm of trajectory, so no fixed-point layout that fits classic CAN at 1 kHz keeps
// the SIL within 1 mm of the in-process run; float32 is what the float controller sees
// in process (fc::cast_state<float>), so it loses nothing.
//
// Frame: extended ID make_message_id(kVehicleStatePriority, kVehicleStateFdDataTypeId,
// source), FD format with bit-rate switching, length 64 (DLC 15). DroneCAN on CAN FD
// (specification 4.4): single-frame transfer, payload from byte 0, zero padding to the
// quantised length, tail byte (start 1, end 1, toggle 0, transfer ID) in the last byte,
// and in two of the spare bytes a frame CRC of ours (kVehicleStateFdCrcFirstByte):
//   bytes  0..6   sample_time_us, uint56 little-endian (the sender's clock; the plant's
//                 simulated time)
//   bytes  7..18  position_m[3]        float32 little-endian each
//   bytes 19..30  velocity_m_s[3]
//   bytes 31..42  euler_rad[3]         (roll, pitch, yaw; yaw wrapped to [-pi, pi])
//   bytes 43..54  body_rate_rad_s[3]
//   bytes 55..56  frame CRC, uint16 little-endian: CRC-16-CCITT-FALSE (transfer_crc.hpp)
//                 seeded with kVehicleStateFdSignature, over bytes 0..54, then 57..63
//                 (every byte of the frame but the CRC itself, tail byte included)
//   bytes 57..62  zero padding
//   byte  63      tail byte
// Why a CRC although DroneCAN single-frame transfers have none: the CAN FD CRC-21 protects
// the frame on the wire only, not in a gateway, a buffer or a faulty sender; one bit flipped
// there in the sample time made a sample 2^55 us in the future valid (docs/reliability.md,
// corrupt-state-1pct). CRC-16 detects every error of up to 3 bits in this frame (Hamming
// distance 4 for messages up to 32751 bits) and any other with probability 1 - 2^-16.
// Invalid values: the sender writes a quiet NaN for a value that is not finite or
// outside kVehicleStateFdLimits (and reports it); the receiver drops such a sample.
#pragma once

#include <cstdint>

#include "firmware/interfaces/vehicle_io.hpp"
#include "firmware/protocol/can_frame.hpp"
#include "firmware/protocol/dronecan_id.hpp"

namespace fc::protocol {

inline constexpr std::uint8_t kVehicleStateFdLength = 64;
inline constexpr std::uint8_t kVehicleStateFdPayloadBytes = 55;
inline constexpr std::uint64_t kVehicleStateFdMaxSampleTimeUs = (std::uint64_t{1} << 56) - 1U;
inline constexpr std::uint8_t kVehicleStateFdCrcFirstByte = 55;  ///< uint16 LE in bytes 55..56
/// CRC-64-WE of the normalised definition of firmware/protocol/dsdl/ppcfc/20401.VehicleStateFD
/// (tested against the file); it seeds the frame CRC, so a receiver built for another
/// definition of the type rejects the frame as bad_crc instead of misreading it.
inline constexpr std::uint64_t kVehicleStateFdSignature = 0xE846763F80A80AB5ULL;
/// How far a sample time may run ahead of the last accepted one beyond the receive time
/// elapsed between them, while the last accepted sample is inside the transfer-ID window
/// (else sample_time_ahead). What the SIL really does: a sample's sample time is 1 ms
/// (one plant tick) after the previous one, or the same (a resend, after 20 ms); the
/// receive time elapsed can be near zero for such a step: in lockstep the next sample
/// follows our command after one round trip (tens of us), and in real time frames queued
/// behind a stalled plant, bridge or host arrive in a burst (each 1 ms of sample time
/// apart, microseconds of receive time). So a legitimate sample is ahead of "elapsed" by
/// at most 1 ms per transfer since the last accepted one: 1 ms, plus 1 ms for each transfer
/// lost in the burst. 5 ms takes a burst with 4 consecutive losses (at 1 % loss, 1e-8 per
/// frame); a stamp rejected wrongly costs at most the 16 ms window (then any time is taken
/// again), far under the 50 ms sensor-loss failsafe. A corrupted or spoofed stamp accepted
/// despite it is at most 16 ms + 5 ms ahead, instead of up to 2^56 us.
inline constexpr std::uint64_t kVehicleStateFdSampleTimeAheadMarginUs = 5000;

/// Plausibility limits of a sample (the encoder sends NaN outside them, the receiver
/// rejects outside them): a 2000 deg/s gyro range, a 1 km flight area, 100 m/s; roll and
/// pitch within the Euler singularity, yaw wrapped.
struct VehicleStateFdLimits {
  static constexpr double kPositionM = 1000.0;
  static constexpr double kVelocityMS = 100.0;
  static constexpr double kRollPitchRad = 1.5707963267948966;  // pi/2
  static constexpr double kYawRad = 3.14159265358979323846;    // pi (after wrapping)
  static constexpr double kBodyRateRadS = 35.0;
};

struct VehicleStateFdEncodeReport {
  /// Bit i (0..11: position xyz, velocity xyz, roll, pitch, yaw, rates xyz) set when that
  /// value was sent as NaN (not finite or out of limits).
  std::uint16_t invalid_field_mask = 0;
  bool invalid_node_id = false;       ///< source not 1..127: nothing written
  bool sample_time_clamped = false;   ///< sample_time_us above 2^56 - 1: sent as 2^56 - 1
};

/// Sender side: one frame (CRC included). Angles are wrapped to [-pi, pi] first; each value is rounded
/// to float32 exactly as static_cast<float> does (so a float receiver sees what
/// fc::cast_state<float> gives in process). Returns false (out untouched) only for an
/// invalid node ID. transfer_id is taken mod 32.
bool encode_vehicle_state_fd(const VehicleState<double>& state, std::uint64_t sample_time_us,
                             std::uint8_t transfer_id, std::uint8_t source_node_id, CanAnyFrame& out,
                             VehicleStateFdEncodeReport* report = nullptr);

/// Rewrites the frame CRC (bytes 55..56) of a 64-byte VehicleStateFD frame from its other
/// bytes: for test tools (can_inject, tests) that edit a frame on purpose and want it
/// judged on what they edited, not rejected as bad_crc. Does nothing to a shorter frame.
void reseal_vehicle_state_fd(CanAnyFrame& frame);

struct VehicleStateFdReceiverCounters {
  std::uint32_t accepted = 0;          ///< valid transfers (accept() returned true)
  std::uint32_t repeated_samples = 0;  ///< of those: same sample time as the previous one (a retransmission)
  // Frames rejected, each under exactly one reason, in the order checked (except that
  // invalid_value is checked before the sample-time rules; vehicle_state_fd_receiver.cpp):
  std::uint32_t not_extended = 0;           ///< 11-bit frame
  std::uint32_t unknown_id = 0;             ///< not a message frame of data type 20401
  std::uint32_t wrong_source_node = 0;      ///< from another node
  std::uint32_t not_fd = 0;                 ///< a classic frame with this ID
  std::uint32_t wrong_length = 0;           ///< FD length other than 64
  std::uint32_t not_single_frame = 0;       ///< tail byte not start=1, end=1, toggle=0
  std::uint32_t bad_crc = 0;                ///< frame CRC (bytes 55..56) does not match the frame
  std::uint32_t duplicate_transfer_id = 0;  ///< same transfer ID as the last accepted one
  std::uint32_t stale_transfer_id = 0;      ///< 1..15 behind the last accepted one (mod 32)
  std::uint32_t sample_time_backwards = 0;  ///< sample time older than the last accepted one (in the window)
  std::uint32_t invalid_value = 0;          ///< a NaN, infinity or value outside the limits
  /// sample time ahead of the last accepted one by more than the receive time elapsed +
  /// kVehicleStateFdSampleTimeAheadMarginUs (in the window)
  std::uint32_t sample_time_ahead = 0;

  constexpr std::uint32_t rejected() const {
    return not_extended + unknown_id + wrong_source_node + not_fd + wrong_length + not_single_frame + bad_crc +
           duplicate_transfer_id + stale_transfer_id + sample_time_backwards + invalid_value + sample_time_ahead;
  }
};

struct VehicleStateFdReceiverConfig {
  std::uint8_t source_node_id = kPlantNodeId;
  /// Transfer ID order is trusted for 16 ticks after the last accepted sample (receive
  /// time); later, any transfer ID is accepted (transfer_id.hpp).
  std::uint32_t transfer_id_timeout_us = 16000;
};

/// Receiver side, fixed size, no heap; one call per received frame of any ID and format.
/// The last good sample is never touched by a rejection.
template <typename Scalar>
class BasicVehicleStateFdReceiver {
 public:
  BasicVehicleStateFdReceiver() = default;
  explicit BasicVehicleStateFdReceiver(const VehicleStateFdReceiverConfig& config) : config_(config) {}

  /// Returns true when `frame` is a valid state transfer (a repeated sample included).
  bool accept(const CanAnyFrame& frame, std::uint64_t receive_time_us);

  const VehicleState<Scalar>& latest_state() const { return state_; }
  bool has_state() const { return has_state_; }
  std::uint64_t latest_timestamp_us() const { return latest_receive_time_us_; }  ///< receive time
  std::uint64_t latest_sample_time_us() const { return latest_sample_time_us_; }  ///< sender's time
  std::uint8_t latest_transfer_id() const { return latest_transfer_id_; }
  /// The last accepted transfer carried the same sample time as the one before it.
  bool latest_is_repeat() const { return latest_is_repeat_; }

  /// The frame of the last accept() call, when it was rejected only for an invalid value
  /// (a sensor fault, not a transport fault) and its sample time is neither behind the last
  /// accepted one nor too far ahead of it (the sample-time rules): its sample time and transfer ID, so that a consumer that runs on the
  /// sender's clock (the lockstep SIL) still ticks, on the last good sample.
  struct InvalidSample {
    bool present = false;
    std::uint64_t sample_time_us = 0;
    std::uint8_t transfer_id = 0;
  };
  const InvalidSample& latest_invalid_sample() const { return invalid_sample_; }
  const VehicleStateFdReceiverCounters& counters() const { return counters_; }

 private:
  VehicleStateFdReceiverConfig config_{};
  VehicleState<Scalar> state_{};
  bool has_state_ = false;
  bool latest_is_repeat_ = false;
  InvalidSample invalid_sample_{};
  std::uint8_t latest_transfer_id_ = 0;
  std::uint64_t latest_receive_time_us_ = 0;
  std::uint64_t latest_sample_time_us_ = 0;
  VehicleStateFdReceiverCounters counters_{};
};

using VehicleStateFdReceiver = BasicVehicleStateFdReceiver<float>;
using VehicleStateFdReceiverDouble = BasicVehicleStateFdReceiver<double>;

extern template class BasicVehicleStateFdReceiver<float>;
extern template class BasicVehicleStateFdReceiver<double>;

}  // namespace fc::protocol
