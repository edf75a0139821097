// uavcan.equipment.ahrs.RawIMU (data type 1003, the standard DroneCAN IMU message) in ONE
// CAN FD frame: the IMU of the SIL plant to the flight controller's estimator at 1 kHz
// (docs/can-protocol.md, "RawIMU").
//
// DSDL (DroneCAN dsdl, uavcan/equipment/ahrs/1003.RawIMU.uavcan), bit offsets here:
//     0  uavcan.Timestamp timestamp          uint56 usec (the sender's clock)
//    56  float32 integration_interval        s; <= 0: the integrals are not available
//    88  float16[3] rate_gyro_latest         rad/s, body axes
//   136  float32[3] rate_gyro_integral       rad (the rate integrated over the interval)
//   232  float16[3] accelerometer_latest     m/s^2, body axes (specific force)
//   280  float32[3] accelerometer_integral   m/s (integrated over the interval)
//   376  float16[<=36] covariance            CAN FD: no tail array optimisation, so a
//                                            6-bit length prefix, then the entries
// 376 + 6 + 16 n bits; n = 6 (the diagonal: gyro x y z in (rad/s)^2, accel x y z in
// (m/s^2)^2, the datasheet white noise per sample) gives 478 bits = 60 bytes; with the
// tail byte that is one 64-byte frame (DLC 15). Single-frame transfer: no transfer CRC
// (the CAN FD frame's CRC-21 protects it), tail byte in byte 63.
//
// Why float16 is not what the estimator uses: float16's relative step is 2^-10, so the
// specific force at 1 g (8..16 m/s^2) travels in steps of 7.8 mm/s^2, coarser than the
// ICM-42688-P's own LSB (4.8 mm/s^2 at +-16 g), and rates in 2..4 rad/s in steps of
// 2 mrad/s (the part's LSB: 1.06 mrad/s). Against the part's white noise per 1 kHz sample
// (21.7 mm/s^2 and 1.5 mrad/s) the rounding would add about 1 % of variance: acceptable
// for the estimator, but not the same numbers as in process. The message carries the same
// sample in float32 as well: the integrals over the integration interval. The plant sends
// each sample held over its 1 ms (integral = sample x interval in float32, rounded, within
// 2 ulp, to the value whose float32 quotient by the interval is float32(sample)), and the
// receiver hands the estimator integral / interval: float32(sample), what the in-process
// run's cast gives;
// the float16 fields carry the same sample for any other DroneCAN consumer, and the
// receiver falls back to them when a sender reports no integrals (interval <= 0).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "firmware/interfaces/inertial_sensors.hpp"
#include "firmware/protocol/can_frame.hpp"
#include "firmware/protocol/dronecan_id.hpp"
#include "firmware/protocol/fd_single_frame.hpp"

namespace fc::protocol {

inline constexpr std::uint16_t kRawImuDataTypeId = 1003;
/// CRC-64-WE of the normalised standard definition (the DroneCAN DSDL's published value);
/// a single-frame transfer carries no transfer CRC, so it never enters a frame here.
inline constexpr std::uint64_t kRawImuSignature = 0x8280632C40E574B5ULL;
/// Same as the vehicle state: part of the 1 kHz loop, below the rotor commands.
inline constexpr std::uint8_t kRawImuPriority = 16;
inline constexpr std::uint8_t kRawImuFrameLength = 64;
inline constexpr std::size_t kRawImuFixedPayloadBits = 376;
inline constexpr std::size_t kRawImuCovarianceLengthBits = 6;  ///< ceil(log2(36 + 1))
/// Entries that fit one 64-byte frame: 376 + 6 + 16 n + 8 (tail) <= 512 -> n <= 7. The
/// receiver takes the DSDL's meaningful counts among them: 0 (unknown), 1 (one variance
/// for all six), 6 (the diagonal).
inline constexpr std::size_t kRawImuMaxCovarianceInFrame = 7;
inline constexpr std::size_t kRawImuSentCovarianceCount = 6;

/// Plausibility limits (encoder: NaN beyond them; receiver: rejected beyond them): above
/// the ICM-42688-P's full scales (+-2000 dps = 34.9 rad/s, +-16 g = 156.9 m/s^2), so a
/// saturated reading still arrives (the estimator judges saturation itself).
struct RawImuLimits {
  static constexpr float kRateRadS = 40.0F;
  static constexpr float kAccelMS2 = 200.0F;
  static constexpr float kMaxIntegrationIntervalS = 0.1F;  ///< 100 samples at 1 kHz
};

/// The six diagonal entries the sender publishes (per-sample variances).
struct RawImuCovariance {
  std::array<double, 6> diagonal{};  ///< gyro x y z ((rad/s)^2), accel x y z ((m/s^2)^2)
};

struct RawImuEncodeReport {
  /// Bit i (0..5: gyro x y z, accel x y z) set when that value was sent as NaN.
  std::uint8_t invalid_field_mask = 0;
  bool invalid_node_id = false;      ///< source not 1..127: nothing written
  bool timestamp_clamped = false;    ///< above 2^56 - 1 us: sent as 2^56 - 1
  bool invalid_sample = false;       ///< sample.valid was false: every value sent as NaN
};

/// Sender side: one frame. `integration_interval_s` > 0: the integrals are sample x
/// interval (the sample held over the interval); <= 0: the integrals are sent as 0 and
/// the interval as given (a receiver then uses the float16 values). Returns false (out
/// untouched) only for an invalid node ID.
bool encode_raw_imu(const ImuSample<double>& sample, std::uint64_t timestamp_us, double integration_interval_s,
                    const RawImuCovariance& covariance, std::uint8_t transfer_id, std::uint8_t source_node_id,
                    CanAnyFrame& out, RawImuEncodeReport* report = nullptr);

struct RawImuReceiverCounters {
  std::uint32_t accepted = 0;
  std::uint32_t repeated_samples = 0;       ///< of those: same timestamp as the previous one
  std::uint32_t from_float16 = 0;           ///< of those: no integrals, the float16 values used
  std::uint32_t not_extended = 0;           ///< 11-bit frame
  std::uint32_t unknown_id = 0;             ///< not a message frame of data type 1003
  std::uint32_t wrong_source_node = 0;
  std::uint32_t not_fd = 0;                 ///< a classic frame with this ID
  std::uint32_t wrong_length = 0;           ///< FD length other than 64
  std::uint32_t not_single_frame = 0;       ///< tail byte not start=1, end=1, toggle=0
  std::uint32_t duplicate_transfer_id = 0;
  std::uint32_t stale_transfer_id = 0;
  std::uint32_t bad_covariance = 0;         ///< count not 0, 1 or 6; an entry negative or not finite
  std::uint32_t invalid_value = 0;          ///< a rate or acceleration NaN, infinite or beyond its limit;
                                            ///< an interval NaN or above the limit
  std::uint32_t sample_time_backwards = 0;  ///< timestamp older than the last accepted one (in the window)

