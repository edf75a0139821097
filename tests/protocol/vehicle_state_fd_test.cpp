// ppcfc.VehicleStateFD: the frame the encoder writes (ID, format, byte layout, float32
// rounding, angle wrapping, NaN for invalid values), the round trip into the float and
// the double receiver, and one test per rejection reason of the receiver.
#include "firmware/protocol/vehicle_state_fd.hpp"

#include <gtest/gtest.h>

#include <array>
#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "dsdl_signature.hpp"
#include "firmware/protocol/dronecan_id.hpp"
#include "firmware/protocol/raw_command.hpp"
#include "firmware/protocol/tail_byte.hpp"
#include "firmware/protocol/transfer_crc.hpp"
#include "firmware/protocol/transfer_id.hpp"
#include "firmware/protocol/vehicle_state_common.hpp"
#include "state_fixtures.hpp"

namespace fc::protocol {
namespace {

using protocol_test::other_state;
using protocol_test::sample_state;

constexpr std::uint64_t kTick_us = 1000;
constexpr double kPi = std::numbers::pi;
constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

CanAnyFrame fd_frame(const VehicleState<double>& s, std::uint64_t sample_time_us, std::uint8_t transfer_id,
                     std::uint8_t node = kPlantNodeId) {
  CanAnyFrame f;
  EXPECT_TRUE(encode_vehicle_state_fd(s, sample_time_us, transfer_id, node, f));
  return f;
}

// The wire read back byte by byte, independently of the codec's helpers.
std::uint32_t wire_u32(const CanAnyFrame& f, std::size_t byte) {
  return static_cast<std::uint32_t>(f.data[byte]) | (static_cast<std::uint32_t>(f.data[byte + 1]) << 8U) |
         (static_cast<std::uint32_t>(f.data[byte + 2]) << 16U) | (static_cast<std::uint32_t>(f.data[byte + 3]) << 24U);
}
std::uint32_t wire_value_bits(const CanAnyFrame& f, std::size_t i) { return wire_u32(f, 7 + 4 * i); }
std::uint64_t wire_sample_time(const CanAnyFrame& f) {
  std::uint64_t t = 0;
  for (std::size_t b = 0; b < 7; ++b) t |= static_cast<std::uint64_t>(f.data[b]) << (8U * b);
  return t;
}
/// Edits value i and rewrites the frame CRC, so that the receiver judges the value.
void set_value_bits(CanAnyFrame& f, std::size_t i, std::uint32_t bits) {
  for (std::size_t b = 0; b < 4; ++b) f.data[7 + 4 * i + b] = static_cast<std::uint8_t>(bits >> (8U * b));
  reseal_vehicle_state_fd(f);
}
/// The frame CRC recomputed from the layout of docs/can-protocol.md with the generic
/// helper: signature, bytes 0..54, bytes 57..63.
std::uint16_t expected_frame_crc(const CanAnyFrame& f) {
  std::vector<std::uint8_t> covered(f.data.begin(), f.data.begin() + 55);
  covered.insert(covered.end(), f.data.begin() + 57, f.data.begin() + 64);
  return transfer_crc(kVehicleStateFdSignature, covered.data(), covered.size());
}

std::uint32_t bits_of(float x) { return std::bit_cast<std::uint32_t>(x); }

/// The state with its angles wrapped as the sender does (std::remainder by 2 pi).
VehicleState<double> wrapped(VehicleState<double> s) {
  for (double& a : s.euler_rad) a = std::remainder(a, 2.0 * kPi);
  return s;
}

/// Bit-for-bit equality of two float states (distinguishes -0 from +0).
void expect_bit_identical(const VehicleState<float>& a, const VehicleState<float>& b) {
  const auto va = flatten_state(a);
  const auto vb = flatten_state(b);
  for (std::size_t i = 0; i < va.size(); ++i) EXPECT_EQ(bits_of(va[i]), bits_of(vb[i])) << "value " << i;
}

/// States spread over the whole FD range (not only the classic one), angles unwrapped:
/// the classic generator's states stretched, a second one choosing whole turns.
class WideStateGenerator {
 public:
  WideStateGenerator() { turns_.next(); }  // one state behind the other: not the same numbers
  VehicleState<double> next() {
    VehicleState<double> s = values_.next();
    const VehicleState<double> turns = turns_.next();  // positions in +-15.99
    for (std::size_t k = 0; k < 3; ++k) {
      s.position_m[k] *= 1000.0 / 15.99;
      s.velocity_m_s[k] *= 100.0 / 7.99;
      s.body_rate_rad_s[k] *= 35.0 / 15.8;
    }
    // A whole number of turns more is the same attitude.
    s.euler_rad[0] += 2.0 * kPi * std::round(turns.position_m[0] / 5.0);
    s.euler_rad[1] += 2.0 * kPi * std::round(turns.position_m[1] / 5.0);
    s.euler_rad[2] += 2.0 * kPi * std::round(turns.position_m[2] / 2.0);
    return s;
  }

