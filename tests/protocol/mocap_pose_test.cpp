// ppcfc.MocapPose (20403): the DSDL definition fills the stated payload, the frame the
// encoder writes read back byte by byte, the round trip (float32 of each value, what the
// in-process run's cast gives) and one test per rejection reason of the receiver.
#include "firmware/protocol/mocap_pose.hpp"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <string>

#include "dsdl_signature.hpp"
#include "firmware/protocol/raw_imu.hpp"
#include "firmware/protocol/tail_byte.hpp"

namespace fc::protocol {
namespace {

constexpr std::uint64_t kFrame_us = 10000;

PoseFix<double> sample_fix() {
  PoseFix<double> f;
  f.position_m = {1.234567891, -0.5, -2.75};
  const double h = 0.3;  // a rotation of 0.6 rad about (1, 2, 2)/3
  f.attitude_wxyz = {std::cos(h), std::sin(h) / 3.0, 2.0 * std::sin(h) / 3.0, 2.0 * std::sin(h) / 3.0};
  f.valid = true;
  return f;
}

CanAnyFrame pose_frame(const PoseFix<double>& fix, std::uint64_t t_us, std::uint8_t tid,
                       std::uint8_t node = kPlantNodeId) {
  CanAnyFrame f;
  EXPECT_TRUE(encode_mocap_pose(fix, t_us, tid, node, f));
  return f;
}
float wire_f32(const CanAnyFrame& f, std::size_t byte) {
  return std::bit_cast<float>(static_cast<std::uint32_t>(f.data[byte]) |
                              (static_cast<std::uint32_t>(f.data[byte + 1]) << 8U) |
                              (static_cast<std::uint32_t>(f.data[byte + 2]) << 16U) |
                              (static_cast<std::uint32_t>(f.data[byte + 3]) << 24U));
}

TEST(MocapPoseDsdl, DefinitionFillsTheStatedPayload) {
  const std::string file_name = std::to_string(kMocapPoseDataTypeId) + ".MocapPose.uavcan";
  const std::string source = protocol_test::read_file(std::string(FC_PROTOCOL_DSDL_DIR) + "/ppcfc/" + file_name);
  ASSERT_FALSE(source.empty()) << "missing firmware/protocol/dsdl/ppcfc/" << file_name;
  const auto fields = protocol_test::parse_dsdl_fields(source);
  ASSERT_EQ(fields.size(), 3U);
  EXPECT_EQ(fields[0].type, "uint56");
  EXPECT_EQ(fields[1].type, "float32[3]");
  EXPECT_EQ(fields[2].type, "float32[4]");
  EXPECT_EQ(protocol_test::static_bit_length(fields), kMocapPosePayloadBytes * 8U);
  // Payload + tail byte fit 48 bytes, not 32: DLC 14.
  EXPECT_LE(kMocapPosePayloadBytes + 1U, kMocapPoseFrameLength);
  EXPECT_GT(kMocapPosePayloadBytes + 1U, 32U);
  EXPECT_TRUE(is_valid_fd_length(kMocapPoseFrameLength));
}

TEST(MocapPoseEncoder, FrameAndLayout) {
  const PoseFix<double> fix = sample_fix();
  const CanAnyFrame f = pose_frame(fix, 0x00ABCDEF012345ULL, 7);
  EXPECT_EQ(f.id, (16U << 24) | (20403U << 8) | 20U);
  EXPECT_TRUE(f.extended && f.fd && f.bit_rate_switch);
  EXPECT_EQ(f.length, 48);
  std::uint64_t t = 0;
  for (std::size_t b = 0; b < 7; ++b) t |= static_cast<std::uint64_t>(f.data[b]) << (8U * b);
  EXPECT_EQ(t, 0x00ABCDEF012345ULL);
  for (std::size_t i = 0; i < 3; ++i) EXPECT_EQ(wire_f32(f, 7 + 4 * i), static_cast<float>(fix.position_m[i]));
  for (std::size_t i = 0; i < 4; ++i) EXPECT_EQ(wire_f32(f, 19 + 4 * i), static_cast<float>(fix.attitude_wxyz[i]));
  for (std::size_t b = 35; b < 47; ++b) EXPECT_EQ(f.data[b], 0) << b;
  const TailByte tail = decode_tail_byte(f.data[47]);
  EXPECT_TRUE(tail.start_of_transfer && tail.end_of_transfer && !tail.toggle);
  EXPECT_EQ(tail.transfer_id, 7);
}

TEST(MocapPoseEncoder, InvalidValuesAreNanAndReported) {
  PoseFix<double> fix = sample_fix();
  fix.position_m[2] = 2000.0;
  fix.attitude_wxyz[1] = std::numeric_limits<double>::quiet_NaN();
  MocapPoseEncodeReport r;
  CanAnyFrame f;
  ASSERT_TRUE(encode_mocap_pose(fix, 1, 0, kPlantNodeId, f, &r));
  EXPECT_EQ(r.invalid_field_mask, (1U << 2) | (1U << 4));
  EXPECT_TRUE(std::isnan(wire_f32(f, 15)));
  EXPECT_TRUE(std::isnan(wire_f32(f, 23)));
  EXPECT_FALSE(encode_mocap_pose(fix, 1, 0, 128, f, &r));
  EXPECT_TRUE(r.invalid_node_id);
}

TEST(MocapPoseRoundTrip, ReceiverSeesTheFloat32Cast) {
  std::mt19937 rng(5);
  std::normal_distribution<double> n(0.0, 1.0);
  MocapPoseReceiver rx;
  for (std::uint64_t k = 0; k < 5000; ++k) {
    PoseFix<double> fix;
    double q[4] = {n(rng), n(rng), n(rng), n(rng)};
    const double norm = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
    for (std::size_t i = 0; i < 4; ++i) fix.attitude_wxyz[i] = q[i] / norm;
    for (std::size_t i = 0; i < 3; ++i) fix.position_m[i] = 100.0 * n(rng);
    ASSERT_TRUE(rx.accept(pose_frame(fix, kFrame_us * k, static_cast<std::uint8_t>(k % 32)), kFrame_us * k));
    for (std::size_t i = 0; i < 3; ++i) EXPECT_EQ(rx.latest_fix().position_m[i], static_cast<float>(fix.position_m[i]));
    for (std::size_t i = 0; i < 4; ++i) {
      EXPECT_EQ(rx.latest_fix().attitude_wxyz[i], static_cast<float>(fix.attitude_wxyz[i]));
    }
    EXPECT_TRUE(rx.latest_fix().valid);
    EXPECT_EQ(rx.latest_capture_time_us(), kFrame_us * k);
  }
}

class PoseReceiver : public ::testing::Test {
 protected:
  void SetUp() override { ASSERT_TRUE(rx_.accept(pose_frame(sample_fix(), kGood_us, 10), t_us_)); }
  static CanAnyFrame next() { return pose_frame(sample_fix(), kGood_us + kFrame_us, 11); }
  void expect_one(std::uint32_t MocapPoseReceiverCounters::*counter) const {
    EXPECT_EQ(rx_.counters().*counter, 1U);
    EXPECT_EQ(rx_.counters().rejected(), 1U);
    EXPECT_EQ(rx_.counters().accepted, 1U);
    EXPECT_EQ(rx_.latest_capture_time_us(), kGood_us);
    EXPECT_EQ(rx_.latest_transfer_id(), 10);
  }
  static constexpr std::uint64_t kGood_us = 3'000'000;
  MocapPoseReceiver rx_;
  std::uint64_t t_us_ = 1'000'000;
};

TEST_F(PoseReceiver, AcceptsTheNext) { EXPECT_TRUE(rx_.accept(next(), t_us_ + kFrame_us)); }
TEST_F(PoseReceiver, NotExtended) {
  CanAnyFrame f = next();
  f.extended = false;
  EXPECT_FALSE(rx_.accept(f, t_us_ + kFrame_us));
  expect_one(&MocapPoseReceiverCounters::not_extended);
}
TEST_F(PoseReceiver, UnknownIdRawImu) {
  CanAnyFrame f;
  ImuSample<double> s;
  s.valid = true;
  ASSERT_TRUE(encode_raw_imu(s, 1, 0.001, RawImuCovariance{}, 11, kPlantNodeId, f));
  EXPECT_FALSE(rx_.accept(f, t_us_ + kFrame_us));
  expect_one(&MocapPoseReceiverCounters::unknown_id);
}
TEST_F(PoseReceiver, WrongSourceNode) {
  EXPECT_FALSE(rx_.accept(pose_frame(sample_fix(), kGood_us + kFrame_us, 11, 10), t_us_ + kFrame_us));
  expect_one(&MocapPoseReceiverCounters::wrong_source_node);
}
TEST_F(PoseReceiver, NotFd) {
  CanAnyFrame f = next();
  f.fd = false;
  EXPECT_FALSE(rx_.accept(f, t_us_ + kFrame_us));
  expect_one(&MocapPoseReceiverCounters::not_fd);
}
TEST_F(PoseReceiver, WrongLength) {
  CanAnyFrame f = next();
  f.length = 64;
  EXPECT_FALSE(rx_.accept(f, t_us_ + kFrame_us));
  expect_one(&MocapPoseReceiverCounters::wrong_length);
}
TEST_F(PoseReceiver, NotSingleFrame) {
  CanAnyFrame f = next();
  f.data[47] = encode_tail_byte(TailByte{true, true, true, 11});
  EXPECT_FALSE(rx_.accept(f, t_us_ + kFrame_us));
  expect_one(&MocapPoseReceiverCounters::not_single_frame);
}
TEST_F(PoseReceiver, DuplicateAndStaleTransferId) {
  EXPECT_FALSE(rx_.accept(pose_frame(sample_fix(), kGood_us + kFrame_us, 10), t_us_ + kFrame_us));
  expect_one(&MocapPoseReceiverCounters::duplicate_transfer_id);
  EXPECT_FALSE(rx_.accept(pose_frame(sample_fix(), kGood_us + kFrame_us, 31), t_us_ + kFrame_us));
  EXPECT_EQ(rx_.counters().stale_transfer_id, 1U);
}
TEST_F(PoseReceiver, NanPositionIsInvalid) {
  PoseFix<double> fix = sample_fix();
  fix.position_m[0] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(rx_.accept(pose_frame(fix, kGood_us + kFrame_us, 11), t_us_ + kFrame_us));
  expect_one(&MocapPoseReceiverCounters::invalid_value);
}
TEST_F(PoseReceiver, PositionBeyondTheLimitOnTheWireIsInvalid) {
  CanAnyFrame f = next();
  const std::uint32_t bits = std::bit_cast<std::uint32_t>(1000.001F);
  for (std::size_t b = 0; b < 4; ++b) f.data[7 + b] = static_cast<std::uint8_t>(bits >> (8U * b));
  EXPECT_FALSE(rx_.accept(f, t_us_ + kFrame_us));
  expect_one(&MocapPoseReceiverCounters::invalid_value);
}
TEST_F(PoseReceiver, NotAUnitQuaternionIsInvalid) {
  PoseFix<double> fix = sample_fix();
  for (double& c : fix.attitude_wxyz) c *= 1.001;  // |q|^2 = 1.002
  EXPECT_FALSE(rx_.accept(pose_frame(fix, kGood_us + kFrame_us, 11), t_us_ + kFrame_us));
  expect_one(&MocapPoseReceiverCounters::invalid_value);
  for (double& c : fix.attitude_wxyz) c /= 1.001 * 1.0002;  // |q|^2 = 0.9996: accepted
  EXPECT_TRUE(rx_.accept(pose_frame(fix, kGood_us + kFrame_us, 12), t_us_ + kFrame_us));
}
TEST_F(PoseReceiver, CaptureTimeBackwards) {
  EXPECT_FALSE(rx_.accept(pose_frame(sample_fix(), kGood_us - 1, 11), t_us_ + kFrame_us));
  expect_one(&MocapPoseReceiverCounters::sample_time_backwards);
  // After the window (16 frames) any capture time is taken.
  EXPECT_TRUE(rx_.accept(pose_frame(sample_fix(), 5, 12), t_us_ + 160'000));
}
TEST_F(PoseReceiver, RepeatIsAcceptedAndFlagged) {
  EXPECT_TRUE(rx_.accept(pose_frame(sample_fix(), kGood_us, 11), t_us_ + kFrame_us));
  EXPECT_TRUE(rx_.latest_is_repeat());
  EXPECT_EQ(rx_.counters().repeated_samples, 1U);
}

TEST(PoseReceiverDamage, EveryFrameIsCountedExactlyOnce) {
  std::mt19937 rng(13);
  MocapPoseReceiver rx;
  std::uint32_t frames = 0;
  for (std::uint64_t k = 0; k < 20000; ++k) {
    CanAnyFrame f = pose_frame(sample_fix(), kFrame_us * k, static_cast<std::uint8_t>(k % 32));
    switch (rng() % 4) {
      case 0: f.data[rng() % 48] ^= static_cast<std::uint8_t>(1U << (rng() % 8)); break;
      case 1: f.length = static_cast<std::uint8_t>(rng() % 65); break;
      case 2: f.id ^= 1U << (rng() % 29); break;
      default: break;
    }
    rx.accept(f, kFrame_us * k);
    ++frames;
  }
  EXPECT_EQ(rx.counters().accepted + rx.counters().rejected(), frames);
  EXPECT_GT(rx.counters().accepted, 0U);
}

}  // namespace
}  // namespace fc::protocol
