// RawCommand: a hand-computed frame, the rotor-speed mapping and its quantisation bound,
// NaN and out-of-range commands, and every reason the plant's decoder rejects a frame.
#include "firmware/protocol/raw_command.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <limits>

#include "firmware/protocol/tail_byte.hpp"

namespace fc::protocol {
namespace {

constexpr RawCommandScaling kScaling{500.0F};

RotorCommand<float> speeds(float a, float b, float c, float d) {
  RotorCommand<float> cmd;
  cmd.rotor_speed_rad_s = {a, b, c, d};
  return cmd;
}

TEST(RawCommand, HandComputedFrame) {
  // Codes 8191, 0, 1000, 1 as int14 in DSDL order (low byte MSB first, then the 6 high bits):
  //   8191 = 0x1FFF: 11111111 011111      0: 00000000 000000
  //   1000 = 0x3E8:  11101000 000011      1: 00000001 000000
  // 56-bit stream cut in bytes: FF 7C 00 0E 80 C0 40; tail: start|end, toggle 0, TID 5 = 0xC5.
  const CanFrame f = make_raw_command_frame({8191, 0, 1000, 1}, 5, kFlightControllerNodeId);
  EXPECT_TRUE(f.extended);
  EXPECT_EQ(f.id, 0x0804060AU);
  EXPECT_EQ(f.dlc, 8);
  const std::array<std::uint8_t, 8> expected{0xFF, 0x7C, 0x00, 0x0E, 0x80, 0xC0, 0x40, 0xC5};
  EXPECT_EQ(f.data, expected);
}

TEST(RawCommand, TailArrayOptimisationMakesFourCommandsExactlySevenBytes) {
  // No length prefix: 4 x 14 = 56 bits; a receiver infers floor(56 / 14) = 4 commands.
  EXPECT_EQ(kRotorCount * kRawCommandBits, 56U);
  EXPECT_EQ(kRawCommandDlc - 1U, 56U / 8U);
  EXPECT_EQ((8U * (kRawCommandDlc - 1U)) / kRawCommandBits, kRotorCount);
}

TEST(RawCommand, LinearMappingOfRotorSpeed) {
  const float w1000 = 1000.0F * 500.0F / 8191.0F;
  const auto codes = rotor_speeds_to_raw_command(speeds(500.0F, 0.0F, w1000, 500.0F / 8191.0F), kScaling);
  EXPECT_EQ(codes[0], 8191);
  EXPECT_EQ(codes[1], 0);
  EXPECT_EQ(codes[2], 1000);
  EXPECT_EQ(codes[3], 1);
  RawCommandEncodeFlags flags;
  const CanFrame f = encode_raw_command(speeds(500.0F, 0.0F, w1000, 500.0F / 8191.0F), kScaling, 5,
                                        kFlightControllerNodeId, &flags);
  EXPECT_EQ(f.data, make_raw_command_frame({8191, 0, 1000, 1}, 5, kFlightControllerNodeId).data);
  EXPECT_EQ(flags.nan_count, 0);
  EXPECT_EQ(flags.clamped_count, 0);
}

TEST(RawCommand, RoundTripWithinHalfAStep) {
  const double step_rad_s = 500.0 / 8191.0;
  double worst = 0.0;
  for (int i = 0; i <= 5000; ++i) {
    const float w = 500.0F * static_cast<float>(i) / 5000.0F;
    const CanFrame f =
        encode_raw_command(speeds(w, 500.0F - w, 0.5F * w, 250.0F), kScaling, 0, kFlightControllerNodeId);
    const RawCommandDecodeResult r = decode_raw_command(f, kScaling);
    ASSERT_TRUE(r.ok());
    const std::array<float, 4> sent{w, 500.0F - w, 0.5F * w, 250.0F};
    for (std::size_t k = 0; k < 4; ++k) {
      worst = std::fmax(worst, std::fabs(r.command.rotor_speed_rad_s[k] - static_cast<double>(sent[k])));
    }
  }
  EXPECT_LE(worst, 0.5 * step_rad_s * (1.0 + 1e-4));  // 0.0305 rad/s at 500 rad/s full scale
  EXPECT_GT(worst, 0.4 * step_rad_s);                 // and the bound is not loose
}

TEST(RawCommand, NanIsSentAsStopAndReported) {
  RawCommandEncodeFlags flags;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const CanFrame f = encode_raw_command(speeds(nan, 100.0F, nan, 200.0F), kScaling, 1, kFlightControllerNodeId, &flags);
  EXPECT_EQ(flags.nan_count, 2);
  EXPECT_EQ(flags.clamped_count, 0);
  const RawCommandDecodeResult r = decode_raw_command(f, kScaling);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r.raw[0], 0);
  EXPECT_EQ(r.raw[2], 0);
  EXPECT_NEAR(r.command.rotor_speed_rad_s[1], 100.0, 0.031);
}

TEST(RawCommand, OutOfRangeIsClampedAndReported) {
  const float inf = std::numeric_limits<float>::infinity();
  RawCommandEncodeFlags flags;
  const auto codes = rotor_speeds_to_raw_command(speeds(-5.0F, 600.0F, inf, -inf), kScaling, &flags);
  EXPECT_EQ(codes[0], 0);
  EXPECT_EQ(codes[1], 8191);
  EXPECT_EQ(codes[2], 8191);
  EXPECT_EQ(codes[3], 0);
  EXPECT_EQ(flags.clamped_count, 4);
  EXPECT_EQ(flags.nan_count, 0);
}

TEST(RawCommand, InvalidScalingStopsAllRotors) {
  for (float max : {0.0F, -1.0F, std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity()}) {
    RawCommandEncodeFlags flags;
    const auto codes =
        rotor_speeds_to_raw_command(speeds(100.0F, 200.0F, 300.0F, 400.0F), RawCommandScaling{max}, &flags);
    EXPECT_TRUE(flags.invalid_scaling);
    for (std::int16_t c : codes) EXPECT_EQ(c, 0);
  }
}

TEST(RawCommand, InvalidSourceNodeGivesNoFrame) {
  for (std::uint8_t node : {std::uint8_t{0}, std::uint8_t{128}}) {
    RawCommandEncodeFlags flags;
    const CanFrame f = encode_raw_command(speeds(1.0F, 1.0F, 1.0F, 1.0F), kScaling, 0, node, &flags);
    EXPECT_TRUE(flags.invalid_node_id);
    EXPECT_EQ(f.dlc, 0);
  }
}

TEST(RawCommand, TransferIdIsTakenModulo32) {
  const CanFrame f = make_raw_command_frame({0, 0, 0, 0}, 37, kFlightControllerNodeId);
  EXPECT_EQ(decode_tail_byte(f.data[7]).transfer_id, 5);
}

// --- Plant-side decoder: one test per reason ----------------------------------------

CanFrame good_frame() { return make_raw_command_frame({100, 200, 300, 400}, 3, kFlightControllerNodeId); }

TEST(RawCommandDecode, AcceptsAGoodFrame) {
  const RawCommandDecodeResult r = decode_raw_command(good_frame(), kScaling);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r.transfer_id, 3);
  EXPECT_EQ(r.raw, (std::array<std::int16_t, 4>{100, 200, 300, 400}));
  EXPECT_NEAR(r.command.rotor_speed_rad_s[3], 400.0 * 500.0 / 8191.0, 1e-9);
}