 private:
  protocol_test::StateGenerator values_;
  protocol_test::StateGenerator turns_;
};

/// |value i| <= kLimit[i], from the public limits (wire order).
using L = VehicleStateFdLimits;
constexpr std::array<double, 12> kLimit{L::kPositionM,    L::kPositionM,    L::kPositionM,    L::kVelocityMS,
                                        L::kVelocityMS,   L::kVelocityMS,   L::kRollPitchRad, L::kRollPitchRad,
                                        L::kYawRad,       L::kBodyRateRadS, L::kBodyRateRadS, L::kBodyRateRadS};

// --- DSDL ---------------------------------------------------------------------------

TEST(VehicleStateFdDsdl, DefinitionFillsTheStatedPayload) {
  const std::string file_name = std::to_string(kVehicleStateFdDataTypeId) + ".VehicleStateFD.uavcan";
  const std::string source = protocol_test::read_file(std::string(FC_PROTOCOL_DSDL_DIR) + "/ppcfc/" + file_name);
  ASSERT_FALSE(source.empty()) << "missing firmware/protocol/dsdl/ppcfc/" << file_name;
  const auto fields = protocol_test::parse_dsdl_fields(source);
  ASSERT_EQ(fields.size(), 5U);
  EXPECT_EQ(fields[0].type, "uint56");
  for (std::size_t i = 1; i < fields.size(); ++i) EXPECT_EQ(fields[i].type, "float32[3]") << i;
  EXPECT_EQ(protocol_test::static_bit_length(fields), kVehicleStateFdPayloadBytes * 8U);
  EXPECT_EQ(kVehicleStateFdPayloadBytes, 7U + 12U * 4U);
  EXPECT_LT(kVehicleStateFdPayloadBytes, kVehicleStateFdLength);  // room for the tail byte
  EXPECT_TRUE(is_valid_fd_length(kVehicleStateFdLength));
  // The frame CRC and the tail byte fit in the spare bytes.
  EXPECT_EQ(kVehicleStateFdCrcFirstByte, kVehicleStateFdPayloadBytes);
  EXPECT_LT(kVehicleStateFdCrcFirstByte + 2U, kVehicleStateFdLength - 1U);
}

TEST(VehicleStateFdDsdl, SignatureFollowsFromTheDsdlFile) {
  const std::string file_name = std::to_string(kVehicleStateFdDataTypeId) + ".VehicleStateFD.uavcan";
  const std::string source = protocol_test::read_file(std::string(FC_PROTOCOL_DSDL_DIR) + "/ppcfc/" + file_name);
  ASSERT_FALSE(source.empty());
  const auto fields = protocol_test::parse_dsdl_fields(source);
  EXPECT_EQ(protocol_test::crc64_we(protocol_test::normalised_definition("ppcfc.VehicleStateFD", fields)),
            kVehicleStateFdSignature);
}

// --- Encoder ------------------------------------------------------------------------

TEST(VehicleStateFdEncoder, FrameFormatAndId) {
  const CanAnyFrame f = fd_frame(sample_state(), 123, 9);
  // Priority 16 << 24 | 20401 = 0x4FB1 << 8 | node 20 = 0x14.
  EXPECT_EQ(f.id, make_message_id(16, 20401, 20));
  EXPECT_EQ(f.id, 0x104FB114U);
  const CanIdFields id = decode_can_id(f.id);
  EXPECT_TRUE(id.fits_29_bits);
  EXPECT_FALSE(id.service_not_message);
  EXPECT_EQ(id.priority, kVehicleStatePriority);
  EXPECT_TRUE(f.extended);
  EXPECT_TRUE(f.fd);
  EXPECT_TRUE(f.bit_rate_switch);
  EXPECT_EQ(f.length, 64);
  EXPECT_TRUE(kFlightControllerFdRxFilter.matches(f.id));
  EXPECT_FALSE(kFlightControllerRxFilter.matches(f.id));  // the classic state's filter does not pass it
}

TEST(VehicleStateFdEncoder, TailByteIsASingleFrameTransfer) {
  for (std::uint8_t tid = 0; tid < 32; ++tid) {
    const CanAnyFrame f = fd_frame(sample_state(), 0, tid);
    EXPECT_EQ(f.data[63], 0xC0 | tid) << int{tid};  // start 1, end 1, toggle 0
  }
  EXPECT_EQ(fd_frame(sample_state(), 0, 33).data[63], 0xC1);  // mod 32
  EXPECT_EQ(fd_frame(sample_state(), 0, 255).data[63], 0xC0 | 31);
}

TEST(VehicleStateFdEncoder, PaddingIsZero) {
  VehicleState<double> s = sample_state();
  s.body_rate_rad_s[2] = kNan;  // the last value, next to the padding, as the NaN pattern
  const CanAnyFrame f = fd_frame(s, kVehicleStateFdMaxSampleTimeUs, 31);
  for (std::size_t b = 57; b < 63; ++b) EXPECT_EQ(f.data[b], 0) << b;
}

TEST(VehicleStateFdEncoder, FrameCrcCoversEveryOtherByte) {
  for (std::uint8_t tid = 0; tid < 32; ++tid) {
    const CanAnyFrame f = fd_frame(other_state(), 123'456'789U + tid, tid);
    const std::uint16_t crc = expected_frame_crc(f);
    EXPECT_EQ(f.data[55], crc & 0xFFU) << int{tid};  // little-endian
    EXPECT_EQ(f.data[56], crc >> 8U) << int{tid};
  }
  // reseal_vehicle_state_fd() writes what the encoder writes.
  CanAnyFrame f = fd_frame(sample_state(), 42, 3);
  const CanAnyFrame encoded = f;
  f.data[55] ^= 0xFFU;
  reseal_vehicle_state_fd(f);
  EXPECT_EQ(f.data, encoded.data);
}

TEST(VehicleStateFdEncoder, SampleTimeIsAUint56LittleEndian) {
  const CanAnyFrame f = fd_frame(sample_state(), 0x0123456789ABCDULL, 0);
  const std::array<std::uint8_t, 7> expected{0xCD, 0xAB, 0x89, 0x67, 0x45, 0x23, 0x01};
  for (std::size_t b = 0; b < 7; ++b) EXPECT_EQ(f.data[b], expected[b]) << b;

  for (const std::uint64_t t : {std::uint64_t{0}, std::uint64_t{1}, std::uint64_t{1'000'000},
                                std::uint64_t{0xFFFFFFFFULL}, std::uint64_t{0x100000000ULL},
                                kVehicleStateFdMaxSampleTimeUs - 1U, kVehicleStateFdMaxSampleTimeUs}) {
    VehicleStateFdEncodeReport report;
    CanAnyFrame g;
    ASSERT_TRUE(encode_vehicle_state_fd(sample_state(), t, 0, kPlantNodeId, g, &report));
    EXPECT_EQ(wire_sample_time(g), t);
    EXPECT_FALSE(report.sample_time_clamped) << t;
    VehicleStateFdReceiver rx;
    ASSERT_TRUE(rx.accept(g, 0));
    EXPECT_EQ(rx.latest_sample_time_us(), t);
  }
  EXPECT_EQ(kVehicleStateFdMaxSampleTimeUs, 0x00FFFFFFFFFFFFFFULL);
}

TEST(VehicleStateFdEncoder, SampleTimeBeyond56BitsIsClamped) {
  for (const std::uint64_t t : {kVehicleStateFdMaxSampleTimeUs + 1U, std::uint64_t{1} << 60U,
                                std::numeric_limits<std::uint64_t>::max()}) {
    VehicleStateFdEncodeReport report;
    CanAnyFrame f;
    ASSERT_TRUE(encode_vehicle_state_fd(sample_state(), t, 0, kPlantNodeId, f, &report));
    EXPECT_TRUE(report.sample_time_clamped) << t;
    EXPECT_EQ(wire_sample_time(f), kVehicleStateFdMaxSampleTimeUs);
    for (std::size_t b = 0; b < 7; ++b) EXPECT_EQ(f.data[b], 0xFF);
    EXPECT_EQ(report.invalid_field_mask, 0);
  }
}

TEST(VehicleStateFdEncoder, EachValueIsItsFloat32LittleEndian) {
  VehicleState<double> s;
  s.position_m = {-3.0, 0.1, 999.999};
  s.velocity_m_s = {1.0 / 3.0, -99.5, 1e-30};
  s.euler_rad = {0.1, -1.2345678901234567, 3.0};
  s.body_rate_rad_s = {-0.0, 34.99, -7.25};
  const CanAnyFrame f = fd_frame(s, 0, 0);
  const auto v = flatten_state(s);
  for (std::size_t i = 0; i < v.size(); ++i) {
    EXPECT_EQ(wire_value_bits(f, i), bits_of(static_cast<float>(v[i]))) << "value " << i;
  }
  // Two by hand: -3.0f = 0xC0400000 (sign, exponent 128, mantissa 1.5) -> 00 00 40 C0;
  // 0.1f = 0x3DCCCCCD -> CD CC CC 3D.
  EXPECT_EQ(f.data[7], 0x00);
  EXPECT_EQ(f.data[8], 0x00);
  EXPECT_EQ(f.data[9], 0x40);
  EXPECT_EQ(f.data[10], 0xC0);
  EXPECT_EQ(f.data[11], 0xCD);
  EXPECT_EQ(f.data[12], 0xCC);
  EXPECT_EQ(f.data[13], 0xCC);
  EXPECT_EQ(f.data[14], 0x3D);
  EXPECT_EQ(wire_value_bits(f, 9), 0x80000000U);  // -0.0 keeps its sign
}

TEST(VehicleStateFdEncoder, AnglesAreWrapped) {
  VehicleState<double> s = sample_state();
  s.euler_rad = {2.0 * kPi + 0.1, -0.2 - 4.0 * kPi, 3.0 * kPi};
  VehicleStateFdEncodeReport report;
  CanAnyFrame f;
  ASSERT_TRUE(encode_vehicle_state_fd(s, 0, 0, kPlantNodeId, f, &report));
  EXPECT_EQ(report.invalid_field_mask, 0);
  const float roll = std::bit_cast<float>(wire_value_bits(f, 6));
  const float pitch = std::bit_cast<float>(wire_value_bits(f, 7));
  const float yaw = std::bit_cast<float>(wire_value_bits(f, 8));
  EXPECT_EQ(roll, 0.1F);
  EXPECT_EQ(pitch, -0.2F);
  EXPECT_EQ(std::fabs(yaw), static_cast<float>(kPi));  // 3 pi is pi or -pi: the same heading

  for (const double y : {kPi, -kPi, kPi + 0.001, 7.0, -20.0, 1e6}) {
    s.euler_rad[2] = y;
    ASSERT_TRUE(encode_vehicle_state_fd(s, 0, 0, kPlantNodeId, f, &report));
    EXPECT_EQ(report.invalid_field_mask, 0) << y;  // yaw is never out of range
    const double sent = static_cast<double>(std::bit_cast<float>(wire_value_bits(f, 8)));
    EXPECT_LE(std::fabs(sent), static_cast<double>(static_cast<float>(kPi))) << y;
    EXPECT_NEAR(std::remainder(sent - y, 2.0 * kPi), 0.0, 1e-6) << y;
  }
  // A roll that wraps to beyond pi/2 is out of range (bit 6), not folded.
  s = sample_state();
  s.euler_rad[0] = kPi - 0.1;
  ASSERT_TRUE(encode_vehicle_state_fd(s, 0, 0, kPlantNodeId, f, &report));
  EXPECT_EQ(report.invalid_field_mask, 1U << 6);
}

TEST(VehicleStateFdEncoder, ValuesAtTheLimitsAreValid) {
  VehicleState<double> s;
  s.position_m = {L::kPositionM, -L::kPositionM, 0.0};
  s.velocity_m_s = {L::kVelocityMS, -L::kVelocityMS, 0.0};
  s.euler_rad = {L::kRollPitchRad, -L::kRollPitchRad, L::kYawRad};
  s.body_rate_rad_s = {L::kBodyRateRadS, -L::kBodyRateRadS, 0.0};
  VehicleStateFdEncodeReport report;
  CanAnyFrame f;
  ASSERT_TRUE(encode_vehicle_state_fd(s, 0, 0, kPlantNodeId, f, &report));
  EXPECT_EQ(report.invalid_field_mask, 0);
  // float(pi/2) is above pi/2 in double: both receivers still take it (float limits).
  EXPECT_GT(static_cast<double>(static_cast<float>(L::kRollPitchRad)), L::kRollPitchRad);
  VehicleStateFdReceiver rx;
  EXPECT_TRUE(rx.accept(f, 0));
  VehicleStateFdReceiverDouble rxd;
  EXPECT_TRUE(rxd.accept(f, 0));
  EXPECT_EQ(rxd.latest_state().euler_rad[0], static_cast<double>(static_cast<float>(L::kRollPitchRad)));
}

TEST(VehicleStateFdEncoder, EachInvalidValueSetsExactlyItsBitAndIsNanOnTheWire) {
  const VehicleStateValues<double> base = flatten_state(sample_state());
  for (std::size_t i = 0; i < 12; ++i) {
    std::vector<double> bad{kNan, kInf, -kInf};
    if (i != 8) {  // yaw wraps: no finite yaw is out of range
      bad.push_back(std::nextafter(kLimit[i], kInf));
      bad.push_back(-std::nextafter(kLimit[i], kInf));
      bad.push_back(kLimit[i] * 1.01);
    }
    for (const double x : bad) {
      VehicleStateValues<double> v = base;
      v[i] = x;
      VehicleStateFdEncodeReport report;
      CanAnyFrame f;
      ASSERT_TRUE(encode_vehicle_state_fd(unflatten_state(v), 1000, 3, kPlantNodeId, f, &report));
      EXPECT_EQ(report.invalid_field_mask, 1U << i) << "value " << i << " = " << x;
      EXPECT_EQ(wire_value_bits(f, i), 0x7FC00000U) << "value " << i << " = " << x;  // quiet NaN
      EXPECT_TRUE(std::isnan(std::bit_cast<float>(wire_value_bits(f, i))));
      for (std::size_t j = 0; j < 12; ++j) {
        if (j != i) {
          EXPECT_EQ(wire_value_bits(f, j), bits_of(static_cast<float>(base[j])));
        }
      }
      VehicleStateFdReceiver rx;
      EXPECT_FALSE(rx.accept(f, 0));
      EXPECT_EQ(rx.counters().invalid_value, 1U);
      EXPECT_EQ(rx.counters().rejected(), 1U);
      EXPECT_FALSE(rx.has_state());
      VehicleStateFdReceiverDouble rxd;
      EXPECT_FALSE(rxd.accept(f, 0));
      EXPECT_EQ(rxd.counters().invalid_value, 1U);
    }
  }
}

TEST(VehicleStateFdEncoder, SeveralInvalidValues) {
  VehicleState<double> s = sample_state();
  s.position_m[0] = kNan;
  s.velocity_m_s[1] = -100.5;
  s.euler_rad[2] = kInf;
  s.body_rate_rad_s[2] = 36.0;
  VehicleStateFdEncodeReport report;
  CanAnyFrame f;
  ASSERT_TRUE(encode_vehicle_state_fd(s, 0, 0, kPlantNodeId, f, &report));
  EXPECT_EQ(report.invalid_field_mask, (1U << 0) | (1U << 4) | (1U << 8) | (1U << 11));
}

TEST(VehicleStateFdEncoder, InvalidNodeIdWritesNothing) {
  for (const std::uint8_t node : {std::uint8_t{0}, std::uint8_t{128}, std::uint8_t{255}}) {
    CanAnyFrame f;
    f.id = 0x1234;
    f.fd = false;
    f.length = 5;
    f.data.fill(0xA5);
    VehicleStateFdEncodeReport report;
    report.invalid_field_mask = 0xFFFF;
    EXPECT_FALSE(encode_vehicle_state_fd(sample_state(), 0, 0, node, f, &report)) << int{node};
    EXPECT_TRUE(report.invalid_node_id);
    EXPECT_EQ(report.invalid_field_mask, 0);
    EXPECT_EQ(f.id, 0x1234U);
    EXPECT_FALSE(f.fd);
    EXPECT_EQ(f.length, 5);
    for (const std::uint8_t b : f.data) EXPECT_EQ(b, 0xA5);
    EXPECT_FALSE(encode_vehicle_state_fd(sample_state(), 0, 0, node, f));  // no report
  }
  CanAnyFrame f;
  VehicleStateFdEncodeReport report;
  EXPECT_TRUE(encode_vehicle_state_fd(sample_state(), 0, 0, 1, f, &report));
  EXPECT_TRUE(encode_vehicle_state_fd(sample_state(), 0, 0, 127, f, &report));
  EXPECT_FALSE(report.invalid_node_id);
  EXPECT_EQ(f.id & 0x7FU, 127U);
}

// --- Round trips --------------------------------------------------------------------

TEST(VehicleStateFdRoundTrip, FloatReceiverSeesWhatCastStateGives) {
  protocol_test::StateGenerator classic_range;
  WideStateGenerator wide_range;
  VehicleStateFdReceiver rx;
  std::uint8_t tid = 0;
  std::uint64_t t = 0;
  for (int n = 0; n < 20000; ++n) {
    const VehicleState<double> s = (n % 2 == 0) ? classic_range.next() : wide_range.next();
    VehicleStateFdEncodeReport report;
    CanAnyFrame f;
    ASSERT_TRUE(encode_vehicle_state_fd(s, t, tid, kPlantNodeId, f, &report));
    ASSERT_EQ(report.invalid_field_mask, 0) << n;
    ASSERT_TRUE(rx.accept(f, t)) << n;
    expect_bit_identical(rx.latest_state(), cast_state<float>(wrapped(s)));
    EXPECT_EQ(rx.latest_sample_time_us(), t);
    EXPECT_EQ(rx.latest_transfer_id(), tid);
    tid = next_transfer_id(tid);
    t += kTick_us;
  }
  EXPECT_EQ(rx.counters().accepted, 20000U);
  EXPECT_EQ(rx.counters().rejected(), 0U);
  EXPECT_EQ(rx.counters().repeated_samples, 0U);
}

TEST(VehicleStateFdRoundTrip, DoubleReceiverSeesTheFloatValuesWidened) {
  WideStateGenerator gen;
  VehicleStateFdReceiverDouble rx;
  std::uint8_t tid = 0;
  for (int n = 0; n < 5000; ++n) {
    const VehicleState<double> s = gen.next();
    ASSERT_TRUE(rx.accept(fd_frame(s, static_cast<std::uint64_t>(n), tid), static_cast<std::uint64_t>(n) * kTick_us));
    const auto expected = flatten_state(wrapped(s));
    const auto got = flatten_state(rx.latest_state());
    for (std::size_t i = 0; i < got.size(); ++i) {
      EXPECT_EQ(got[i], static_cast<double>(static_cast<float>(expected[i]))) << n << " value " << i;
    }
    tid = next_transfer_id(tid);
  }
}

// --- Receiver -----------------------------------------------------------------------

constexpr std::uint64_t kGoodSampleTime_us = 5'000'000;

/// A float receiver that has accepted sample_state() (sample time 5 s, transfer ID 10)
/// at receive time 1 s.
class FdReceiver : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_FALSE(rx_.has_state());
    ASSERT_TRUE(rx_.accept(fd_frame(sample_state(), kGoodSampleTime_us, 10), t_us_));
    good_ = rx_.latest_state();
    ASSERT_EQ(rx_.counters().accepted, 1U);
    ASSERT_EQ(rx_.counters().rejected(), 0U);
    ASSERT_FALSE(rx_.latest_is_repeat());
  }

