// uavcan.equipment.ahrs.RawIMU in one CAN FD frame: binary16 conversion (exhaustive round
// trip, rounding, the resolution docs/can-protocol.md states), the frame the encoder writes
// read back byte by byte, the float32 path the estimator gets (float32(sample), what the
// in-process run's cast gives), the float16 fallback, and one test per rejection reason.
#include "firmware/protocol/raw_imu.hpp"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <string>

#include "dsdl_signature.hpp"
#include "firmware/protocol/dsdl_bits.hpp"
#include "firmware/protocol/float16.hpp"
#include "firmware/protocol/tail_byte.hpp"
#include "firmware/protocol/vehicle_state_fd.hpp"

namespace fc::protocol {
namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
constexpr std::uint64_t kTick_us = 1000;

// --- binary16 -----------------------------------------------------------------------

TEST(Float16, KnownEncodings) {
  EXPECT_EQ(float16_bits_from_float(0.0F), 0x0000);
  EXPECT_EQ(float16_bits_from_float(-0.0F), 0x8000);
  EXPECT_EQ(float16_bits_from_float(1.0F), 0x3C00);
  EXPECT_EQ(float16_bits_from_float(-2.0F), 0xC000);
  EXPECT_EQ(float16_bits_from_float(0.1F), 0x2E66);           // 0.0999755859375
  EXPECT_EQ(float16_bits_from_float(65504.0F), 0x7BFF);       // largest finite
  EXPECT_EQ(float16_bits_from_float(65520.0F), 0x7C00);       // ties to even: rounds up into inf
  EXPECT_EQ(float16_bits_from_float(1e6F), 0x7C00);
  EXPECT_EQ(float16_bits_from_float(-std::numeric_limits<float>::infinity()), 0xFC00);
  EXPECT_EQ(float16_bits_from_float(std::ldexp(1.0F, -14)), 0x0400);  // smallest normal
  EXPECT_EQ(float16_bits_from_float(std::ldexp(1.0F, -24)), 0x0001);  // smallest subnormal
  EXPECT_EQ(float16_bits_from_float(std::ldexp(1.0F, -26)), 0x0000);  // below half of it
  EXPECT_EQ(float16_bits_from_float(1.0F + std::ldexp(1.0F, -11)), 0x3C00);  // tie to even (down)
  EXPECT_EQ(float16_bits_from_float(1.0F + 3.0F * std::ldexp(1.0F, -11)), 0x3C02);  // tie to even (up)
  const std::uint16_t nan = float16_bits_from_float(std::numeric_limits<float>::quiet_NaN());
  EXPECT_EQ(nan & 0x7C00, 0x7C00);
  EXPECT_NE(nan & 0x03FF, 0);
}

TEST(Float16, EveryPatternDecodesAndEncodesBackToItself) {
  for (std::uint32_t h = 0; h <= 0xFFFFU; ++h) {
    const auto bits = static_cast<std::uint16_t>(h);
    const float f = float_from_float16_bits(bits);
    if ((bits & 0x7C00U) == 0x7C00U && (bits & 0x3FFU) != 0U) {
      EXPECT_TRUE(std::isnan(f)) << h;
      continue;
    }
    EXPECT_EQ(float16_bits_from_float(f), bits) << h;
  }
}

TEST(Float16, RoundingIsWithinHalfAStep) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(-200.0F, 200.0F);
  for (int i = 0; i < 200000; ++i) {
    const float x = u(rng);
    const float back = float_from_float16_bits(float16_bits_from_float(x));
    int e = 0;
    std::frexp(x, &e);  // |x| in [2^(e-1), 2^e)
    const float half_step = x == 0.0F ? 0.0F : std::ldexp(1.0F, e - 1 - 11);
    EXPECT_LE(std::fabs(back - x), half_step) << x;
  }
}

