// uavcan.protocol.GetNodeInfo, each refusal on its own: a request that is not one for this
// node (11-bit, empty, beyond 29 bits, a message, a response, another service, another node,
// not a single-frame transfer, an anonymous requester) is not answered; a name beyond 80 bytes
// is truncated on the wire and back; a response buffer too small is not written; the
// reassembler refuses an empty frame, a frame out of order, a wrong toggle, a transfer too
// long for its buffer, one too short to hold the fixed fields, and a wrong CRC.
#include <gtest/gtest.h>

#include <array>
#include <string>

#include "firmware/protocol/get_node_info.hpp"

namespace fc::protocol {
namespace {

constexpr std::uint8_t kOwnNode = 10;
constexpr std::uint8_t kAsker = 100;

bool answered(const CanFrame& f) {
  std::uint8_t who = 0, tid = 0;
  return is_get_node_info_request(f, kOwnNode, who, tid);
}

TEST(GetNodeInfoBranches, OnlyASingleFrameRequestToThisNodeFromANamedNodeIsAnswered) {
  const CanFrame good = encode_get_node_info_request(kOwnNode, 3, kAsker);
  ASSERT_TRUE(answered(good));
  CanFrame f = good;
  f.extended = false;
  EXPECT_FALSE(answered(f));
  f = good;
  f.dlc = 0;
  EXPECT_FALSE(answered(f));
  f = good;
  f.id |= 1U << 29U;
  EXPECT_FALSE(answered(f));
  f = good;
  f.id &= ~(1U << 7U);  // service bit clear: a message
  EXPECT_FALSE(answered(f));
  f = good;
  f.id &= ~(1U << 15U);  // request bit clear: a response
  EXPECT_FALSE(answered(f));
  f = encode_get_node_info_request(kOwnNode, 3, kAsker);
  f.id = (f.id & ~(0xFFU << 16U)) | (2U << 16U);  // another service type
  EXPECT_FALSE(answered(f));
  EXPECT_FALSE(answered(encode_get_node_info_request(kOwnNode + 1, 3, kAsker)));
  f = good;
  f.data[0] = encode_tail_byte(TailByte{true, false, false, 3});  // start, not end
  EXPECT_FALSE(answered(f));
  f.data[0] = encode_tail_byte(TailByte{false, true, false, 3});  // end, not start
  EXPECT_FALSE(answered(f));
  EXPECT_FALSE(answered(encode_get_node_info_request(kOwnNode, 3, 0)));  // anonymous
}

TEST(GetNodeInfoBranches, ANameBeyondEightyBytesIsTruncated) {
  NodeInfo info;
  const std::string long_name(kNodeNameMaxLength + 20, 'n');
  set_node_name(info, long_name);
  EXPECT_EQ(info.name_length, kNodeNameMaxLength);
  // A length field beyond the array (a caller's error) is still bounded on the wire.
  info.name_length = kNodeNameMaxLength + 5;
  std::array<std::uint8_t, kGetNodeInfoMaxPayload> payload{};
  EXPECT_EQ(get_node_info_payload(info, payload.data()), kGetNodeInfoMaxPayload);
  EXPECT_EQ(encode_get_node_info_response(info, payload.data(), payload.size()), kGetNodeInfoMaxPayload);
  // And the reader keeps at most 80 bytes of name.
  std::array<CanFrame, kGetNodeInfoMaxFrames> frames{};
  const std::size_t n = encode_get_node_info_response(info, kAsker, 1, kOwnNode, frames.data());
  GetNodeInfoResponseReader reader;
  GetNodeInfoResponseReader::Result r = GetNodeInfoResponseReader::Result::kMore;
  for (std::size_t i = 0; i < n; ++i) r = reader.accept(frames[i]);
  ASSERT_EQ(r, GetNodeInfoResponseReader::Result::kDone);
  EXPECT_EQ(reader.info().name_length, kNodeNameMaxLength);
}

TEST(GetNodeInfoBranches, AResponseBufferTooSmallIsNotWritten) {
  NodeInfo info;
  set_node_name(info, "abc");
  std::array<std::uint8_t, kGetNodeInfoMaxPayload> payload{};
  const std::size_t needed = kGetNodeInfoMaxPayload - kNodeNameMaxLength + 3;
  EXPECT_EQ(encode_get_node_info_response(info, payload.data(), needed - 1), 0U);
  EXPECT_EQ(payload[0], 0U);  // nothing written
  EXPECT_EQ(encode_get_node_info_response(info, payload.data(), needed), needed);
}

std::size_t response_frames(std::array<CanFrame, kGetNodeInfoMaxFrames>& frames) {
  NodeInfo info;
  set_node_name(info, "org.ppcfc.fc_node");
  return encode_get_node_info_response(info, kAsker, 1, kOwnNode, frames.data());
}

TEST(GetNodeInfoBranches, TheReaderRefusesEachMalformedTransfer) {
  using Result = GetNodeInfoResponseReader::Result;
  std::array<CanFrame, kGetNodeInfoMaxFrames> frames{};
  const std::size_t n = response_frames(frames);
  ASSERT_GE(n, 3U);
  {
    GetNodeInfoResponseReader reader;
    CanFrame empty = frames[0];
    empty.dlc = 0;
    EXPECT_EQ(reader.accept(empty), Result::kBad);
  }
  {
    GetNodeInfoResponseReader reader;  // a middle frame with no start before it
    EXPECT_EQ(reader.accept(frames[1]), Result::kBad);
  }
  {
    GetNodeInfoResponseReader reader;  // a frame repeated: its toggle is the wrong one
    EXPECT_EQ(reader.accept(frames[0]), Result::kMore);
    EXPECT_EQ(reader.accept(frames[1]), Result::kMore);
    EXPECT_EQ(reader.accept(frames[1]), Result::kBad);
    // ... and the transfer is abandoned: its next frame is refused too.
    EXPECT_EQ(reader.accept(frames[2]), Result::kBad);
  }
  {
    GetNodeInfoResponseReader reader;  // middle frames for ever: longer than any response
    EXPECT_EQ(reader.accept(frames[0]), Result::kMore);
    Result r = Result::kMore;
    int accepted = 0;
    for (int i = 0; i < 40 && r == Result::kMore; ++i) {
      CanFrame middle = frames[1];
      middle.data[middle.dlc - 1U] = encode_tail_byte(TailByte{false, false, i % 2 == 0, 1});
      r = reader.accept(middle);
      ++accepted;
    }
    EXPECT_EQ(r, Result::kBad);
    EXPECT_LT(accepted, 40);
  }
  {
    GetNodeInfoResponseReader reader;  // a single-frame transfer: too short for the fixed fields
    CanFrame single = frames[0];
    single.data[single.dlc - 1U] = encode_tail_byte(TailByte{true, true, false, 1});
    EXPECT_EQ(reader.accept(single), Result::kBad);
  }
  {
    GetNodeInfoResponseReader reader;  // one payload byte changed: the CRC does not match
    std::array<CanFrame, kGetNodeInfoMaxFrames> bad = frames;
    bad[1].data[0] ^= 0x01U;
    Result r = Result::kMore;
    for (std::size_t i = 0; i < n; ++i) r = reader.accept(bad[i]);
    EXPECT_EQ(r, Result::kBad);
  }
}

}  // namespace
}  // namespace fc::protocol