  /// A next frame that would be accepted: other_state(), transfer ID 11, 1 ms later.
  static CanAnyFrame next_frame() { return fd_frame(other_state(), kGoodSampleTime_us + kTick_us, 11); }

  /// The rejection left everything of the last good sample as it was, bit for bit.
  void expect_unchanged() const {
    expect_bit_identical(rx_.latest_state(), good_);
    expect_bit_identical(rx_.latest_state(), cast_state<float>(sample_state()));
    EXPECT_TRUE(rx_.has_state());
    EXPECT_EQ(rx_.latest_transfer_id(), 10);
    EXPECT_EQ(rx_.latest_timestamp_us(), 1'000'000U);
    EXPECT_EQ(rx_.latest_sample_time_us(), kGoodSampleTime_us);
    EXPECT_FALSE(rx_.latest_is_repeat());
    EXPECT_EQ(rx_.counters().accepted, 1U);
    EXPECT_EQ(rx_.counters().repeated_samples, 0U);
  }

  /// Exactly one rejection, under `counter`.
  void expect_one_rejection(std::uint32_t VehicleStateFdReceiverCounters::*counter) const {
    EXPECT_EQ(rx_.counters().*counter, 1U);
    EXPECT_EQ(rx_.counters().rejected(), 1U);
    expect_unchanged();
  }

