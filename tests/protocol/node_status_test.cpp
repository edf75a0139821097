// uavcan.protocol.NodeStatus as the DroneCAN specification lays it out (uint32 uptime_sec,
// uint2 health, uint3 mode, uint3 sub_mode, uint16 vendor code, DSDL v0 bit order: integers
// as little-endian bytes, a field shorter than a byte in its high bits).
#include <gtest/gtest.h>

#include "firmware/protocol/node_status.hpp"

namespace fc::protocol {
namespace {

TEST(NodeStatus, BytesAreTheSpecificationsLayout) {
  NodeStatusMessage m;
  m.uptime_s = 0x01020304U;
  m.health = NodeHealth::kError;           // 2 = 0b10
  m.mode = NodeMode::kMaintenance;         // 2 = 0b010
  m.sub_mode = 5;                          // 0b101
  m.vendor_specific_status_code = 0x1234;
  const CanFrame f = encode_node_status(m, 7, kFlightControllerNodeId);
  EXPECT_EQ(f.id, (24U << 24) | (341U << 8) | 10U);
  ASSERT_EQ(f.dlc, 8);
  EXPECT_EQ(f.data[0], 0x04);
  EXPECT_EQ(f.data[1], 0x03);
  EXPECT_EQ(f.data[2], 0x02);
  EXPECT_EQ(f.data[3], 0x01);
  EXPECT_EQ(f.data[4], 0b10010101);  // health 10, mode 010, sub_mode 101
  EXPECT_EQ(f.data[5], 0x34);
  EXPECT_EQ(f.data[6], 0x12);
  EXPECT_EQ(f.data[7], 0xC0 | 7);  // start, end, toggle 0, transfer ID 7
  NodeStatusMessage back;
  std::uint8_t from = 0;
  ASSERT_TRUE(decode_node_status(f, 0, back, &from));
  EXPECT_EQ(from, kFlightControllerNodeId);
  EXPECT_EQ(back.uptime_s, m.uptime_s);
  EXPECT_EQ(back.health, m.health);
  EXPECT_EQ(back.mode, m.mode);
  EXPECT_EQ(back.sub_mode, m.sub_mode);
  EXPECT_EQ(back.vendor_specific_status_code, m.vendor_specific_status_code);
}

TEST(NodeStatus, RefusesWhatIsNotANodeStatusOfTheNodeAsked) {
  const CanFrame f = encode_node_status(NodeStatusMessage{}, 0, kFlightControllerNodeId);
  NodeStatusMessage m;
  EXPECT_FALSE(decode_node_status(f, kPlantNodeId, m));  // another node
  CanFrame short_frame = f;
  short_frame.dlc = 7;
  EXPECT_FALSE(decode_node_status(short_frame, 0, m));
  CanFrame not_single = f;
  not_single.data[7] = 0x80;  // start without end
  EXPECT_FALSE(decode_node_status(not_single, 0, m));
  CanFrame other_type = f;
  other_type.id = make_message_id(24, 342, kFlightControllerNodeId);
  EXPECT_FALSE(decode_node_status(other_type, 0, m));
}

}  // namespace
}  // namespace fc::protocol
