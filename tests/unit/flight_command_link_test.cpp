// The command link shared by fc_node and the flight image (firmware/app/flight_command_link.hpp):
// one command per tick in the order sent, a kill first and alone, heartbeats refreshing the
// link at the tick's clock, a full queue keeping the oldest, refused frames counted.
#include <gtest/gtest.h>

#include "firmware/app/flight_command_link.hpp"
#include "firmware/protocol/node_status.hpp"

namespace fc::app {
namespace {

using protocol::CanFrame;

CanFrame command_frame(CommandKind kind, std::uint8_t transfer_id, std::uint8_t target = protocol::kFlightControllerNodeId) {
  protocol::FlightCommandMessage m;
  m.target_node_id = target;
  m.kind = static_cast<std::uint8_t>(kind);
  if (kind == CommandKind::kTakeoff) m.position_code[2] = -256;  // 1 m up
  return protocol::encode_flight_command(m, transfer_id, protocol::kGroundStationNodeId);
}

TEST(FlightCommandLink, OneCommandPerTickInTheOrderSent) {
  FlightCommandLink<float> link;
  EXPECT_FALSE(link.has_link());
  EXPECT_TRUE(link.offer_frame(command_frame(CommandKind::kArm, 0), 10));
  EXPECT_TRUE(link.offer_frame(command_frame(CommandKind::kTakeoff, 1), 11));
  const auto first = link.take(1000);
  EXPECT_EQ(first.command.kind, CommandKind::kArm);
  EXPECT_EQ(first.received_us, 10U);
  EXPECT_TRUE(link.has_link());
  EXPECT_EQ(link.link_time_us(), 1000U);
  const auto second = link.take(2000);
  EXPECT_EQ(second.command.kind, CommandKind::kTakeoff);
  EXPECT_FLOAT_EQ(second.command.height_m, 1.0F);
  EXPECT_EQ(link.take(3000).command.kind, CommandKind::kNone);
  EXPECT_EQ(link.link_time_us(), 2000U);  // nothing taken at 3000: the link ages
}

TEST(FlightCommandLink, AKillClearsTheQueueAndGoesFirst) {
  FlightCommandLink<float> link;
  link.offer_frame(command_frame(CommandKind::kArm, 0), 0);
  link.offer_frame(command_frame(CommandKind::kTakeoff, 1), 0);
  link.offer_frame(command_frame(CommandKind::kKill, 2), 0);
  EXPECT_EQ(link.take(1000).command.kind, CommandKind::kKill);
  EXPECT_FALSE(link.has_pending_command());
}

TEST(FlightCommandLink, HeartbeatsRefreshTheLinkOnlyAndCommandsAfterThemAreTaken) {
  FlightCommandLink<float> link;
  link.offer_frame(command_frame(CommandKind::kNone, 0), 0);
  link.offer_frame(command_frame(CommandKind::kNone, 1), 0);
  EXPECT_EQ(link.take(5000).command.kind, CommandKind::kNone);
  EXPECT_EQ(link.heartbeats(), 2U);
  EXPECT_EQ(link.link_time_us(), 5000U);
  link.offer_frame(command_frame(CommandKind::kNone, 2), 0);
  link.offer_frame(command_frame(CommandKind::kLand, 3), 0);
  EXPECT_EQ(link.take(6000).command.kind, CommandKind::kLand);
  EXPECT_EQ(link.heartbeats(), 3U);
}

TEST(FlightCommandLink, AFullQueueKeepsTheOldestAndCountsTheOverflow) {
  FlightCommandLink<float> link;
  for (std::uint8_t i = 0; i < FlightCommandLink<float>::kQueueCapacity + 2; ++i) {
    link.offer_frame(command_frame(i == 0 ? CommandKind::kArm : CommandKind::kHold, i), 0);
  }
  EXPECT_EQ(link.queue_overflows(), 2U);
  EXPECT_EQ(link.take(1000).command.kind, CommandKind::kArm);
}

TEST(FlightCommandLink, RefusedFramesAreCountedAndOtherTypesAreNotOurs) {
  FlightCommandLink<float> link;
  EXPECT_TRUE(link.offer_frame(command_frame(CommandKind::kArm, 0, 42), 0));  // for another node
  EXPECT_EQ(link.receiver().count(protocol::FlightCommandDecodeStatus::kNotForThisNode), 1U);
  EXPECT_TRUE(link.offer_frame(command_frame(CommandKind::kArm, 1), 0));
  EXPECT_TRUE(link.offer_frame(command_frame(CommandKind::kArm, 1), 1));  // the same transfer again
  EXPECT_EQ(link.receiver().count(protocol::FlightCommandDecodeStatus::kRetransmission), 1U);
  const CanFrame status = protocol::encode_node_status(protocol::NodeStatusMessage{}, 0, protocol::kGroundStationNodeId);
  EXPECT_FALSE(link.offer_frame(status, 0));
  EXPECT_EQ(link.take(1000).command.kind, CommandKind::kArm);
  EXPECT_FALSE(link.has_pending_command());
}

}  // namespace
}  // namespace fc::app