  constexpr std::uint32_t rejected() const {
    return not_extended + unknown_id + wrong_source_node + not_fd + wrong_length + not_single_frame +
           duplicate_transfer_id + stale_transfer_id + bad_covariance + invalid_value + sample_time_backwards;
  }
};

struct RawImuReceiverConfig {
  std::uint8_t source_node_id = kPlantNodeId;
  std::uint32_t transfer_id_timeout_us = 16000;  ///< as the vehicle state's (16 periods)
};

/// Receiver side, fixed size, no heap; one call per received frame of any ID and format.
/// The last good sample is never touched by a rejection. Checks, in order: the transport
/// (fd_single_frame.hpp), the covariance, the values, the timestamp order (within the
/// transfer-ID window; after it any timestamp is taken, as VehicleStateFD does).
template <typename Scalar>
class BasicRawImuReceiver {
 public:
  BasicRawImuReceiver() = default;
  explicit BasicRawImuReceiver(const RawImuReceiverConfig& config) : config_(config) {}

  bool accept(const CanAnyFrame& frame, std::uint64_t receive_time_us);

  /// The last accepted sample: the integrals / interval (float32), or the float16 values.
  const ImuSample<Scalar>& latest_sample() const { return sample_; }
  bool has_sample() const { return history_.has_last; }
  std::uint64_t latest_timestamp_us() const { return latest_timestamp_us_; }  ///< the sender's
  std::uint64_t latest_receive_time_us() const { return history_.last_receive_time_us; }
  std::uint8_t latest_transfer_id() const { return history_.last_transfer_id; }
  bool latest_is_repeat() const { return latest_is_repeat_; }

  /// The last frame, when it was rejected only for an invalid value (a sensor fault) and
  /// its timestamp is not behind: its timestamp and transfer ID (the lockstep SIL ticks on it).
  struct InvalidSample {
    bool present = false;
    std::uint64_t timestamp_us = 0;
    std::uint8_t transfer_id = 0;
  };
  const InvalidSample& latest_invalid_sample() const { return invalid_sample_; }
  const RawImuReceiverCounters& counters() const { return counters_; }

 private:
  RawImuReceiverConfig config_{};
  FdSingleFrameHistory history_{};
  ImuSample<Scalar> sample_{};
  std::uint64_t latest_timestamp_us_ = 0;
  bool latest_is_repeat_ = false;
  InvalidSample invalid_sample_{};
  RawImuReceiverCounters counters_{};
};

using RawImuReceiver = BasicRawImuReceiver<float>;
using RawImuReceiverDouble = BasicRawImuReceiver<double>;
extern template class BasicRawImuReceiver<float>;
extern template class BasicRawImuReceiver<double>;

/// The flight controller flying on its estimate hears the IMU from the plant's node.
inline constexpr AcceptanceFilter kFlightControllerImuRxFilter = message_filter(kRawImuDataTypeId, kPlantNodeId);

}  // namespace fc::protocol
