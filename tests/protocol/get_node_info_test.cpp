// uavcan.protocol.GetNodeInfo: the service frame ID's fields, the response's multi-frame layout
// (transfer CRC first, 7 bytes per frame, toggles alternating), a round trip through the
// reassembler, and a corrupted byte or a lost frame refused.
#include <gtest/gtest.h>

#include <array>
#include <cstring>

#include "firmware/protocol/get_node_info.hpp"

namespace fc::protocol {
namespace {

NodeInfo sample() {
  NodeInfo n;
  n.status.uptime_s = 42;
  n.status.vendor_specific_status_code = 0x0123;
  n.software_major = 0;
  n.software_minor = 1;
  n.has_vcs_commit = true;
  n.vcs_commit = 0x34abcdefU;
  for (std::size_t i = 0; i < 16; ++i) n.unique_id[i] = static_cast<std::uint8_t>(0xA0 + i);
  const char* name = "org.ppcfc.fc_node";
  n.name_length = std::strlen(name);
  std::memcpy(n.name.data(), name, n.name_length);
  return n;
}

TEST(GetNodeInfo, ServiceIdFields) {
  // priority 30, service 1, request, to node 10, service bit, from node 100
  EXPECT_EQ(make_service_id(30, 1, true, 10, 100), (30U << 24) | (1U << 16) | (1U << 15) | (10U << 8) | (1U << 7) | 100U);
  const CanFrame req = encode_get_node_info_request(10, 5, 100);
  std::uint8_t who = 0, tid = 0;
  ASSERT_TRUE(is_get_node_info_request(req, 10, who, tid));
  EXPECT_EQ(who, 100);
  EXPECT_EQ(tid, 5);
  EXPECT_FALSE(is_get_node_info_request(req, 11, who, tid));  // for another node
  EXPECT_TRUE(service_filter(1, true, 10).matches(req.id));
  EXPECT_FALSE(service_filter(1, false, 10).matches(req.id));
}

TEST(GetNodeInfo, ResponseFramesCarryTheCrcFirstAndRoundTrip) {
  const NodeInfo n = sample();
  std::array<CanFrame, kGetNodeInfoMaxFrames> frames{};
  const std::size_t count = encode_get_node_info_response(n, 100, 5, 10, frames.data());
  const std::size_t payload = 7 + 15 + 19 + n.name_length;  // 58
  EXPECT_EQ(count, (2 + payload + 6) / 7);
  std::array<std::uint8_t, 2 + kGetNodeInfoMaxPayload> bytes{};
  ASSERT_EQ(get_node_info_payload(n, bytes.data()), payload);
  TransferCrc crc;
  crc.add_signature(kGetNodeInfoSignature);
  crc.add(bytes.data(), payload);
  EXPECT_EQ(frames[0].data[0], crc.value() & 0xFF);
  EXPECT_EQ(frames[0].data[1], crc.value() >> 8);
  for (std::size_t i = 0; i < count; ++i) {
    const TailByte t = decode_tail_byte(frames[i].data[frames[i].dlc - 1]);
    EXPECT_EQ(t.start_of_transfer, i == 0);
    EXPECT_EQ(t.end_of_transfer, i + 1 == count);
    EXPECT_EQ(t.toggle, i % 2 == 1);
    EXPECT_EQ(t.transfer_id, 5);
  }
  GetNodeInfoResponseReader r;
  GetNodeInfoResponseReader::Result last = GetNodeInfoResponseReader::Result::kMore;
  for (std::size_t i = 0; i < count; ++i) last = r.accept(frames[i]);
  ASSERT_EQ(last, GetNodeInfoResponseReader::Result::kDone);
  const NodeInfo back = r.info();
  EXPECT_EQ(back.status.uptime_s, 42U);
  EXPECT_EQ(back.status.vendor_specific_status_code, 0x0123);
  EXPECT_EQ(back.software_minor, 1);
  EXPECT_TRUE(back.has_vcs_commit);
  EXPECT_EQ(back.vcs_commit, 0x34abcdefU);
  EXPECT_EQ(back.unique_id, n.unique_id);
  EXPECT_EQ(std::string(back.name.data(), back.name_length), "org.ppcfc.fc_node");

  std::array<CanFrame, kGetNodeInfoMaxFrames> bad = frames;
  bad[3].data[2] ^= 0x01;  // one payload bit
  GetNodeInfoResponseReader r2;
  for (std::size_t i = 0; i < count; ++i) last = r2.accept(bad[i]);
  EXPECT_EQ(last, GetNodeInfoResponseReader::Result::kBad);
  GetNodeInfoResponseReader r3;  // frame 4 lost: the toggle breaks
  bool refused = false;
  for (std::size_t i = 0; i < count; ++i) {
    if (i == 4) continue;
    refused = refused || r3.accept(frames[i]) == GetNodeInfoResponseReader::Result::kBad;
  }
  EXPECT_TRUE(refused);
}

}  // namespace
}  // namespace fc::protocol