  VehicleStateFdReceiver rx_;
  VehicleState<float> good_{};
  std::uint64_t t_us_ = 1'000'000;
};

TEST_F(FdReceiver, AcceptsTheNextSample) {
  EXPECT_TRUE(rx_.accept(next_frame(), t_us_ + kTick_us));
  expect_bit_identical(rx_.latest_state(), cast_state<float>(other_state()));
  EXPECT_EQ(rx_.latest_transfer_id(), 11);
  EXPECT_EQ(rx_.latest_timestamp_us(), t_us_ + kTick_us);
  EXPECT_EQ(rx_.latest_sample_time_us(), kGoodSampleTime_us + kTick_us);
  EXPECT_FALSE(rx_.latest_is_repeat());
  EXPECT_EQ(rx_.counters().accepted, 2U);
  EXPECT_EQ(rx_.counters().rejected(), 0U);
}

TEST(FdReceiverFirstSample, AnyTransferIdAndSampleTimeIsTakenFirst) {
  VehicleStateFdReceiver rx;
  EXPECT_FALSE(rx.has_state());
  EXPECT_TRUE(rx.accept(fd_frame(sample_state(), 0, 27), 0));
  EXPECT_TRUE(rx.has_state());
  EXPECT_FALSE(rx.latest_is_repeat());  // nothing before it to repeat
  EXPECT_EQ(rx.latest_transfer_id(), 27);
  EXPECT_EQ(rx.latest_sample_time_us(), 0U);
  EXPECT_EQ(rx.counters().repeated_samples, 0U);
}

// One test per reason, in the order checked.

TEST_F(FdReceiver, NotExtended) {
  CanAnyFrame f = next_frame();
  f.extended = false;
  EXPECT_FALSE(rx_.accept(f, t_us_ + kTick_us));
  expect_one_rejection(&VehicleStateFdReceiverCounters::not_extended);
}

TEST_F(FdReceiver, UnknownIdOtherDataType) {
  CanAnyFrame f = next_frame();
  f.id = make_message_id(kVehicleStatePriority, kVehicleStateDataTypeId, kPlantNodeId);  // the classic state
  EXPECT_FALSE(rx_.accept(f, t_us_ + kTick_us));
  expect_one_rejection(&VehicleStateFdReceiverCounters::unknown_id);
}

TEST_F(FdReceiver, UnknownIdRawCommand) {
  const CanFrame raw = encode_raw_command(RotorCommand<float>{}, RawCommandScaling{}, 0, kPlantNodeId);
  EXPECT_FALSE(rx_.accept(to_any(raw), t_us_ + kTick_us));
  expect_one_rejection(&VehicleStateFdReceiverCounters::unknown_id);
}