// The resolution docs/can-protocol.md and raw_imu.hpp state for the two fields at 1 g and
// at 2..4 rad/s: steps of 2^-7 m/s^2 and 2^-9 rad/s.
TEST(Float16, ResolutionAtOneGAndAtFastRates) {
  const float g = 9.80665F;
  const float step_at_g = float_from_float16_bits(static_cast<std::uint16_t>(float16_bits_from_float(g) + 1U)) -
                          float_from_float16_bits(float16_bits_from_float(g));
  EXPECT_FLOAT_EQ(step_at_g, 0.0078125F);
  const float step_at_3 = float_from_float16_bits(static_cast<std::uint16_t>(float16_bits_from_float(3.0F) + 1U)) - 3.0F;
  EXPECT_FLOAT_EQ(step_at_3, 0.001953125F);
}

// --- Encoder ------------------------------------------------------------------------

ImuSample<double> sample_imu() {
  ImuSample<double> s;
  s.gyro_rad_s = {0.123456789, -1.5, 3.25};
  s.specific_force_m_s2 = {0.4321, -0.05, -9.81234};
  s.valid = true;
  return s;
}

RawImuCovariance datasheet_covariance() {
  RawImuCovariance c;
  for (std::size_t i = 0; i < 3; ++i) {
    c.diagonal[i] = 2.4e-6;
    c.diagonal[3 + i] = 4.7e-4;
  }
  return c;
}

CanAnyFrame imu_frame(const ImuSample<double>& s, std::uint64_t t_us, std::uint8_t tid, double interval_s = 0.001,
                      std::uint8_t node = kPlantNodeId) {
  CanAnyFrame f;
  EXPECT_TRUE(encode_raw_imu(s, t_us, interval_s, datasheet_covariance(), tid, node, f));
  return f;
}

std::uint32_t wire_u32(const CanAnyFrame& f, std::size_t byte) {
  return static_cast<std::uint32_t>(f.data[byte]) | (static_cast<std::uint32_t>(f.data[byte + 1]) << 8U) |
         (static_cast<std::uint32_t>(f.data[byte + 2]) << 16U) | (static_cast<std::uint32_t>(f.data[byte + 3]) << 24U);
}
std::uint16_t wire_u16(const CanAnyFrame& f, std::size_t byte) {
  return static_cast<std::uint16_t>(f.data[byte] | (f.data[byte + 1] << 8U));
}
float wire_f32(const CanAnyFrame& f, std::size_t byte) { return std::bit_cast<float>(wire_u32(f, byte)); }

TEST(RawImuEncoder, FrameFormatAndId) {
  const CanAnyFrame f = imu_frame(sample_imu(), 5, 9);
  EXPECT_EQ(f.id, (16U << 24) | (1003U << 8) | 20U);
  EXPECT_TRUE(f.extended);
  EXPECT_TRUE(f.fd);
  EXPECT_TRUE(f.bit_rate_switch);
  EXPECT_EQ(f.length, 64);
  const TailByte t = decode_tail_byte(f.data[63]);
  EXPECT_TRUE(t.start_of_transfer);
  EXPECT_TRUE(t.end_of_transfer);
  EXPECT_FALSE(t.toggle);
  EXPECT_EQ(t.transfer_id, 9);
  for (std::size_t b = 60; b < 63; ++b) EXPECT_EQ(f.data[b], 0) << "padding byte " << b;
}

