// ppcfc.FlightCommand on the bus: a hand-computed frame, round trips of every kind and
// reference, each reason the receiver refuses a frame (counted), and a command from a
// frame to the mode machine.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "firmware/app/flight_command_from_bus.hpp"
#include "tests/unit/flight_mode_test_support.hpp"

namespace fc::app {
namespace {

using protocol::CanFrame;
using protocol::FlightCommandDecodeStatus;
using protocol::FlightCommandMessage;
using protocol::FlightCommandReceiver;
using protocol::kFlightControllerNodeId;
using protocol::kGroundStationNodeId;

FlightCommandMessage message(std::uint8_t kind, std::uint8_t reference = 0, std::array<std::int16_t, 3> p = {}) {
  FlightCommandMessage m;
  m.target_node_id = kFlightControllerNodeId;
  m.kind = kind;
  m.reference = reference;
  m.position_code = p;
  return m;
}

CanFrame frame(const FlightCommandMessage& m, std::uint8_t transfer_id = 0) {
  return protocol::encode_flight_command(m, transfer_id, kGroundStationNodeId);
}

TEST(FlightCommandBus, HandComputedFrame) {
  // target 10 = 0001010, kind 6 = 0110, reference 0 = 000, then int14 256 (low byte 00000000,
  // high 6 bits 000001), -256 = 0x3F00 (00000000, 111111), 1 (00000001, 000000):
  // 00010100 11000000 00000000 00010000 00001111 11000000 01000000; tail TID 3 = 0xC3.
  const CanFrame f = frame(message(6, 0, {256, -256, 1}), 3);
  EXPECT_TRUE(f.extended);
  EXPECT_EQ(f.id, (20U << 24) | (20402U << 8) | kGroundStationNodeId);
  EXPECT_EQ(f.dlc, 8);
  const std::array<std::uint8_t, 8> expected{0x14, 0xC0, 0x00, 0x10, 0x0F, 0xC0, 0x40, 0xC3};
  EXPECT_EQ(f.data, expected);
}

TEST(FlightCommandBus, EveryKindAndReferenceRoundTrips) {
  FlightCommandReceiver rx(kFlightControllerNodeId, kGroundStationNodeId);
  std::uint8_t tid = 0;
  std::uint64_t t_us = 0;
  for (std::uint8_t kind = 0; kind < protocol::kFlightCommandKindCount; ++kind) {
    for (std::uint8_t ref = 0; ref < protocol::kFlightCommandReferenceCount; ++ref) {
      const FlightCommandMessage sent = message(kind, ref, {8191, -8191, static_cast<std::int16_t>(kind * 100 - 300)});
      FlightCommandMessage got;
      ASSERT_TRUE(rx.accept(frame(sent, tid), t_us, got)) << int(kind) << " " << int(ref);
      EXPECT_EQ(got.kind, kind);
      EXPECT_EQ(got.reference, ref);
      EXPECT_EQ(got.target_node_id, kFlightControllerNodeId);
      EXPECT_EQ(got.position_code, sent.position_code);
      tid = static_cast<std::uint8_t>((tid + 1U) & 31U);
      t_us += 100'000;
    }
  }
  EXPECT_EQ(rx.count(FlightCommandDecodeStatus::kOk), 50U);  // 10 kinds x 5 references
}

TEST(FlightCommandBus, EachRefusalHasItsReasonAndCount) {
  FlightCommandReceiver rx(kFlightControllerNodeId, kGroundStationNodeId);
  FlightCommandMessage out;
  std::uint64_t t_us = 0;
  const auto refuse = [&](const CanFrame& f, FlightCommandDecodeStatus why) {
    t_us += 3'000'000;  // beyond the transfer-ID timeout: never a retransmission here
    const std::uint32_t before = rx.count(why);
    EXPECT_FALSE(rx.accept(f, t_us, out)) << int(why);
    EXPECT_EQ(rx.last_status(), why);
    EXPECT_EQ(rx.count(why), before + 1U);
  };
  const CanFrame good = frame(message(1));
  CanFrame f = good;
  f.extended = false;
  refuse(f, FlightCommandDecodeStatus::kNotExtended);
  f = good;
  f.id = protocol::make_message_id(20, protocol::kVehicleStateDataTypeId, kGroundStationNodeId);
  refuse(f, FlightCommandDecodeStatus::kUnknownId);
  f = good;
  f.id |= 1U << 7;  // a service frame
  refuse(f, FlightCommandDecodeStatus::kUnknownId);
  f = protocol::encode_flight_command(message(1), 0, 77);  // an unknown node
  refuse(f, FlightCommandDecodeStatus::kUnknownSourceNode);
  f = good;
  f.dlc = 7;
  refuse(f, FlightCommandDecodeStatus::kWrongDlc);
  f = good;
  f.data[7] = protocol::encode_tail_byte({true, false, false, 0});  // first frame of a multi-frame transfer
  refuse(f, FlightCommandDecodeStatus::kNotSingleFrame);
  f = good;
  f.data[7] = protocol::encode_tail_byte({true, true, true, 0});
  refuse(f, FlightCommandDecodeStatus::kNotSingleFrame);
  FlightCommandMessage other = message(1);
  other.target_node_id = 11;
  refuse(frame(other), FlightCommandDecodeStatus::kNotForThisNode);
  refuse(frame(message(10)), FlightCommandDecodeStatus::kUnknownKind);
  refuse(frame(message(15)), FlightCommandDecodeStatus::kUnknownKind);
  refuse(frame(message(7, 5)), FlightCommandDecodeStatus::kUnknownReference);
  refuse(frame(message(6, 0, {0, -8192, 0})), FlightCommandDecodeStatus::kInvalidPosition);
  // The same transfer ID within 2 s is a retransmission; after it, a new command.
  t_us += 3'000'000;
  ASSERT_TRUE(rx.accept(frame(message(5), 9), t_us, out));
  EXPECT_FALSE(rx.accept(frame(message(5), 9), t_us + 1'999'999, out));
  EXPECT_EQ(rx.last_status(), FlightCommandDecodeStatus::kRetransmission);
  EXPECT_TRUE(rx.accept(frame(message(5), 9), t_us + 2'000'000, out));
  EXPECT_TRUE(rx.accept(frame(message(5), 10), t_us + 2'000'001, out));
}

template <typename T>
class FlightCommandCodes : public ::testing::Test {};
using Scalars = ::testing::Types<float, double>;
TYPED_TEST_SUITE(FlightCommandCodes, Scalars);

TYPED_TEST(FlightCommandCodes, MetresOnTheFourMillimetreGridAndUnrepresentableTargetsRefused) {
  using T = TypeParam;
  FlightCommand<T> go = mode_test::go_to(Vec3<T>(T(1.2345), T(-31.99), T(-2.0)));
  FlightCommandMessage m = to_flight_command_message(go, kFlightControllerNodeId);
  FlightCommand<T> back = to_flight_command<T>(m);
  EXPECT_EQ(back.kind, CommandKind::kGoTo);
  EXPECT_LE((back.position_m - go.position_m).cwiseAbs().maxCoeff(), T(0.5 / 256.0) + T(1e-6));
  // A takeoff's height rides in z.
  m = to_flight_command_message(mode_test::takeoff_to(T(1.5)), kFlightControllerNodeId);
  EXPECT_EQ(m.position_code[2], -384);
  EXPECT_EQ(to_flight_command<T>(m).height_m, T(1.5));
  // NaN and beyond +-31.996 m: the invalid code, which the receiver refuses.
  FlightCommandReceiver rx(kFlightControllerNodeId, kGroundStationNodeId);
  FlightCommandMessage out;
  for (const T bad : {std::numeric_limits<T>::quiet_NaN(), T(32.5), T(-40), std::numeric_limits<T>::infinity()}) {
    m = to_flight_command_message(mode_test::go_to(Vec3<T>(T(0), bad, T(0))), kFlightControllerNodeId);
    EXPECT_EQ(m.position_code[1], protocol::kFlightCommandPositionInvalidCode) << bad;
    EXPECT_FALSE(rx.accept(frame(m), 0, out));
    EXPECT_EQ(rx.last_status(), FlightCommandDecodeStatus::kInvalidPosition);
  }
}

TYPED_TEST(FlightCommandCodes, AFrameArmsTheMachineAndAKillFrameStopsIt) {
  using T = TypeParam;
  mode_test::Harness<T> h;
  FlightCommandReceiver rx(kFlightControllerNodeId, kGroundStationNodeId);
  FlightCommandMessage got;
  ASSERT_TRUE(rx.accept(frame(message(1), 0), h.now_us, got));
  EXPECT_EQ(h.tick(to_flight_command<T>(got)).command_result, CommandResult::kAccepted);
  ASSERT_TRUE(rx.accept(frame(to_flight_command_message(mode_test::takeoff_to(T(1)), kFlightControllerNodeId), 1),
                        h.now_us, got));
  EXPECT_EQ(h.tick(to_flight_command<T>(got)).mode, FlightMode::kTakeoff);
  h.run_for(1.0);
  ASSERT_TRUE(rx.accept(frame(message(3), 2), h.now_us, got));
  const FlightModeOutput<T> out = h.tick(to_flight_command<T>(got));
  EXPECT_EQ(out.mode, FlightMode::kDisarmed);
  EXPECT_EQ(out.drive, RotorDrive::kStopped);
}


}  // namespace
}  // namespace fc::app