TEST_F(FdReceiver, UnknownIdServiceFrame) {
  CanAnyFrame f = next_frame();
  f.id |= 0x80U;  // service, not message
  EXPECT_FALSE(rx_.accept(f, t_us_ + kTick_us));
  expect_one_rejection(&VehicleStateFdReceiverCounters::unknown_id);
}

TEST_F(FdReceiver, UnknownIdBeyond29Bits) {
  CanAnyFrame f = next_frame();
  f.id |= 0x20000000U;
  EXPECT_FALSE(rx_.accept(f, t_us_ + kTick_us));
  expect_one_rejection(&VehicleStateFdReceiverCounters::unknown_id);
}

TEST_F(FdReceiver, WrongSourceNode) {
  EXPECT_FALSE(rx_.accept(fd_frame(other_state(), kGoodSampleTime_us + kTick_us, 11, kPlantNodeId + 1),
                          t_us_ + kTick_us));
  expect_one_rejection(&VehicleStateFdReceiverCounters::wrong_source_node);
}

TEST_F(FdReceiver, ClassicFrameWithTheFdIdIsNotFd) {
  CanFrame classic;
  classic.id = make_message_id(kVehicleStatePriority, kVehicleStateFdDataTypeId, kPlantNodeId);
  classic.dlc = 8;
  classic.data[7] = encode_tail_byte(TailByte{true, true, false, 11});
  EXPECT_FALSE(rx_.accept(to_any(classic), t_us_ + kTick_us));
  expect_one_rejection(&VehicleStateFdReceiverCounters::not_fd);
}

TEST_F(FdReceiver, FdFlagClearedIsNotFdEvenWithLength64) {
  CanAnyFrame f = next_frame();
  f.fd = false;  // checked before the length
  EXPECT_FALSE(rx_.accept(f, t_us_ + kTick_us));
  expect_one_rejection(&VehicleStateFdReceiverCounters::not_fd);
}

TEST_F(FdReceiver, WrongLength) {
  CanAnyFrame f = next_frame();
  f.length = 48;
  EXPECT_FALSE(rx_.accept(f, t_us_ + kTick_us));
  expect_one_rejection(&VehicleStateFdReceiverCounters::wrong_length);
}

TEST_F(FdReceiver, EveryLengthButSixtyFourIsWrong) {
  // Valid FD lengths or not (is_valid_fd_length matters to the HAL only): exactly 64.
  std::uint32_t n = 0;
  for (unsigned length = 0; length <= 65; ++length) {
    if (length == 64) continue;
    CanAnyFrame f = next_frame();
    f.length = static_cast<std::uint8_t>(length);
    EXPECT_FALSE(rx_.accept(f, t_us_ + kTick_us)) << length;
    ++n;
    EXPECT_EQ(rx_.counters().wrong_length, n) << length;
  }
  EXPECT_EQ(n, 65U);
  EXPECT_EQ(rx_.counters().rejected(), n);
  expect_unchanged();
  EXPECT_TRUE(rx_.accept(next_frame(), t_us_ + kTick_us));  // and 64 is right
}

TEST_F(FdReceiver, NotSingleFrameNoStart) {
  CanAnyFrame f = next_frame();
  f.data[63] = encode_tail_byte(TailByte{false, true, false, 11});
  EXPECT_FALSE(rx_.accept(f, t_us_ + kTick_us));
  expect_one_rejection(&VehicleStateFdReceiverCounters::not_single_frame);
}

TEST_F(FdReceiver, NotSingleFrameNoEnd) {
  CanAnyFrame f = next_frame();
  f.data[63] = encode_tail_byte(TailByte{true, false, false, 11});
  EXPECT_FALSE(rx_.accept(f, t_us_ + kTick_us));
  expect_one_rejection(&VehicleStateFdReceiverCounters::not_single_frame);
}

TEST_F(FdReceiver, NotSingleFrameToggleSet) {
  CanAnyFrame f = next_frame();
  f.data[63] = encode_tail_byte(TailByte{true, true, true, 11});
  EXPECT_FALSE(rx_.accept(f, t_us_ + kTick_us));
  expect_one_rejection(&VehicleStateFdReceiverCounters::not_single_frame);
}

TEST_F(FdReceiver, DuplicateTransferIdInsideTheWindow) {
  EXPECT_FALSE(rx_.accept(fd_frame(other_state(), kGoodSampleTime_us + kTick_us, 10), t_us_ + kTick_us));
  expect_one_rejection(&VehicleStateFdReceiverCounters::duplicate_transfer_id);
}

TEST_F(FdReceiver, StaleTransferIdInsideTheWindow) {
  EXPECT_FALSE(rx_.accept(fd_frame(other_state(), kGoodSampleTime_us + kTick_us, 9), t_us_ + kTick_us));
  expect_one_rejection(&VehicleStateFdReceiverCounters::stale_transfer_id);
  // 27 is 17 ahead of 10, i.e. 15 behind: stale too.
  EXPECT_FALSE(rx_.accept(fd_frame(other_state(), kGoodSampleTime_us + kTick_us, 27), t_us_ + 2 * kTick_us));
  EXPECT_EQ(rx_.counters().stale_transfer_id, 2U);
  EXPECT_EQ(rx_.counters().rejected(), 2U);
  expect_unchanged();
}

TEST_F(FdReceiver, SixteenAheadIsStillNew) {
  EXPECT_TRUE(rx_.accept(fd_frame(other_state(), kGoodSampleTime_us + kTick_us, 26), t_us_ + kTick_us));
  EXPECT_EQ(rx_.latest_transfer_id(), 26);
}