// The standard definition's fields at the offsets the DSDL gives (docs/can-protocol.md),
// read back byte by byte: every field up to the covariance is byte-aligned.
TEST(RawImuEncoder, StandardLayoutByteByByte) {
  const ImuSample<double> s = sample_imu();
  const std::uint64_t t = 0x00123456789ABCDEULL;
  const CanAnyFrame f = imu_frame(s, t, 1);
  std::uint64_t stamp = 0;
  for (std::size_t b = 0; b < 7; ++b) stamp |= static_cast<std::uint64_t>(f.data[b]) << (8U * b);
  EXPECT_EQ(stamp, t);
  EXPECT_EQ(wire_f32(f, 7), 0.001F);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(wire_u16(f, 11 + 2 * i), float16_bits_from_float(static_cast<float>(s.gyro_rad_s[i]))) << i;
    EXPECT_EQ(wire_u16(f, 29 + 2 * i), float16_bits_from_float(static_cast<float>(s.specific_force_m_s2[i]))) << i;
    // The integrals are the sample held over 1 ms, to float32 within 2 ulp.
    const float gi = wire_f32(f, 17 + 4 * i);
    const float ai = wire_f32(f, 35 + 4 * i);
    EXPECT_NEAR(gi, s.gyro_rad_s[i] * 1e-3, 2.0 * std::fabs(s.gyro_rad_s[i] * 1e-3) * 1.2e-7) << i;
    EXPECT_NEAR(ai, s.specific_force_m_s2[i] * 1e-3, 2.0 * std::fabs(s.specific_force_m_s2[i] * 1e-3) * 1.2e-7) << i;
  }
  // Covariance: 6-bit length 6 (no tail array optimisation on CAN FD), then 6 float16.
  EXPECT_EQ(f.data[47] >> 2, 6);
  for (std::size_t i = 0; i < 6; ++i) {
    const auto bits = static_cast<std::uint16_t>(dsdl_read_unsigned(f.data.data(), 63, 382 + 16 * i, 16));
    EXPECT_EQ(bits, float16_bits_from_float(static_cast<float>(datasheet_covariance().diagonal[i]))) << i;
  }
}

TEST(RawImuEncoder, PayloadOfTheStandardDefinitionFitsOneFrame) {
  // 376 fixed bits (uint56 + float32 + 2 x (float16[3] + float32[3])), then 6 + 16 n.
  EXPECT_EQ(56U + 32U + 2U * (3U * 16U + 3U * 32U), kRawImuFixedPayloadBits);
  const std::size_t bits = kRawImuFixedPayloadBits + kRawImuCovarianceLengthBits + 16U * kRawImuSentCovarianceCount;
  EXPECT_EQ((bits + 7U) / 8U, 60U);
  EXPECT_LT((bits + 7U) / 8U, kRawImuFrameLength);
  EXPECT_TRUE(is_valid_fd_length(kRawImuFrameLength));
  EXPECT_FALSE((bits + 7U) / 8U + 1U <= 48U);  // 48 bytes would not hold payload + tail
}

TEST(RawImuEncoder, InvalidValuesAreNanAndReported) {
  ImuSample<double> s = sample_imu();
  s.gyro_rad_s[1] = kNan;
  s.specific_force_m_s2[2] = 250.0;  // beyond the 200 m/s^2 limit
  RawImuEncodeReport r;
  CanAnyFrame f;
  ASSERT_TRUE(encode_raw_imu(s, 1, 0.001, datasheet_covariance(), 0, kPlantNodeId, f, &r));
  EXPECT_EQ(r.invalid_field_mask, (1U << 1) | (1U << 5));
  EXPECT_TRUE(std::isnan(float_from_float16_bits(wire_u16(f, 13))));
  EXPECT_TRUE(std::isnan(wire_f32(f, 21)));
  EXPECT_TRUE(std::isnan(float_from_float16_bits(wire_u16(f, 33))));
  s = sample_imu();
  s.valid = false;
  ASSERT_TRUE(encode_raw_imu(s, 1, 0.001, datasheet_covariance(), 0, kPlantNodeId, f, &r));
  EXPECT_TRUE(r.invalid_sample);
  EXPECT_EQ(r.invalid_field_mask, 0x3F);
}

TEST(RawImuEncoder, InvalidNodeWritesNothing) {
  CanAnyFrame f;
  f.length = 3;
  RawImuEncodeReport r;
  EXPECT_FALSE(encode_raw_imu(sample_imu(), 1, 0.001, datasheet_covariance(), 0, 0, f, &r));
  EXPECT_TRUE(r.invalid_node_id);
  EXPECT_EQ(f.length, 3);
}

// --- Round trip ---------------------------------------------------------------------

