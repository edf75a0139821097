// The sensor receivers of --state-source estimator (firmware/protocol/raw_imu.hpp,
// mocap_pose.hpp), float and double side by side, on one stream of arbitrary frames of
// either format (each frame goes to all four receivers).
//
// Invariants, after every frame, for each receiver:
//   - every frame adds exactly one to accepted + rejected() (one verdict per frame);
//   - a rejection leaves the stored sample, its times, transfer ID and has_*() untouched;
//   - an acceptance came from a 29-bit CAN FD frame of the message's one length, and
//     stores values that are finite and inside the message's limits (RawIMU: rates and
//     accelerations; MocapPose: position, | |q|^2 - 1 | within the tolerance);
//   - repeated_samples (and, RawIMU, from_float16) never exceed accepted;
//   - RawIMU's latest_invalid_sample() is present only after an invalid_value rejection;
//   - the float and the double receiver take the same decisions (same counters);
//   - MocapPose round trip: re-encoding an accepted fix with its capture time and transfer
//     ID gives a frame a fresh receiver decodes to the same values, bit for bit.
#include <array>
#include <cmath>
#include <cstring>

#include "firmware/protocol/mocap_pose.hpp"
#include "firmware/protocol/raw_imu.hpp"
#include "tests/fuzz/frame_stream.hpp"

