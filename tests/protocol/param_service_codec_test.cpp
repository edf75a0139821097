// DroneCAN service codecs: the service frame ID layout, multi-frame transfers (CRC, toggle,
// tail byte), GetSet / ExecuteOpcode / GetNodeInfo payloads against bytes worked out by hand
// from the DSDL bit layout, and the reassembler's refusals.
#include <gtest/gtest.h>

#include <bit>
#include <vector>

#include "firmware/protocol/get_node_info.hpp"
#include "firmware/protocol/param_services.hpp"
#include "firmware/protocol/service_transfer.hpp"

namespace {

using namespace fc::protocol;

TEST(ServiceId, LayoutOfTheSpec) {
  ServiceId s;
  s.priority = 30;
  s.service_type_id = 11;
  s.request = true;
  s.destination_node_id = 10;
  s.source_node_id = 100;
  // 30 << 24 | 11 << 16 | 1 << 15 | 10 << 8 | 1 << 7 | 100
  EXPECT_EQ(make_service_id(s), 0x1E0B8AE4U);
  ServiceId d;
  ASSERT_TRUE(decode_service_id(0x1E0B8AE4U, d));
  EXPECT_EQ(d.priority, 30);
  EXPECT_EQ(d.service_type_id, 11);
  EXPECT_TRUE(d.request);
  EXPECT_EQ(d.destination_node_id, 10);
  EXPECT_EQ(d.source_node_id, 100);
  EXPECT_FALSE(decode_service_id(make_message_id(16, 1030, 10), d));  // a message frame
  EXPECT_FALSE(decode_service_id(0x20000080U, d));                   // beyond 29 bits
}

TEST(Transfer, SingleFrameHasNoCrcAndMultiFrameCarriesItFirstLittleEndian) {
  std::array<CanFrame, 8> frames{};
  const std::uint8_t small[3] = {1, 2, 3};
  ASSERT_EQ(encode_transfer(0x123U, kParamGetSetSignature, small, 3, 5, frames), 1U);
  EXPECT_EQ(frames[0].dlc, 4);
  EXPECT_EQ(frames[0].data[3], 0xC5);  // start, end, toggle 0, transfer ID 5

  std::uint8_t payload[12];
  for (std::uint8_t i = 0; i < 12; ++i) payload[i] = static_cast<std::uint8_t>(0x10 + i);
  ASSERT_EQ(encode_transfer(0x123U, kParamGetSetSignature, payload, 12, 31, frames), 2U);
  const std::uint16_t crc = transfer_crc(kParamGetSetSignature, payload, 12);
  EXPECT_EQ(frames[0].dlc, 8);
  EXPECT_EQ(frames[0].data[0], crc & 0xFF);
  EXPECT_EQ(frames[0].data[1], crc >> 8);
  EXPECT_EQ(frames[0].data[2], 0x10);
  EXPECT_EQ(frames[0].data[7], 0x9F);  // start, toggle 0, ID 31
  EXPECT_EQ(frames[1].dlc, 8);         // 14 stream bytes: 7 + 7
  EXPECT_EQ(frames[1].data[6], 0x1B);
  EXPECT_EQ(frames[1].data[7], 0x7F);  // end, toggle 1, ID 31
  EXPECT_EQ(transfer_frame_count(7), 1U);
  EXPECT_EQ(transfer_frame_count(8), 2U);
  EXPECT_EQ(transfer_frame_count(12), 2U);
  EXPECT_EQ(transfer_frame_count(13), 3U);
  std::array<CanFrame, 1> one{};
  EXPECT_EQ(encode_transfer(0x123U, kParamGetSetSignature, payload, 12, 0, one), 0U);  // does not fit
}

TEST(GetSet, RequestBytesFollowTheDsdlLayout) {
  GetSetRequest req;
  req.index = 0x1ABC & 0x1FFF;
  req.value.tag = ParamValueTag::kReal;
  req.value.real = 1.5F;  // 0x3FC00000
  req.name = ParamName::of("ab");
  std::uint8_t buf[kGetSetRequestMaxBytes]{};
  ASSERT_EQ(encode_getset_request(req, buf, sizeof buf), 2U + 4U + 2U);
  // uint13 0x1ABC: byte 0 = low 8 bits 0xBC, then the 5 high bits 0b11010 MSB first, then
  // the tag 0b010: byte 1 = 0b11010'010 = 0xD2. The float's little-endian bytes, the name.
  EXPECT_EQ(buf[0], 0xBC);
  EXPECT_EQ(buf[1], 0xD2);
  EXPECT_EQ(buf[2], 0x00);
  EXPECT_EQ(buf[3], 0x00);
  EXPECT_EQ(buf[4], 0xC0);
  EXPECT_EQ(buf[5], 0x3F);
  EXPECT_EQ(buf[6], 'a');
  EXPECT_EQ(buf[7], 'b');
  GetSetRequest back;
  ASSERT_TRUE(decode_getset_request(buf, 8, back));
  EXPECT_EQ(back.index, req.index);
  EXPECT_EQ(back.value.tag, ParamValueTag::kReal);
  EXPECT_EQ(back.value.real, 1.5F);
  EXPECT_EQ(back.name.view(), "ab");
}

TEST(GetSet, IntegerBooleanStringAndEmptyRoundTrip) {
  for (const ParamValueTag tag : {ParamValueTag::kEmpty, ParamValueTag::kInteger, ParamValueTag::kBoolean,
                                  ParamValueTag::kString}) {
    GetSetRequest req;
    req.index = 77;
    req.value.tag = tag;
    req.value.integer = -1234567890123LL;
    req.value.boolean = 1;
    req.value.string_length = 3;
    req.value.string = {'x', 'y', 'z'};
    req.name = ParamName::of("ctl.law");
    std::uint8_t buf[kGetSetRequestMaxBytes]{};
    const std::size_t n = encode_getset_request(req, buf, sizeof buf);
    ASSERT_GT(n, 0U);
    GetSetRequest back;
    ASSERT_TRUE(decode_getset_request(buf, n, back));
    EXPECT_EQ(back.value.tag, tag);
    if (tag == ParamValueTag::kInteger) {
      EXPECT_EQ(back.value.integer, req.value.integer);
    }
    if (tag == ParamValueTag::kBoolean) {
      EXPECT_EQ(back.value.boolean, 1);
    }
    if (tag == ParamValueTag::kString) {
      EXPECT_EQ(back.value.string_length, 3);
    }
    EXPECT_EQ(back.name.view(), "ctl.law");
  }
}

TEST(GetSet, MalformedRequestsAreRefused) {
  GetSetRequest m;
  std::uint8_t buf[kGetSetRequestMaxBytes + 8]{};
  EXPECT_FALSE(decode_getset_request(buf, 1, m));  // no room for index + tag
  buf[1] = 0x05;                                    // tag 5: beyond the union's options
  EXPECT_FALSE(decode_getset_request(buf, 2, m));
  buf[1] = 0x01;                                    // tag 1 (int64) with 3 bytes of it
  EXPECT_FALSE(decode_getset_request(buf, 5, m));
  buf[1] = 0x04;                                    // string of length 200 > 128
  buf[2] = 200;
  EXPECT_FALSE(decode_getset_request(buf, 3 + 200, m));
  buf[1] = 0x00;                                    // empty value, a 93-byte name
  EXPECT_FALSE(decode_getset_request(buf, 2 + 93, m));
  EXPECT_TRUE(decode_getset_request(buf, 2 + 92, m));
}

TEST(GetSet, ResponseBytesFollowTheDsdlLayout) {
  GetSetResponse r;
  r.value.tag = ParamValueTag::kInteger;
  r.value.integer = 3;
  r.default_value.tag = ParamValueTag::kBoolean;
  r.default_value.boolean = 1;
  r.max_value.tag = NumericValueTag::kReal;
  r.max_value.real = 2.0F;  // 0x40000000
  r.min_value.tag = NumericValueTag::kEmpty;
  r.name = ParamName::of("n");
  std::uint8_t buf[kGetSetResponseMaxBytes]{};
  const std::size_t n = encode_getset_response(r, buf, sizeof buf);
  // void5 + tag 1 -> 0b00000'001; int64 3 LE; void5 + tag 3 -> 0x03, 0x01; void6 + tag 2 ->
  // 0x02, float 2.0 LE; void6 + tag 0 -> 0x00; 'n'.
  const std::vector<std::uint8_t> expected = {0x01, 3, 0, 0, 0, 0, 0, 0, 0, 0x03, 0x01, 0x02, 0, 0, 0, 0x40, 0x00, 'n'};
  ASSERT_EQ(n, expected.size());
  EXPECT_EQ(std::vector<std::uint8_t>(buf, buf + n), expected);
  GetSetResponse back;
  ASSERT_TRUE(decode_getset_response(buf, n, back));
  EXPECT_EQ(back.value.integer, 3);
  EXPECT_EQ(back.default_value.boolean, 1);
  EXPECT_EQ(back.max_value.real, 2.0F);
  EXPECT_EQ(back.min_value.tag, NumericValueTag::kEmpty);
  EXPECT_EQ(back.name.view(), "n");
}

TEST(ExecuteOpcode, SevenBytesEachWay) {
  std::uint8_t buf[kExecuteOpcodeBytes]{};
  ASSERT_EQ(encode_execute_opcode_request(ExecuteOpcodeRequest{kOpcodeErase, -2}, buf, sizeof buf), 7U);
  EXPECT_EQ(buf[0], 1);
  EXPECT_EQ(buf[1], 0xFE);  // int48 -2 little-endian
  EXPECT_EQ(buf[6], 0xFF);
  ExecuteOpcodeRequest req;
  ASSERT_TRUE(decode_execute_opcode_request(buf, 7, req));
  EXPECT_EQ(req.opcode, kOpcodeErase);
  EXPECT_EQ(req.argument, -2);
  EXPECT_FALSE(decode_execute_opcode_request(buf, 6, req));
  EXPECT_FALSE(decode_execute_opcode_request(buf, 8, req));
  ASSERT_EQ(encode_execute_opcode_response(ExecuteOpcodeResponse{0, true}, buf, sizeof buf), 7U);
  EXPECT_EQ(buf[6], 0x80);  // the bool is bit 48: the top bit of byte 6
  ExecuteOpcodeResponse resp;
  ASSERT_TRUE(decode_execute_opcode_response(buf, 7, resp));
  EXPECT_TRUE(resp.ok);
}

TEST(GetNodeInfo, ResponseLayout) {
  NodeInfo info;
  info.status.uptime_s = 0x01020304;
  info.status.health = NodeHealth::kWarning;
  info.status.mode = NodeMode::kMaintenance;
  info.status.sub_mode = 3;
  info.status.vendor_specific_status_code = 0xBEEF;
  info.software_major = 4;
  info.software_minor = 5;
  info.has_vcs_commit = true;
  info.vcs_commit = 0xDEADBEEF;
  info.unique_id[0] = 0xAA;
  info.unique_id[15] = 0x55;
  set_node_name(info, "org.ppcfc.fc");
  std::uint8_t buf[kGetNodeInfoResponseMaxBytes]{};
  const std::size_t n = encode_get_node_info_response(info, buf, sizeof buf);
  ASSERT_EQ(n, 7U + 15U + 2U + 16U + 1U + 12U);
  EXPECT_EQ(buf[0], 0x04);  // uptime little-endian
  EXPECT_EQ(buf[3], 0x01);
  EXPECT_EQ(buf[4], 0b01'010'011);  // health 2 bits, mode 3, sub-mode 3
  EXPECT_EQ(buf[5], 0xEF);
  EXPECT_EQ(buf[6], 0xBE);
  EXPECT_EQ(buf[7], 4);
  EXPECT_EQ(buf[8], 5);
  EXPECT_EQ(buf[9], 1);
  EXPECT_EQ(buf[10], 0xEF);  // vcs_commit little-endian
  EXPECT_EQ(buf[13], 0xDE);
  EXPECT_EQ(buf[22], 0);     // hardware major
  EXPECT_EQ(buf[24], 0xAA);  // unique_id[0]
  EXPECT_EQ(buf[39], 0x55);
  EXPECT_EQ(buf[40], 0);     // certificate length
  EXPECT_EQ(buf[41], 'o');
  EXPECT_EQ(buf[n - 1], 'c');
}

// --- The reassembler ----------------------------------------------------------------------

constexpr AllowedClients kClients{{100, 0, 0, 0}};
using Receiver = ServiceRequestReceiver<kGetSetRequestMaxBytes, 1>;
Receiver make_receiver() { return Receiver(10, kClients, {{{kParamGetSetServiceId, kParamGetSetSignature}}}); }

std::uint32_t request_id(std::uint8_t source, std::uint8_t dest = 10, std::uint8_t type = kParamGetSetServiceId) {
  return make_service_id(ServiceId{30, type, true, dest, source});
}

std::size_t frames_of(const std::uint8_t* payload, std::size_t n, std::uint8_t source, std::uint8_t tid,
                      std::array<CanFrame, 40>& out) {
  return encode_transfer(request_id(source), kParamGetSetSignature, payload, n, tid, out);
}

TEST(ServiceRequestReceiver, ReassemblesAMultiFrameRequest) {
  Receiver rx = make_receiver();
  std::uint8_t payload[40];
  for (std::uint8_t i = 0; i < 40; ++i) payload[i] = static_cast<std::uint8_t>(i * 7);
  std::array<CanFrame, 40> frames{};
  const std::size_t n = frames_of(payload, 40, 100, 9, frames);
  ASSERT_EQ(n, 6U);
  ServiceTransfer<kGetSetRequestMaxBytes> t;
  for (std::size_t i = 0; i + 1 < n; ++i) EXPECT_FALSE(rx.accept(frames[i], 1000, t));
  ASSERT_TRUE(rx.accept(frames[n - 1], 1000, t));
  EXPECT_EQ(t.length, 40U);
  EXPECT_EQ(t.transfer_id, 9);
  EXPECT_EQ(t.id.source_node_id, 100);
  EXPECT_EQ(std::vector<std::uint8_t>(t.payload.begin(), t.payload.begin() + 40),
            std::vector<std::uint8_t>(payload, payload + 40));
  EXPECT_EQ(rx.counters().rejected(), 0U);
}

TEST(ServiceRequestReceiver, EachBadFrameIsCountedUnderItsReason) {
  Receiver rx = make_receiver();
  ServiceTransfer<kGetSetRequestMaxBytes> t;
  std::uint8_t payload[20]{};
  std::array<CanFrame, 40> frames{};
  const std::size_t n = frames_of(payload, 20, 100, 1, frames);
  ASSERT_EQ(n, 4U);

  CanFrame f = frames[0];
  f.extended = false;
  EXPECT_FALSE(rx.accept(f, 0, t));
  EXPECT_EQ(rx.counters().not_service_frame, 1U);
  f = frames[0];
  f.id = request_id(100, 11);
  EXPECT_FALSE(rx.accept(f, 0, t));
  EXPECT_EQ(rx.counters().not_for_this_node, 1U);
  f.id = request_id(0);
  EXPECT_FALSE(rx.accept(f, 0, t));
  EXPECT_EQ(rx.counters().anonymous_source, 1U);
  f.id = request_id(55);
  EXPECT_FALSE(rx.accept(f, 0, t));
  EXPECT_EQ(rx.counters().unknown_source_requests, 1U);
  f.id = request_id(100, 10, 99);
  EXPECT_FALSE(rx.accept(f, 0, t));
  EXPECT_EQ(rx.counters().unknown_service, 1U);
  f = frames[0];
  f.dlc = 0;
  EXPECT_FALSE(rx.accept(f, 0, t));
  EXPECT_EQ(rx.counters().empty_frame, 1U);
  EXPECT_FALSE(rx.accept(frames[1], 0, t));  // no start
  EXPECT_EQ(rx.counters().missing_start, 1U);

  // A frame delivered twice: the toggle is wrong, the transfer survives it.
  EXPECT_FALSE(rx.accept(frames[0], 0, t));
  EXPECT_FALSE(rx.accept(frames[1], 0, t));
  EXPECT_FALSE(rx.accept(frames[1], 0, t));
  EXPECT_EQ(rx.counters().wrong_toggle, 1U);
  // An unknown node starting its own request cannot break the open one.
  CanFrame intruder = frames[0];
  intruder.id = request_id(55);
  EXPECT_FALSE(rx.accept(intruder, 0, t));
  EXPECT_FALSE(rx.accept(frames[2], 0, t));
  EXPECT_TRUE(rx.accept(frames[3], 0, t));

  // A corrupted byte: bad CRC.
  std::array<CanFrame, 40> bad = frames;
  bad[2].data[3] ^= 0x10;
  for (std::size_t i = 0; i < n; ++i) EXPECT_FALSE(rx.accept(bad[i], 0, t));
  EXPECT_EQ(rx.counters().bad_crc, 1U);
  // A transfer left open past the timeout.
  EXPECT_FALSE(rx.accept(frames[0], 0, t));
  EXPECT_FALSE(rx.accept(frames[1], Receiver::kTransferTimeoutUs + 1, t));
  EXPECT_EQ(rx.counters().transfer_timeout, 1U);
}

TEST(ServiceRequestReceiver, TooLongARequestIsDropped) {
  Receiver rx = make_receiver();
  std::array<CanFrame, 40> frames{};
  std::uint8_t payload[kGetSetRequestMaxBytes + 10]{};
  std::array<CanFrame, 40> big{};
  const std::size_t n = encode_transfer(request_id(100), kParamGetSetSignature, payload, sizeof payload, 2, big);
  ASSERT_GT(n, 0U);
  ServiceTransfer<kGetSetRequestMaxBytes> t;
  for (std::size_t i = 0; i < n; ++i) EXPECT_FALSE(rx.accept(big[i], 0, t));
  EXPECT_EQ(rx.counters().too_long, 1U);
  (void)frames;
}

}  // namespace
