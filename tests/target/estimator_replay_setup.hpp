// The estimator-in-the-loop replay (tools/target, docs/target.md "The estimator on the
// Cortex-M4F"): what the host recorder (estimator_replay_record.cpp) and the emulated
// image (emulated_estimator_replay.cpp) share. The host flies the helix on the estimate in
// process (the SIL's sensor path: the plant's IMU and motion-capture models, RawIMU and
// MocapPose encoded and received, docs/estimation.md) and records, per 1 kHz tick, the two
// CAN frames the controller received and the rotor command it produced. The target runs
// the same receivers, estimator and controller on those frames; the plant is never linked
// into the image (it shares no control code), the recording is its only input.
#pragma once

#include <cstddef>
#include <cstdint>

#include "firmware/app/flight_controller_config.hpp"
#include "firmware/estimation/inertial_navigation_filter.hpp"
#include "firmware/protocol/can_frame.hpp"

namespace fc::target {

inline constexpr std::uint32_t kEstimatorReplayMagic = 0x45535452U;  // "ESTR"
inline constexpr std::uint32_t kEstimatorReplayVersion = 2;
inline constexpr std::uint32_t kEstimatorReplayTicks = 30000;  // 30 s at 1 kHz
inline constexpr std::uint32_t kPositionDivider = 5;

struct EstimatorReplayHeader {
  std::uint32_t magic = kEstimatorReplayMagic;
  std::uint32_t version = kEstimatorReplayVersion;
  std::uint32_t ticks = 0;
  std::uint32_t pose_latency_ticks = 0;
};

/// One tick as the controller saw it. Plain data of the same layout on x86-64 and ARM
/// (4-byte alignment throughout; checked below).
struct EstimatorReplayRecord {
  protocol::CanAnyFrame imu_frame{};   ///< RawIMU, CAN FD, every tick
  protocol::CanAnyFrame pose_frame{};  ///< MocapPose, on frame ticks only (pose_present)
  std::uint32_t pose_present = 0;
  float host_command_rad_s[4] = {};    ///< the host build's rotor command this tick
  /// The host estimator's output this tick (NaN before its first fix).
  float host_estimate_position_m[3] = {};
  float host_estimate_euler_rad[3] = {};
};
static_assert(sizeof(protocol::CanAnyFrame) == 76, "record layout must match between host and target");
static_assert(sizeof(EstimatorReplayRecord) == 76 * 2 + 4 + 16 + 24, "record layout must match between host and target");

/// The flight configuration of ppc-ndic-hdo on the feasible envelope, as helix_experiment
/// --config flight --controllers ppc-ndic-hdo --envelopes feasible builds it.
inline FlightControllerConfig<float> estimator_replay_controller_config() {
  FlightControllerConfig<float> c = FlightControllerConfig<float>::flight();
  c.position_law = PositionLawKind::kPpcNdicHdo;
  c.set_decay_rates(FlightControllerConfig<float>::kFeasibleDecayRates);
  return c;
}

/// The estimator as closed_loop_flight.cpp configures it: defaults, 1 ms, the pose's latency.
inline InertialNavigationFilter<float>::Params estimator_replay_params(std::uint32_t pose_latency_ticks) {
  InertialNavigationFilter<float>::Params p{};
  p.dt_s = 0.001f;
  p.pose_latency_ticks = pose_latency_ticks;
  return p;
}

inline std::uint64_t receive_time_us(std::uint64_t tick) { return 1000U * tick; }

}  // namespace fc::target
