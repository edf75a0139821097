// fc_node's estimator state source (firmware/app/linux/estimator_state_source.hpp) without
// a bus: RawIMU and MocapPose frames from the encoders, checked against the filter fed the
// same samples directly (the in-process path), plus its own bad-input reactions.
#include "firmware/app/linux/estimator_state_source.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>

#include "firmware/protocol/mocap_pose.hpp"
#include "firmware/protocol/raw_imu.hpp"

namespace fc::app::linux_node {
namespace {

using fc::protocol::CanAnyFrame;
using fc::protocol::kPlantNodeId;

// A vehicle at rest, level, at (1, 2, -3) m: the IMU reads -g on z plus a little of
// everything, the pose is exact.
ImuSample<double> imu_at(std::uint64_t k) {
  ImuSample<double> s;
  const double w = 1e-3 * static_cast<double>(k % 7);
  s.gyro_rad_s = {0.01 + w, -0.02, 0.005};
  s.specific_force_m_s2 = {0.03, -0.01 + w, -9.81};
  s.valid = true;
  return s;
}
PoseFix<double> pose_at(std::uint64_t) {
  PoseFix<double> f;
  f.position_m = {1.0, 2.0, -3.0};
  f.attitude_wxyz = {1.0, 0.0, 0.0, 0.0};
  f.valid = true;
  return f;
}
CanAnyFrame imu_frame(const ImuSample<double>& s, std::uint64_t t_us, std::uint8_t tid) {
  CanAnyFrame f;
  EXPECT_TRUE(fc::protocol::encode_raw_imu(s, t_us, 0.001, fc::protocol::RawImuCovariance{}, tid, kPlantNodeId, f));
  return f;
}
CanAnyFrame pose_frame(const PoseFix<double>& p, std::uint64_t capture_us, std::uint8_t tid) {
  CanAnyFrame f;
  EXPECT_TRUE(fc::protocol::encode_mocap_pose(p, capture_us, tid, kPlantNodeId, f));
  return f;
}

template <typename T>
bool bit_equal(const VehicleState<T>& a, const VehicleState<T>& b) {
  return std::memcmp(&a, &b, sizeof a) == 0;
}

// The same filter the source configures, fed what the receivers decode.
InertialNavigationFilter<float> reference_filter() {
  InertialNavigationFilter<float> f;
  InertialNavigationFilter<float>::Params p{};
  p.dt_s = 0.001F;
  p.pose_latency_ticks = 5;
  EXPECT_EQ(f.configure(p), InertialNavigationFilter<float>::ConfigureResult::kOk);
  return f;
}

TEST(EstimatorStateSource, TicksOnTheImuWithThePoseSentBeforeIt) {
  EstimatorStateSource<float> src(16000, 5.0);
  ASSERT_TRUE(src.configured());
  InertialNavigationFilter<float> ref = reference_filter();
  fc::protocol::RawImuReceiver imu_rx;
  fc::protocol::MocapPoseReceiver pose_rx;
  for (std::uint64_t k = 0; k < 200; ++k) {
    const std::uint64_t t = 1000 * k;
    PoseFix<float> fix{};
    if (k % 10 == 0) {
      const CanAnyFrame p = pose_frame(pose_at(k), k == 0 ? t : t - 5000, static_cast<std::uint8_t>(k / 10));
      EXPECT_FALSE(src.accept(p, t));  // a pose is not a tick
      ASSERT_TRUE(pose_rx.accept(p, t));
      fix = pose_rx.latest_fix();
    }
    const CanAnyFrame i = imu_frame(imu_at(k), t, static_cast<std::uint8_t>(k % 32));
    EXPECT_TRUE(src.accept(i, t));
    ASSERT_TRUE(imu_rx.accept(i, t));
    const VehicleState<float> want = ref.update(imu_rx.latest_sample(), fix);
    ASSERT_TRUE(bit_equal(src.latest_state(), want)) << k;
    EXPECT_EQ(src.latest_sample_time_us(), t);
  }
  EXPECT_TRUE(src.has_state());
  EXPECT_EQ(src.counters().filter_updates, 200U);
  EXPECT_EQ(src.counters().fixes_fused, 20U);
  EXPECT_EQ(src.rejected(), 0U);
}

TEST(EstimatorStateSource, NoStateBeforeTheFirstFix) {
  EstimatorStateSource<float> src(16000, 5.0);
  EXPECT_TRUE(src.accept(imu_frame(imu_at(0), 0, 0), 0));
  EXPECT_FALSE(src.has_state());
  EXPECT_TRUE(std::isnan(src.latest_state().position_m[0]));
}

TEST(EstimatorStateSource, AResentSampleIsNotFusedTwiceHoweverLate) {
  EstimatorStateSource<float> src(16000, 5.0);
  src.accept(pose_frame(pose_at(0), 0, 0), 0);
  ASSERT_TRUE(src.accept(imu_frame(imu_at(0), 0, 0), 0));
  const VehicleState<float> once = src.latest_state();
  // The plant's retransmission 20 ms later (outside the receiver's 16 ms repeat window).
  EXPECT_TRUE(src.accept(imu_frame(imu_at(0), 0, 1), 20000));
  EXPECT_TRUE(bit_equal(src.latest_state(), once));
  EXPECT_EQ(src.counters().filter_updates, 1U);
  EXPECT_EQ(src.counters().imu_repeats_ignored, 1U);
}

TEST(EstimatorStateSource, PoseFromTheFutureOrTooOldIsDropped) {
  EstimatorStateSource<float> src(16000, 5.0);
  src.accept(pose_frame(pose_at(0), 0, 0), 0);
  ASSERT_TRUE(src.accept(imu_frame(imu_at(0), 0, 0), 0));
  src.accept(pose_frame(pose_at(1), 5000, 1), 1000);  // describes t = 5 ms, fused at 1 ms
  src.accept(imu_frame(imu_at(1), 1000, 1), 1000);
  EXPECT_EQ(src.counters().pose_from_future, 1U);
  src.accept(pose_frame(pose_at(2), 5000, 2), 40000);  // 35 ms old at 40 ms: beyond 32 ms
  src.accept(imu_frame(imu_at(2), 40000, 2), 40000);
  EXPECT_EQ(src.counters().pose_too_old, 1U);
  EXPECT_EQ(src.counters().fixes_fused, 1U);
  // Two fixes before one IMU sample: the first is superseded.
  src.accept(pose_frame(pose_at(3), 36000, 3), 41000);
  src.accept(pose_frame(pose_at(4), 37000, 4), 41000);
  src.accept(imu_frame(imu_at(3), 41000, 3), 41000);
  EXPECT_EQ(src.counters().pose_superseded, 1U);
  EXPECT_EQ(src.counters().fixes_fused, 2U);
}

TEST(EstimatorStateSource, InvalidImuRunsTheFilterMarkedInvalidAndIsReported) {
  EstimatorStateSource<float> src(16000, 5.0);
  src.accept(pose_frame(pose_at(0), 0, 0), 0);
  ASSERT_TRUE(src.accept(imu_frame(imu_at(0), 0, 0), 0));
  ImuSample<double> bad = imu_at(1);
  bad.gyro_rad_s[2] = std::nan("");
  EXPECT_FALSE(src.accept(imu_frame(bad, 1000, 1), 1000));
  std::uint64_t t = 0;
  std::uint8_t tid = 0;
  ASSERT_TRUE(src.latest_invalid_sample(t, tid));
  EXPECT_EQ(t, 1000U);
  EXPECT_EQ(tid, 1);
  EXPECT_EQ(src.counters().invalid_imu_updates, 1U);
  EXPECT_EQ(src.filter().counters().imu_invalid, 1U);
  for (std::size_t i = 0; i < 3; ++i) EXPECT_TRUE(std::isfinite(src.latest_state().position_m[i]));
  EXPECT_EQ(src.latest_sample_time_us(), 0U);  // the newest VALID sample's time: it ages
}

TEST(EstimatorStateSource, FlightStartRestartsFromTheLastTicksSamples) {
  EstimatorStateSource<float> src(16000, 5.0);
  // 300 ticks on the stand, a pose every tick (the plant repeats flight tick 0's samples).
  for (std::uint64_t k = 0; k < 300; ++k) {
    src.accept(pose_frame(pose_at(0), 1000 * k, static_cast<std::uint8_t>(k % 32)), 1000 * k);
    src.accept(imu_frame(imu_at(0), 1000 * k, static_cast<std::uint8_t>(k % 32)), 1000 * k);
  }
  src.on_flight_start();
  InertialNavigationFilter<float> ref = reference_filter();
  fc::protocol::RawImuReceiver imu_rx;
  fc::protocol::MocapPoseReceiver pose_rx;
  ASSERT_TRUE(imu_rx.accept(imu_frame(imu_at(0), 0, 0), 0));
  ASSERT_TRUE(pose_rx.accept(pose_frame(pose_at(0), 0, 0), 0));
  EXPECT_TRUE(bit_equal(src.latest_state(), ref.update(imu_rx.latest_sample(), pose_rx.latest_fix())));
  EXPECT_EQ(src.counters().flight_restarts, 1U);
}

}  // namespace
}  // namespace fc::app::linux_node