// The estimator gets integral / interval: float32(sample) for most samples, and never more
// than 1 float32 ulp from it (float32(sample) is what the in-process run feeds it).
TEST(RawImuRoundTrip, FloatPathIsTheSampleCastToFloat) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> rate(-34.0, 34.0);
  std::uniform_real_distribution<double> accel(-150.0, 150.0);
  RawImuReceiver rx;
  std::size_t exact = 0, values = 0;
  for (std::uint64_t k = 0; k < 20000; ++k) {
    ImuSample<double> s;
    for (std::size_t i = 0; i < 3; ++i) {
      s.gyro_rad_s[i] = k % 2 ? rate(rng) : rate(rng) * 1e-3;
      s.specific_force_m_s2[i] = accel(rng);
    }
    s.valid = true;
    ASSERT_TRUE(rx.accept(imu_frame(s, 1000 * k, static_cast<std::uint8_t>(k % 32)), 1000 * k));
    const ImuSample<float>& got = rx.latest_sample();
    EXPECT_TRUE(got.valid);
    for (std::size_t i = 0; i < 6; ++i) {
      const float want = static_cast<float>(i < 3 ? s.gyro_rad_s[i] : s.specific_force_m_s2[i - 3]);
      const float have = i < 3 ? got.gyro_rad_s[i] : got.specific_force_m_s2[i - 3];
      const float ulp = std::nextafter(std::fabs(want), std::numeric_limits<float>::infinity()) - std::fabs(want);
      EXPECT_LE(std::fabs(have - want), ulp) << k << " " << i;
      exact += have == want;
      ++values;
    }
  }
  EXPECT_EQ(rx.counters().accepted, 20000U);
  EXPECT_GE(static_cast<double>(exact), 0.95 * static_cast<double>(values));
  std::printf("RawIMU float path: %zu of %zu values exactly float32(sample)\n", exact, values);
}

TEST(RawImuRoundTrip, WithoutIntegralsTheFloat16ValuesAreUsed) {
  RawImuReceiver rx;
  ASSERT_TRUE(rx.accept(imu_frame(sample_imu(), 1, 0, 0.0), 1));
  EXPECT_EQ(rx.counters().from_float16, 1U);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(rx.latest_sample().gyro_rad_s[i],
              float_from_float16_bits(float16_bits_from_float(static_cast<float>(sample_imu().gyro_rad_s[i]))));
    EXPECT_EQ(rx.latest_sample().specific_force_m_s2[i],
              float_from_float16_bits(float16_bits_from_float(static_cast<float>(sample_imu().specific_force_m_s2[i]))));
  }
}

// --- Receiver rejections ------------------------------------------------------------

class ImuReceiver : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_TRUE(rx_.accept(imu_frame(sample_imu(), kGoodTime_us, 10), t_us_));
    good_ = rx_.latest_sample();
  }
  static CanAnyFrame next() { return imu_frame(sample_imu(), kGoodTime_us + kTick_us, 11); }
  void expect_one(std::uint32_t RawImuReceiverCounters::*counter) const {
    EXPECT_EQ(rx_.counters().*counter, 1U);
    EXPECT_EQ(rx_.counters().rejected(), 1U);
    EXPECT_EQ(rx_.counters().accepted, 1U);
    EXPECT_EQ(rx_.latest_timestamp_us(), kGoodTime_us);
    EXPECT_EQ(rx_.latest_transfer_id(), 10);
    for (std::size_t i = 0; i < 3; ++i) {
      EXPECT_EQ(std::bit_cast<std::uint32_t>(rx_.latest_sample().gyro_rad_s[i]), std::bit_cast<std::uint32_t>(good_.gyro_rad_s[i]));
      EXPECT_EQ(std::bit_cast<std::uint32_t>(rx_.latest_sample().specific_force_m_s2[i]),
                std::bit_cast<std::uint32_t>(good_.specific_force_m_s2[i]));
    }
  }
  ImuSample<float> good_{};
  static constexpr std::uint64_t kGoodTime_us = 5'000'000;
  RawImuReceiver rx_;
  std::uint64_t t_us_ = 1'000'000;
};