namespace {
using namespace fc::protocol;

// Counters: all uint32, no padding. Samples are compared field by field (their bool leaves
// padding that memcmp would read).
template <typename C>
bool same(const C& a, const C& b) {
  return std::memcmp(&a, &b, sizeof a) == 0;
}
template <typename T, std::size_t N>
bool same_values(const std::array<T, N>& a, const std::array<T, N>& b) {
  return std::memcmp(a.data(), b.data(), sizeof(T) * N) == 0;
}
template <typename T>
bool same_sample(const fc::ImuSample<T>& a, const fc::ImuSample<T>& b) {
  return same_values(a.gyro_rad_s, b.gyro_rad_s) && same_values(a.specific_force_m_s2, b.specific_force_m_s2) &&
         a.valid == b.valid;
}
template <typename T>
bool same_fix(const fc::PoseFix<T>& a, const fc::PoseFix<T>& b) {
  return same_values(a.position_m, b.position_m) && same_values(a.attitude_wxyz, b.attitude_wxyz) && a.valid == b.valid;
}

template <typename T>
bool feed_imu(BasicRawImuReceiver<T>& rx, const CanAnyFrame& frame, std::uint64_t t_us) {
  const fc::ImuSample<T> before = rx.latest_sample();
  const std::uint64_t stamp = rx.latest_timestamp_us(), received = rx.latest_receive_time_us();
  const std::uint8_t tid = rx.latest_transfer_id();
  const bool had = rx.has_sample();
  const RawImuReceiverCounters cb = rx.counters();
  const bool accepted = rx.accept(frame, t_us);
  const RawImuReceiverCounters& c = rx.counters();
  FUZZ_CHECK(c.accepted + c.rejected() == cb.accepted + cb.rejected() + 1U);
  FUZZ_CHECK(c.repeated_samples <= c.accepted && c.from_float16 <= c.accepted);
  FUZZ_CHECK(!rx.latest_invalid_sample().present || c.invalid_value == cb.invalid_value + 1U);
  if (accepted) {
    FUZZ_CHECK(frame.fd && frame.extended && frame.length == kRawImuFrameLength);
    FUZZ_CHECK(rx.has_sample() && rx.latest_receive_time_us() == t_us && rx.latest_sample().valid);
    for (std::size_t i = 0; i < 3; ++i) {
      const T g = rx.latest_sample().gyro_rad_s[i];
      const T a = rx.latest_sample().specific_force_m_s2[i];
      FUZZ_CHECK(std::isfinite(g) && std::fabs(double(g)) <= double(RawImuLimits::kRateRadS));
      FUZZ_CHECK(std::isfinite(a) && std::fabs(double(a)) <= double(RawImuLimits::kAccelMS2));
    }
  } else {
    FUZZ_CHECK(c.accepted == cb.accepted);
    FUZZ_CHECK(same_sample(before, rx.latest_sample()) && stamp == rx.latest_timestamp_us() &&
               received == rx.latest_receive_time_us() && tid == rx.latest_transfer_id() && had == rx.has_sample());
  }
  return accepted;
}

template <typename T>
bool feed_pose(BasicMocapPoseReceiver<T>& rx, const CanAnyFrame& frame, std::uint64_t t_us) {
  const fc::PoseFix<T> before = rx.latest_fix();
  const std::uint64_t stamp = rx.latest_capture_time_us(), received = rx.latest_receive_time_us();
  const std::uint8_t tid = rx.latest_transfer_id();
  const bool had = rx.has_fix();
  const MocapPoseReceiverCounters cb = rx.counters();
  const bool accepted = rx.accept(frame, t_us);
  const MocapPoseReceiverCounters& c = rx.counters();
  FUZZ_CHECK(c.accepted + c.rejected() == cb.accepted + cb.rejected() + 1U);
  FUZZ_CHECK(c.repeated_samples <= c.accepted);
  if (accepted) {
    FUZZ_CHECK(frame.fd && frame.extended && frame.length == kMocapPoseFrameLength);
    const fc::PoseFix<T>& f = rx.latest_fix();
    FUZZ_CHECK(f.valid && rx.has_fix() && rx.latest_receive_time_us() == t_us);
    double n2 = 0.0;
    for (std::size_t i = 0; i < 3; ++i) {
      FUZZ_CHECK(std::isfinite(f.position_m[i]) && std::fabs(double(f.position_m[i])) <= 1000.0);
    }
    for (std::size_t i = 0; i < 4; ++i) {
      FUZZ_CHECK(std::isfinite(f.attitude_wxyz[i]));
      n2 += double(f.attitude_wxyz[i]) * double(f.attitude_wxyz[i]);
    }
    FUZZ_CHECK(std::fabs(n2 - 1.0) <= 1.001e-3);
  } else {
    FUZZ_CHECK(c.accepted == cb.accepted);
    FUZZ_CHECK(same_fix(before, rx.latest_fix()) && stamp == rx.latest_capture_time_us() &&
               received == rx.latest_receive_time_us() && tid == rx.latest_transfer_id() && had == rx.has_fix());
  }
  return accepted;
}

void check_pose_round_trip(const BasicMocapPoseReceiver<double>& rx) {
  CanAnyFrame again;
  MocapPoseEncodeReport report;
  FUZZ_CHECK(encode_mocap_pose(rx.latest_fix(), rx.latest_capture_time_us(), rx.latest_transfer_id(), kPlantNodeId,
                               again, &report));
  FUZZ_CHECK(report.invalid_field_mask == 0 && !report.capture_time_clamped);
  BasicMocapPoseReceiver<double> fresh;
  FUZZ_CHECK(fresh.accept(again, 0));
  FUZZ_CHECK(same_fix(fresh.latest_fix(), rx.latest_fix()) && fresh.latest_capture_time_us() == rx.latest_capture_time_us());
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  fc::fuzz::FuzzInput in(data, size);
  RawImuReceiverConfig imu_config;
  MocapPoseReceiverConfig pose_config;
  if (in.take_bool()) imu_config.transfer_id_timeout_us = in.take<std::uint16_t>();
  if (in.take_bool()) pose_config.transfer_id_timeout_us = in.take<std::uint32_t>();
  BasicRawImuReceiver<float> imu_float(imu_config);
  BasicRawImuReceiver<double> imu_double(imu_config);
  BasicMocapPoseReceiver<float> pose_float(pose_config);
  BasicMocapPoseReceiver<double> pose_double(pose_config);
  fc::fuzz::FrameStream stream(in, fc::fuzz::kFdData);
  fc::fuzz::StreamFrame sf;
  while (stream.next(sf)) {
    FUZZ_CHECK(feed_imu(imu_float, sf.frame, sf.time_us) == feed_imu(imu_double, sf.frame, sf.time_us));
    FUZZ_CHECK(same(imu_float.counters(), imu_double.counters()));
    const bool a = feed_pose(pose_float, sf.frame, sf.time_us);
    const bool b = feed_pose(pose_double, sf.frame, sf.time_us);
    FUZZ_CHECK(a == b && same(pose_float.counters(), pose_double.counters()));
    if (b) check_pose_round_trip(pose_double);
  }
  return 0;
}