TEST(RawCommandDecode, RejectsStandardFrame) {
  CanFrame f = good_frame();
  f.extended = false;
  EXPECT_EQ(decode_raw_command(f, kScaling).status, RawCommandDecodeStatus::kNotExtended);
}

TEST(RawCommandDecode, RejectsUnknownIds) {
  CanFrame f = good_frame();
  f.id = make_message_id(kRawCommandPriority, 1031, kFlightControllerNodeId);  // RPMCommand
  EXPECT_EQ(decode_raw_command(f, kScaling).status, RawCommandDecodeStatus::kUnknownId);
  f.id = good_frame().id | 0x80U;  // service frame
  EXPECT_EQ(decode_raw_command(f, kScaling).status, RawCommandDecodeStatus::kUnknownId);
  f.id = good_frame().id | 0x20000000U;  // not a 29-bit ID
  EXPECT_EQ(decode_raw_command(f, kScaling).status, RawCommandDecodeStatus::kUnknownId);
}

TEST(RawCommandDecode, RejectsOtherSourceNode) {
  const CanFrame f = make_raw_command_frame({1, 2, 3, 4}, 0, kFlightControllerNodeId + 1);
  EXPECT_EQ(decode_raw_command(f, kScaling).status, RawCommandDecodeStatus::kWrongSourceNode);
}