TEST_F(ImuReceiver, AcceptsTheNext) {
  EXPECT_TRUE(rx_.accept(next(), t_us_ + kTick_us));
  EXPECT_EQ(rx_.latest_timestamp_us(), kGoodTime_us + kTick_us);
  EXPECT_FALSE(rx_.latest_is_repeat());
}
TEST_F(ImuReceiver, NotExtended) {
  CanAnyFrame f = next();
  f.extended = false;
  EXPECT_FALSE(rx_.accept(f, t_us_ + kTick_us));
  expect_one(&RawImuReceiverCounters::not_extended);
}
TEST_F(ImuReceiver, UnknownIdTheVehicleState) {
  CanAnyFrame f;
  ASSERT_TRUE(encode_vehicle_state_fd(VehicleState<double>{}, 1, 11, kPlantNodeId, f));
  EXPECT_FALSE(rx_.accept(f, t_us_ + kTick_us));
  expect_one(&RawImuReceiverCounters::unknown_id);
}
TEST_F(ImuReceiver, WrongSourceNode) {
  EXPECT_FALSE(rx_.accept(imu_frame(sample_imu(), kGoodTime_us + kTick_us, 11, 0.001, 21), t_us_ + kTick_us));
  expect_one(&RawImuReceiverCounters::wrong_source_node);
}
TEST_F(ImuReceiver, NotFd) {
  CanAnyFrame f = next();
  f.fd = false;
  f.length = 8;
  EXPECT_FALSE(rx_.accept(f, t_us_ + kTick_us));
  expect_one(&RawImuReceiverCounters::not_fd);
}
TEST_F(ImuReceiver, EveryOtherLengthIsWrong) {
  std::uint32_t n = 0;
  for (int len : {0, 8, 12, 16, 20, 24, 32, 48}) {
    CanAnyFrame f = next();
    f.length = static_cast<std::uint8_t>(len);
    EXPECT_FALSE(rx_.accept(f, t_us_ + kTick_us));
    EXPECT_EQ(rx_.counters().wrong_length, ++n);
  }
  EXPECT_EQ(rx_.counters().rejected(), n);
}
TEST_F(ImuReceiver, NotSingleFrame) {
  CanAnyFrame f = next();
  f.data[63] = encode_tail_byte(TailByte{true, false, false, 11});
  EXPECT_FALSE(rx_.accept(f, t_us_ + kTick_us));
  expect_one(&RawImuReceiverCounters::not_single_frame);
}
TEST_F(ImuReceiver, DuplicateAndStaleTransferId) {
  EXPECT_FALSE(rx_.accept(imu_frame(sample_imu(), kGoodTime_us + kTick_us, 10), t_us_ + kTick_us));
  expect_one(&RawImuReceiverCounters::duplicate_transfer_id);
  EXPECT_FALSE(rx_.accept(imu_frame(sample_imu(), kGoodTime_us + kTick_us, 9), t_us_ + kTick_us));
  EXPECT_EQ(rx_.counters().stale_transfer_id, 1U);
}
TEST_F(ImuReceiver, CovarianceCountNotZeroOneOrSix) {
  for (std::uint32_t count : {2U, 3U, 7U, 36U, 63U}) {
    CanAnyFrame f = next();
    dsdl_write_unsigned(f.data.data(), 63, 376, count, 6);
    EXPECT_FALSE(rx_.accept(f, t_us_ + kTick_us)) << count;
  }
  EXPECT_EQ(rx_.counters().bad_covariance, 5U);
  EXPECT_EQ(rx_.counters().rejected(), 5U);
  for (std::uint32_t count : {0U, 1U}) {
    CanAnyFrame f = imu_frame(sample_imu(), kGoodTime_us + kTick_us * (2 + count), static_cast<std::uint8_t>(12 + count));
    dsdl_write_unsigned(f.data.data(), 63, 376, count, 6);
    EXPECT_TRUE(rx_.accept(f, t_us_ + kTick_us)) << count;
  }
}
TEST_F(ImuReceiver, NegativeOrNanCovarianceEntry) {
  CanAnyFrame f = next();
  dsdl_write_unsigned(f.data.data(), 63, 382 + 16 * 4, float16_bits_from_float(-1.0F), 16);
  EXPECT_FALSE(rx_.accept(f, t_us_ + kTick_us));
  expect_one(&RawImuReceiverCounters::bad_covariance);
}
TEST_F(ImuReceiver, NanValueIsInvalidAndItsTimeIsReported) {
  ImuSample<double> s = sample_imu();
  s.specific_force_m_s2[0] = kNan;
  EXPECT_FALSE(rx_.accept(imu_frame(s, kGoodTime_us + kTick_us, 11), t_us_ + kTick_us));
  expect_one(&RawImuReceiverCounters::invalid_value);
  EXPECT_TRUE(rx_.latest_invalid_sample().present);
  EXPECT_EQ(rx_.latest_invalid_sample().timestamp_us, kGoodTime_us + kTick_us);
  EXPECT_EQ(rx_.latest_invalid_sample().transfer_id, 11);
  EXPECT_TRUE(rx_.accept(imu_frame(sample_imu(), kGoodTime_us + 2 * kTick_us, 12), t_us_ + 2 * kTick_us));
  EXPECT_FALSE(rx_.latest_invalid_sample().present);
}
TEST_F(ImuReceiver, IntegralBeyondTheLimitOrIntervalNanIsInvalid) {
  CanAnyFrame f = next();
  dsdl_write_unsigned(f.data.data(), 63, 136, std::bit_cast<std::uint32_t>(0.041F), 32);  // 41 rad/s
  EXPECT_FALSE(rx_.accept(f, t_us_ + kTick_us));
  f = next();
  dsdl_write_unsigned(f.data.data(), 63, 56, std::bit_cast<std::uint32_t>(std::numeric_limits<float>::quiet_NaN()), 32);
  EXPECT_FALSE(rx_.accept(f, t_us_ + kTick_us));
  f = next();
  dsdl_write_unsigned(f.data.data(), 63, 56, std::bit_cast<std::uint32_t>(0.5F), 32);  // longer than 0.1 s
  EXPECT_FALSE(rx_.accept(f, t_us_ + kTick_us));
  f = next();
  dsdl_write_unsigned(f.data.data(), 63, 88, 0x7C00U, 16);  // float16 +inf in the latest gyro x
  EXPECT_FALSE(rx_.accept(f, t_us_ + kTick_us));
  EXPECT_EQ(rx_.counters().invalid_value, 4U);
  EXPECT_EQ(rx_.counters().rejected(), 4U);
}
TEST_F(ImuReceiver, TimestampBackwardsInTheWindowThenTakenAfterIt) {
  EXPECT_FALSE(rx_.accept(imu_frame(sample_imu(), kGoodTime_us - kTick_us, 11), t_us_ + kTick_us));
  expect_one(&RawImuReceiverCounters::sample_time_backwards);
  EXPECT_TRUE(rx_.accept(imu_frame(sample_imu(), 7, 12), t_us_ + 16'000));
}
TEST_F(ImuReceiver, RepeatedSampleIsAcceptedAndFlagged) {
  EXPECT_TRUE(rx_.accept(imu_frame(sample_imu(), kGoodTime_us, 11), t_us_ + kTick_us));
  EXPECT_TRUE(rx_.latest_is_repeat());
  EXPECT_EQ(rx_.counters().repeated_samples, 1U);
}

TEST(ImuReceiverDamage, EveryFrameIsCountedExactlyOnce) {
  std::mt19937 rng(11);
  RawImuReceiver rx;
  std::uint32_t frames = 0;
  for (std::uint64_t k = 0; k < 20000; ++k) {
    CanAnyFrame f = imu_frame(sample_imu(), 1000 * k, static_cast<std::uint8_t>(k % 32));
    switch (rng() % 4) {
      case 0: f.data[rng() % 64] ^= static_cast<std::uint8_t>(1U << (rng() % 8)); break;
      case 1: f.length = static_cast<std::uint8_t>(rng() % 65); break;
      case 2: f.id ^= 1U << (rng() % 29); break;
      default: break;
    }
    rx.accept(f, 1000 * k);
    ++frames;
  }
  EXPECT_EQ(rx.counters().accepted + rx.counters().rejected(), frames);
  EXPECT_GT(rx.counters().accepted, 0U);
}

}  // namespace
}  // namespace fc::protocol