TEST_F(FdReceiver, WindowEndsAtTheTransferIdTimeout) {
  // Just inside the 16 ms window the order is trusted ...
  EXPECT_FALSE(rx_.accept(fd_frame(other_state(), kGoodSampleTime_us + kTick_us, 10), t_us_ + 15'999));
  EXPECT_EQ(rx_.counters().duplicate_transfer_id, 1U);
  // ... from 16 ms on, any transfer ID (even the same or an "older" one) is taken.
  EXPECT_TRUE(rx_.accept(fd_frame(other_state(), kGoodSampleTime_us + kTick_us, 10), t_us_ + 16'000));
  EXPECT_EQ(rx_.latest_transfer_id(), 10);
  EXPECT_TRUE(rx_.accept(fd_frame(sample_state(), kGoodSampleTime_us + 2 * kTick_us, 9), t_us_ + 40'000));
  EXPECT_EQ(rx_.latest_transfer_id(), 9);
  EXPECT_EQ(rx_.counters().accepted, 3U);
  EXPECT_EQ(rx_.counters().rejected(), 1U);
}

TEST_F(FdReceiver, ClockGoingBackwardsCountsAsOutsideTheWindow) {
  // As in the classic receiver: the unsigned difference of an earlier receive time is
  // huge, so the transfer-ID order is not trusted and a duplicate ID is taken.
  EXPECT_TRUE(rx_.accept(fd_frame(other_state(), kGoodSampleTime_us + kTick_us, 10), t_us_ - 1));
  EXPECT_EQ(rx_.latest_timestamp_us(), t_us_ - 1);
  EXPECT_EQ(rx_.latest_transfer_id(), 10);
  EXPECT_EQ(rx_.counters().rejected(), 0U);
}

TEST_F(FdReceiver, NanOnTheWireIsAnInvalidValue) {
  CanAnyFrame f = next_frame();
  set_value_bits(f, 4, 0x7FC00000U);
  EXPECT_FALSE(rx_.accept(f, t_us_ + kTick_us));
  expect_one_rejection(&VehicleStateFdReceiverCounters::invalid_value);
}

TEST_F(FdReceiver, OtherNanPatternsAndInfinitiesAreInvalidValues) {
  // Signalling NaN, negative quiet NaN, all-ones NaN, +inf, -inf.
  const std::array<std::uint32_t, 5> patterns{0x7F800001U, 0xFFC00000U, 0xFFFFFFFFU, 0x7F800000U, 0xFF800000U};
  std::uint32_t n = 0;
  for (std::size_t i = 0; i < 12; ++i) {
    for (const std::uint32_t p : patterns) {
      CanAnyFrame f = next_frame();
      set_value_bits(f, i, p);
      EXPECT_FALSE(rx_.accept(f, t_us_ + kTick_us)) << i << " " << p;
      EXPECT_EQ(rx_.counters().invalid_value, ++n);
    }
  }
  EXPECT_EQ(rx_.counters().rejected(), n);
  expect_unchanged();
}

TEST_F(FdReceiver, ValueJustBeyondItsFloatLimitIsInvalid) {
  std::uint32_t n = 0;
  for (std::size_t i = 0; i < 12; ++i) {
    const float at = static_cast<float>(kLimit[i]);
    const float beyond = std::nextafter(at, std::numeric_limits<float>::infinity());
    for (const float x : {beyond, -beyond}) {
      CanAnyFrame f = next_frame();
      set_value_bits(f, i, bits_of(x));
      EXPECT_FALSE(rx_.accept(f, t_us_ + kTick_us)) << i << " " << x;
      EXPECT_EQ(rx_.counters().invalid_value, ++n);
    }
  }
  EXPECT_EQ(rx_.counters().rejected(), n);
  expect_unchanged();
  // The float limit itself is inside (every value, also yaw = float(pi) > pi).
  CanAnyFrame f = next_frame();
  for (std::size_t i = 0; i < 12; ++i) set_value_bits(f, i, bits_of(-static_cast<float>(kLimit[i])));
  EXPECT_TRUE(rx_.accept(f, t_us_ + kTick_us));
}

TEST_F(FdReceiver, SampleTimeBackwards) {
  EXPECT_FALSE(rx_.accept(fd_frame(other_state(), kGoodSampleTime_us - 1, 11), t_us_ + kTick_us));
  expect_one_rejection(&VehicleStateFdReceiverCounters::sample_time_backwards);
}

TEST_F(FdReceiver, AfterTheWindowAnySampleTimeIsTaken) {
  // A sender that restarted its clock: 16 ms after the last accepted sample its order is
  // no longer trusted, as for transfer IDs.
  EXPECT_FALSE(rx_.accept(fd_frame(other_state(), 0, 11), t_us_ + 15'999));
  EXPECT_EQ(rx_.counters().sample_time_backwards, 1U);
  EXPECT_TRUE(rx_.accept(fd_frame(other_state(), 0, 11), t_us_ + 16'000));
  EXPECT_EQ(rx_.latest_sample_time_us(), 0U);
  EXPECT_FALSE(rx_.latest_is_repeat());
}

TEST_F(FdReceiver, OneFarFutureStampDoesNotLockTheReceiverOut) {
  // A spoofed or corrupted frame with the largest sample time and a valid CRC, arriving
  // after the window (inside it, sample_time_ahead refuses it), is valid on its own...
  ASSERT_TRUE(rx_.accept(fd_frame(other_state(), kVehicleStateFdMaxSampleTimeUs, 11), t_us_ + 16 * kTick_us));
  // ... the true sender's next samples are behind it: refused inside the window,
  EXPECT_FALSE(rx_.accept(fd_frame(sample_state(), kGoodSampleTime_us + 17 * kTick_us, 12), t_us_ + 17 * kTick_us));
  EXPECT_EQ(rx_.counters().sample_time_backwards, 1U);
  // ... and taken once the window since the last accepted sample has passed.
  EXPECT_TRUE(rx_.accept(fd_frame(sample_state(), kGoodSampleTime_us + 32 * kTick_us, 13), t_us_ + 32 * kTick_us));
  EXPECT_EQ(rx_.latest_sample_time_us(), kGoodSampleTime_us + 32 * kTick_us);
}

// --- Frame CRC -----------------------------------------------------------------------

TEST_F(FdReceiver, BadCrc) {
  CanAnyFrame f = next_frame();
  f.data[55] ^= 0x01U;
  EXPECT_FALSE(rx_.accept(f, t_us_ + kTick_us));
  expect_one_rejection(&VehicleStateFdReceiverCounters::bad_crc);
}

TEST_F(FdReceiver, EverySingleBitFlipBeforeTheTailByteIsABadCrc) {
  // What the fault bridge's --corrupt-payload does (one bit in bytes 0..62), every bit;
  // among them the 2^55 us sample-time flip that made a sample valid before.
  for (std::size_t bit = 0; bit < 63U * 8U; ++bit) {
    CanAnyFrame f = next_frame();
    f.data[bit / 8U] = static_cast<std::uint8_t>(f.data[bit / 8U] ^ (1U << (bit % 8U)));
    EXPECT_FALSE(rx_.accept(f, t_us_ + kTick_us)) << bit;
  }
  EXPECT_EQ(rx_.counters().bad_crc, 63U * 8U);
  EXPECT_EQ(rx_.counters().rejected(), 63U * 8U);
  expect_unchanged();
}

TEST_F(FdReceiver, TheCrcCoversTheTransferId) {
  CanAnyFrame f = next_frame();
  f.data[63] ^= 0x01U;  // transfer ID 11 -> 10: a duplicate, if the CRC did not cover it
  EXPECT_FALSE(rx_.accept(f, t_us_ + kTick_us));
  expect_one_rejection(&VehicleStateFdReceiverCounters::bad_crc);
}

TEST_F(FdReceiver, TheCrcIsSeededWithTheSignature) {
  // A frame of the same layout whose CRC was computed without the signature (another
  // definition of the type) is refused.
  CanAnyFrame f = next_frame();
  std::vector<std::uint8_t> covered(f.data.begin(), f.data.begin() + 55);
  covered.insert(covered.end(), f.data.begin() + 57, f.data.begin() + 64);
  const std::uint16_t unseeded = crc16_ccitt_false(covered.data(), covered.size());
  f.data[55] = static_cast<std::uint8_t>(unseeded & 0xFFU);
  f.data[56] = static_cast<std::uint8_t>(unseeded >> 8U);
  EXPECT_FALSE(rx_.accept(f, t_us_ + kTick_us));
  expect_one_rejection(&VehicleStateFdReceiverCounters::bad_crc);
}

TEST_F(FdReceiver, CrcIsCheckedAfterTheTailByteAndBeforeTheTransferId) {
  CanAnyFrame toggled = next_frame();
  toggled.data[63] = static_cast<std::uint8_t>(toggled.data[63] | 0x20U);  // toggle set, CRC now wrong too
  EXPECT_FALSE(rx_.accept(toggled, t_us_ + kTick_us));
  EXPECT_EQ(rx_.counters().not_single_frame, 1U);
  CanAnyFrame duplicate = fd_frame(other_state(), kGoodSampleTime_us + kTick_us, 10);
  duplicate.data[20] ^= 0x10U;
  EXPECT_FALSE(rx_.accept(duplicate, t_us_ + kTick_us));
  EXPECT_EQ(rx_.counters().bad_crc, 1U);
  EXPECT_EQ(rx_.counters().duplicate_transfer_id, 0U);
  EXPECT_EQ(rx_.counters().rejected(), 2U);
  expect_unchanged();
}

// --- Sample time ahead -----------------------------------------------------------------

TEST_F(FdReceiver, SampleTimeAheadByElapsedPlusMarginIsTheLastAccepted) {
  // 3 ms of receive time: up to 3 ms + 5 ms of sample time ahead is taken.
  const std::uint64_t limit = kGoodSampleTime_us + 3 * kTick_us + kVehicleStateFdSampleTimeAheadMarginUs;
  EXPECT_TRUE(rx_.accept(fd_frame(other_state(), limit, 11), t_us_ + 3 * kTick_us));
  EXPECT_EQ(rx_.latest_sample_time_us(), limit);
  EXPECT_EQ(rx_.counters().rejected(), 0U);
}

TEST_F(FdReceiver, SampleTimeAheadOneMicrosecondBeyondIsRejected) {
  const std::uint64_t limit = kGoodSampleTime_us + 3 * kTick_us + kVehicleStateFdSampleTimeAheadMarginUs;
  EXPECT_FALSE(rx_.accept(fd_frame(other_state(), limit + 1, 11), t_us_ + 3 * kTick_us));
  expect_one_rejection(&VehicleStateFdReceiverCounters::sample_time_ahead);
  EXPECT_FALSE(rx_.latest_invalid_sample().present);
}

TEST_F(FdReceiver, TheCorruptedStampOfTheFaultTableIsSampleTimeAhead) {
  // The 2^55 us jump of docs/reliability.md, with a valid CRC (a faulty sender).
  EXPECT_FALSE(rx_.accept(fd_frame(other_state(), kGoodSampleTime_us + (std::uint64_t{1} << 55U), 11),
                          t_us_ + kTick_us));
  expect_one_rejection(&VehicleStateFdReceiverCounters::sample_time_ahead);
  // The true sender's next sample is taken at once: nothing was locked out.
  EXPECT_TRUE(rx_.accept(fd_frame(other_state(), kGoodSampleTime_us + 2 * kTick_us, 12), t_us_ + 2 * kTick_us));
}

TEST_F(FdReceiver, ABurstOfSamplesWithNoReceiveTimeBetweenIsTaken) {
  // Frames queued behind a stall arrive microseconds apart, 1 ms of sample time apart,
  // and with one of them lost: each is at most 2 ms ahead of "elapsed".
  std::uint64_t t = t_us_ + 30 * kTick_us;  // after the window: the first is taken anyway
  std::uint64_t sample = kGoodSampleTime_us + 30 * kTick_us;
  std::uint8_t tid = 11;
  for (int k = 0; k < 12; ++k) {
    ASSERT_TRUE(rx_.accept(fd_frame(other_state(), sample, tid), t)) << k;
    t += 5;
    sample += (k == 6 ? 2 : 1) * kTick_us;
    tid = next_transfer_id(k == 6 ? next_transfer_id(tid) : tid);
  }
  EXPECT_EQ(rx_.counters().rejected(), 0U);
}

TEST_F(FdReceiver, AfterTheWindowAnySampleTimeAheadIsTaken) {
  const std::uint64_t far = kGoodSampleTime_us + 60'000 * kTick_us;
  EXPECT_FALSE(rx_.accept(fd_frame(other_state(), far, 11), t_us_ + 15'999));
  EXPECT_EQ(rx_.counters().sample_time_ahead, 1U);
  EXPECT_TRUE(rx_.accept(fd_frame(other_state(), far, 11), t_us_ + 16'000));
  EXPECT_EQ(rx_.latest_sample_time_us(), far);
}

TEST_F(FdReceiver, InvalidValueIsCheckedBeforeSampleTimeAhead) {
  CanAnyFrame f = fd_frame(other_state(), kGoodSampleTime_us + 100 * kTick_us, 11);  // ahead
  set_value_bits(f, 3, 0x7FC00000U);                                                // and NaN
  EXPECT_FALSE(rx_.accept(f, t_us_ + kTick_us));
  expect_one_rejection(&VehicleStateFdReceiverCounters::invalid_value);
  // Not a tick on the sender's clock either: its time is not trusted.
  EXPECT_FALSE(rx_.latest_invalid_sample().present);
}

TEST_F(FdReceiver, AnInvalidValueLeavesItsSampleTimeAndTransferId) {
  CanAnyFrame f = fd_frame(sample_state(), kGoodSampleTime_us + kTick_us, 11);
  set_value_bits(f, 0, 0x7FC00000U);
  EXPECT_FALSE(rx_.accept(f, t_us_ + kTick_us));
  ASSERT_TRUE(rx_.latest_invalid_sample().present);
  EXPECT_EQ(rx_.latest_invalid_sample().sample_time_us, kGoodSampleTime_us + kTick_us);
  EXPECT_EQ(rx_.latest_invalid_sample().transfer_id, 11);
  expect_unchanged();
  // Cleared by the next call, whatever it brings.
  EXPECT_TRUE(rx_.accept(fd_frame(other_state(), kGoodSampleTime_us + 2 * kTick_us, 12), t_us_ + 2 * kTick_us));
  EXPECT_FALSE(rx_.latest_invalid_sample().present);
  // Not recorded when its sample time is behind the last accepted one, nor for a
  // transport fault.
  CanAnyFrame old = fd_frame(sample_state(), kGoodSampleTime_us, 13);
  set_value_bits(old, 0, 0x7FC00000U);
  EXPECT_FALSE(rx_.accept(old, t_us_ + 3 * kTick_us));
  EXPECT_FALSE(rx_.latest_invalid_sample().present);
  CanAnyFrame classic = fd_frame(sample_state(), kGoodSampleTime_us + 3 * kTick_us, 13);
  classic.fd = false;
  EXPECT_FALSE(rx_.accept(classic, t_us_ + 3 * kTick_us));
  EXPECT_FALSE(rx_.latest_invalid_sample().present);
}

TEST_F(FdReceiver, RepeatedSampleIsAcceptedAndFlagged) {
  // The sender repeats its last sample (same sample time) in a new transfer.
  EXPECT_TRUE(rx_.accept(fd_frame(sample_state(), kGoodSampleTime_us, 11), t_us_ + kTick_us));
  EXPECT_TRUE(rx_.latest_is_repeat());
  EXPECT_EQ(rx_.counters().repeated_samples, 1U);
  EXPECT_EQ(rx_.counters().accepted, 2U);
  EXPECT_EQ(rx_.latest_transfer_id(), 11);
  EXPECT_EQ(rx_.latest_timestamp_us(), t_us_ + kTick_us);
  // A later sample clears the flag; the count stays.
  EXPECT_TRUE(rx_.accept(fd_frame(other_state(), kGoodSampleTime_us + 1, 12), t_us_ + 2 * kTick_us));
  EXPECT_FALSE(rx_.latest_is_repeat());
  EXPECT_EQ(rx_.counters().repeated_samples, 1U);
  EXPECT_EQ(rx_.counters().accepted, 3U);
  EXPECT_EQ(rx_.counters().rejected(), 0U);
}

TEST_F(FdReceiver, RejectionDoesNotClearTheRepeatFlag) {
  ASSERT_TRUE(rx_.accept(fd_frame(sample_state(), kGoodSampleTime_us, 11), t_us_ + kTick_us));
  ASSERT_TRUE(rx_.latest_is_repeat());
  CanAnyFrame f = fd_frame(other_state(), kGoodSampleTime_us + 1, 12);
  f.length = 8;
  EXPECT_FALSE(rx_.accept(f, t_us_ + 2 * kTick_us));
  EXPECT_TRUE(rx_.latest_is_repeat());  // still describes the last accepted sample
}

// The order of the checks, where a frame fails more than one.

TEST_F(FdReceiver, TransferIdIsCheckedBeforeTheValues) {
  CanAnyFrame f = fd_frame(other_state(), kGoodSampleTime_us - 1, 10);  // duplicate, backwards
  set_value_bits(f, 0, 0x7FC00000U);                                     // and invalid
  EXPECT_FALSE(rx_.accept(f, t_us_ + kTick_us));
  expect_one_rejection(&VehicleStateFdReceiverCounters::duplicate_transfer_id);
}

TEST_F(FdReceiver, InvalidValueIsCheckedBeforeTheSampleTime) {
  CanAnyFrame f = fd_frame(other_state(), kGoodSampleTime_us - 1, 11);  // backwards
  set_value_bits(f, 11, 0x7F800000U);                                    // and +inf
  EXPECT_FALSE(rx_.accept(f, t_us_ + kTick_us));
  expect_one_rejection(&VehicleStateFdReceiverCounters::invalid_value);
}

TEST_F(FdReceiver, IdIsCheckedBeforeTheFormat) {
  const CanFrame raw = encode_raw_command(RotorCommand<float>{}, RawCommandScaling{}, 0, kPlantNodeId);
  CanAnyFrame f = to_any(raw);  // classic and 8 bytes, but first of all not our ID
  EXPECT_FALSE(rx_.accept(f, t_us_ + kTick_us));
  expect_one_rejection(&VehicleStateFdReceiverCounters::unknown_id);
}

TEST_F(FdReceiver, EveryFrameIsCountedExactlyOnce) {
  // Frames damaged at random: every call is either accepted or one rejection.
  std::mt19937 next(12345);  // the standard fixes its output sequence
  std::uint8_t tid = 11;
  std::uint64_t sample = kGoodSampleTime_us;
  std::uint64_t t = t_us_;
  const std::uint32_t frames = 20000;
  for (std::uint32_t n = 0; n < frames; ++n) {
    t += next() % 3000U;
    sample += next() % 3U;
    CanAnyFrame f = fd_frame(other_state(), sample - next() % 2U, static_cast<std::uint8_t>(tid + next() % 3U));
    switch (next() % 10U) {
      case 0: f.extended = (next() % 2U) == 0U; break;
      case 1: f.id ^= 1U << (next() % 30U); break;
      case 2: f.fd = (next() % 2U) == 0U; break;
      case 3: f.length = static_cast<std::uint8_t>(next() % 70U); break;
      case 4: f.data[63] ^= static_cast<std::uint8_t>(1U << (5U + next() % 3U)); break;
      case 5: f.data[7U + next() % 48U] = static_cast<std::uint8_t>(next()); break;  // bad_crc, mostly
      case 6:  // damaged behind a valid CRC: judged on its values
        f.data[7U + next() % 48U] = static_cast<std::uint8_t>(next());
        reseal_vehicle_state_fd(f);
        break;
      case 7: f = fd_frame(other_state(), sample + next() % 20000U, f.data[63] & 0x1FU); break;  // maybe ahead
      default: break;
    }
    rx_.accept(f, t);
    tid = next_transfer_id(tid);
    const VehicleStateFdReceiverCounters& c = rx_.counters();
    ASSERT_EQ(c.accepted + c.rejected(), n + 2U);  // + the fixture's sample
  }
  const VehicleStateFdReceiverCounters& c = rx_.counters();
  const std::uint32_t sum = c.not_extended + c.unknown_id + c.wrong_source_node + c.not_fd + c.wrong_length +
                            c.not_single_frame + c.bad_crc + c.duplicate_transfer_id + c.stale_transfer_id +
                            c.sample_time_backwards + c.invalid_value + c.sample_time_ahead;
  EXPECT_EQ(c.rejected(), sum);
  EXPECT_GT(c.accepted, 1U);
  EXPECT_GT(c.bad_crc, 0U);
  EXPECT_GT(c.invalid_value, 0U);
  EXPECT_GT(c.sample_time_ahead, 0U);
  // Whatever was accepted last is finite and within the limits.
  for (const float v : flatten_state(rx_.latest_state())) EXPECT_TRUE(std::isfinite(v));
}

TEST(FdReceiverConfig, ListensToTheConfiguredNode) {
  VehicleStateFdReceiverConfig config;
  config.source_node_id = 42;
  VehicleStateFdReceiver rx(config);
  EXPECT_TRUE(rx.accept(fd_frame(sample_state(), 0, 0, 42), 5));
  EXPECT_FALSE(rx.accept(fd_frame(sample_state(), 1, 1, kPlantNodeId), 6));
  EXPECT_EQ(rx.counters().wrong_source_node, 1U);
}

TEST(FdReceiverConfig, ShorterTransferIdWindow) {
  VehicleStateFdReceiverConfig config;
  config.transfer_id_timeout_us = 2000;
  VehicleStateFdReceiver rx(config);
  ASSERT_TRUE(rx.accept(fd_frame(sample_state(), 0, 5), 0));
  EXPECT_FALSE(rx.accept(fd_frame(sample_state(), 1, 5), 1999));
  EXPECT_TRUE(rx.accept(fd_frame(sample_state(), 2, 5), 2000));
  EXPECT_EQ(rx.counters().duplicate_transfer_id, 1U);
}

TEST(FdReceiverDouble, RejectsLikeTheFloatReceiver) {
  VehicleStateFdReceiverDouble rx;
  ASSERT_TRUE(rx.accept(fd_frame(sample_state(), 10, 0), 0));
  CanAnyFrame f = fd_frame(other_state(), 11, 1);
  f.fd = false;
  EXPECT_FALSE(rx.accept(f, 1000));
  EXPECT_FALSE(rx.accept(fd_frame(other_state(), 9, 1), 1000));
  EXPECT_EQ(rx.counters().not_fd, 1U);
  EXPECT_EQ(rx.counters().sample_time_backwards, 1U);
  EXPECT_EQ(rx.counters().rejected(), 2U);
  EXPECT_EQ(rx.latest_state().position_m[2], -2.5);  // a float32 exactly, unchanged
}

}  // namespace
}  // namespace fc::protocol