TEST(RawCommandDecode, RejectsWrongDlc) {
  for (std::uint8_t dlc : {std::uint8_t{0}, std::uint8_t{7}, std::uint8_t{9}, std::uint8_t{15}}) {
    CanFrame f = good_frame();
    f.dlc = dlc;
    const RawCommandDecodeResult r = decode_raw_command(f, kScaling);
    EXPECT_EQ(r.status, RawCommandDecodeStatus::kWrongDlc) << int{dlc};
    for (double w : r.command.rotor_speed_rad_s) EXPECT_EQ(w, 0.0);
  }
}

TEST(RawCommandDecode, RejectsTailOfAMultiFrameTransfer) {
  CanFrame f = good_frame();
  f.data[7] = encode_tail_byte(TailByte{true, false, false, 3});  // start without end
  EXPECT_EQ(decode_raw_command(f, kScaling).status, RawCommandDecodeStatus::kNotSingleFrame);
  f.data[7] = encode_tail_byte(TailByte{true, true, true, 3});  // toggle set
  EXPECT_EQ(decode_raw_command(f, kScaling).status, RawCommandDecodeStatus::kNotSingleFrame);
}

TEST(RawCommandDecode, NegativeMeansStopForOurRotors) {
  const CanFrame f = make_raw_command_frame({-8192, -1, 0, 8191}, 0, kFlightControllerNodeId);
  const RawCommandDecodeResult r = decode_raw_command(f, kScaling);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r.negative_count, 2);
  EXPECT_EQ(r.raw[0], -8192);
  EXPECT_EQ(r.command.rotor_speed_rad_s[0], 0.0);
  EXPECT_EQ(r.command.rotor_speed_rad_s[1], 0.0);
  EXPECT_DOUBLE_EQ(r.command.rotor_speed_rad_s[3], 500.0);
}

TEST(RawCommandDecode, RejectsInvalidScaling) {
  EXPECT_EQ(decode_raw_command(good_frame(), RawCommandScaling{0.0F}).status, RawCommandDecodeStatus::kInvalidScaling);
}

TEST(RawCommandDecode, CodesOutsideInt14AreClampedBeforeSending) {
  const CanFrame f = make_raw_command_frame({9000, -9000, 0, 0}, 0, kFlightControllerNodeId);
  const RawCommandDecodeResult r = decode_raw_command(f, kScaling);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r.raw[0], 8191);
  EXPECT_EQ(r.raw[1], -8192);
}

// A denormal scale passed positive_finite, made 8191 / max infinite and 0 x inf a NaN
// that was cast to an integer (undefined). It is an invalid scaling now: all four sent as 0.
TEST(RawCommand, DenormalScaleIsInvalidNotUndefined) {
  RawCommandScaling scaling{};
  scaling.max_rotor_speed_rad_s = 1e-36F;
  RotorCommand<float> cmd;
  cmd.rotor_speed_rad_s = {0.0F, 1e-37F, 100.0F, 5e-37F};
  RawCommandEncodeFlags flags;
  const std::array<std::int16_t, kRotorCount> codes = rotor_speeds_to_raw_command(cmd, scaling, &flags);
  EXPECT_TRUE(flags.invalid_scaling);
  for (std::int16_t c : codes) EXPECT_EQ(c, 0);
  scaling.max_rotor_speed_rad_s = 500.0F;
  const std::array<std::int16_t, kRotorCount> ok = rotor_speeds_to_raw_command(cmd, scaling, &flags);
  EXPECT_FALSE(flags.invalid_scaling);
  EXPECT_EQ(ok[2], 1638);  // 100 / 500 x 8191 = 1638.2
}

}  // namespace
}  // namespace fc::protocol
