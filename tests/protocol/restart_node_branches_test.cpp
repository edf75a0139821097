// uavcan.protocol.RestartNode, each refusal on its own: a frame that is not a type-5 request
// to this node is not ours (11-bit, a message, a response, another type, another node); one
// that is, but is not one single frame of 5 bytes from a named node, is malformed (counted
// apart by the caller); a response is only taken from the node asked, to the asker, as one
// single frame of 1 byte. The magic number and the transfer ID survive the round trip.
#include <gtest/gtest.h>

#include "firmware/protocol/restart_node.hpp"

namespace fc::protocol {
namespace {

constexpr std::uint8_t kOwnNode = 10;
constexpr std::uint8_t kTool = 127;

RestartRequestDecode decode(const CanFrame& f) {
  RestartNodeRequest r;
  return decode_restart_node_request(f, kOwnNode, r);
}

TEST(RestartNodeBranches, ARequestRoundTripsWithItsMagicAndTransferId) {
  const CanFrame f = encode_restart_node_request(kRestartNodeMagic, kOwnNode, 7, kTool);
  RestartNodeRequest r;
  ASSERT_EQ(decode_restart_node_request(f, kOwnNode, r), RestartRequestDecode::kOk);
  EXPECT_EQ(r.magic, kRestartNodeMagic);
  EXPECT_EQ(r.transfer_id, 7U);
  EXPECT_EQ(r.id.source_node_id, kTool);
}

TEST(RestartNodeBranches, RequestsNotOursAndMalformedOnesAreToldApart) {
  const CanFrame good = encode_restart_node_request(kRestartNodeMagic, kOwnNode, 7, kTool);
  CanFrame f = good;
  f.extended = false;
  EXPECT_EQ(decode(f), RestartRequestDecode::kNotRestartRequest);
  f = good;
  f.id &= ~(1U << 7U);  // a message
  EXPECT_EQ(decode(f), RestartRequestDecode::kNotRestartRequest);
  f = good;
  f.id &= ~(1U << 15U);  // a response
  EXPECT_EQ(decode(f), RestartRequestDecode::kNotRestartRequest);
  f = good;
  f.id = (f.id & ~(0xFFU << 16U)) | (1U << 16U);  // GetNodeInfo
  EXPECT_EQ(decode(f), RestartRequestDecode::kNotRestartRequest);
  EXPECT_EQ(decode(encode_restart_node_request(kRestartNodeMagic, kOwnNode + 1, 7, kTool)),
            RestartRequestDecode::kNotRestartRequest);
  // Ours, but malformed.
  f = good;
  f.dlc = 5;
  EXPECT_EQ(decode(f), RestartRequestDecode::kMalformed);
  EXPECT_EQ(decode(encode_restart_node_request(kRestartNodeMagic, kOwnNode, 7, 0)), RestartRequestDecode::kMalformed);
  for (const TailByte tail : {TailByte{false, true, false, 7}, TailByte{true, false, false, 7}, TailByte{true, true, true, 7}}) {
    f = good;
    f.data[5] = encode_tail_byte(tail);
    EXPECT_EQ(decode(f), RestartRequestDecode::kMalformed);
  }
}

TEST(RestartNodeBranches, AResponseIsOnlyTakenFromTheNodeAskedAsOneFrame) {
  RestartNodeRequest request;
  ASSERT_EQ(decode_restart_node_request(encode_restart_node_request(kRestartNodeMagic, kOwnNode, 9, kTool), kOwnNode,
                                        request),
            RestartRequestDecode::kOk);
  const CanFrame good = encode_restart_node_response(request, kOwnNode, true);
  bool ok = false;
  std::uint8_t tid = 0;
  ASSERT_TRUE(decode_restart_node_response(good, kOwnNode, kTool, ok, tid));
  EXPECT_TRUE(ok);
  EXPECT_EQ(tid, 9U);
  const CanFrame refused = encode_restart_node_response(request, kOwnNode, false);
  ASSERT_TRUE(decode_restart_node_response(refused, kOwnNode, kTool, ok, tid));
  EXPECT_FALSE(ok);

  auto taken = [&](const CanFrame& f, std::uint8_t node, std::uint8_t to) {
    bool o = false;
    std::uint8_t t = 0;
    return decode_restart_node_response(f, node, to, o, t);
  };
  CanFrame f = good;
  f.extended = false;
  EXPECT_FALSE(taken(f, kOwnNode, kTool));
  f = good;
  f.id &= ~(1U << 7U);
  EXPECT_FALSE(taken(f, kOwnNode, kTool));
  f = good;
  f.id |= 1U << 15U;  // a request
  EXPECT_FALSE(taken(f, kOwnNode, kTool));
  f = good;
  f.id = (f.id & ~(0xFFU << 16U)) | (1U << 16U);
  EXPECT_FALSE(taken(f, kOwnNode, kTool));
  EXPECT_FALSE(taken(good, kOwnNode + 1, kTool));  // from another node
  EXPECT_FALSE(taken(good, kOwnNode, kTool - 1));  // to another asker
  f = good;
  f.dlc = 3;
  EXPECT_FALSE(taken(f, kOwnNode, kTool));
  for (const TailByte tail : {TailByte{false, true, false, 9}, TailByte{true, false, false, 9}, TailByte{true, true, true, 9}}) {
    f = good;
    f.data[1] = encode_tail_byte(tail);
    EXPECT_FALSE(taken(f, kOwnNode, kTool));
  }
}

}  // namespace
}  // namespace fc::protocol
