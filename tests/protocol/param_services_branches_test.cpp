// uavcan.protocol.param.GetSet and ExecuteOpcode, each refusal on its own: every encoder
// writes nothing (returns 0) into a buffer too small for its message; every decoder refuses a
// payload longer than the message's maximum, an unknown union tag (Value: 5..7, NumericValue:
// 3) in each of the four value fields, a string longer than 128 bytes, a truncated stream, and
// a tail name longer than 92 bytes; ExecuteOpcode is exactly 7 bytes. A name beyond 92 bytes
// is truncated by ParamName::of.
#include <gtest/gtest.h>

#include <array>
#include <string>

#include "firmware/protocol/param_services.hpp"

namespace fc::protocol {
namespace {

GetSetResponse full_response() {
  GetSetResponse m;
  m.value.tag = ParamValueTag::kReal;
  m.value.real = 1.5F;
  m.default_value.tag = ParamValueTag::kInteger;
  m.default_value.integer = -7;
  m.max_value.tag = NumericValueTag::kReal;
  m.max_value.real = 10.0F;
  m.min_value.tag = NumericValueTag::kInteger;
  m.min_value.integer = -100;
  m.name = ParamName::of("ctrl.ppc.rho_inf_m");
  return m;
}

TEST(ParamServicesBranches, ANameBeyondItsMaximumIsTruncated) {
  const std::string long_name(kParamNameMaxBytes + 10, 'x');
  EXPECT_EQ(ParamName::of(long_name).length, kParamNameMaxBytes);
  EXPECT_EQ(ParamName::of("abc").view(), "abc");
}

TEST(ParamServicesBranches, EveryEncoderRefusesABufferTooSmall) {
  std::array<std::uint8_t, 512> buf{};
  GetSetRequest req;
  req.value.tag = ParamValueTag::kInteger;
  req.value.integer = 1LL << 40;
  req.name = ParamName::of("a.b");
  const std::size_t req_bytes = encode_getset_request(req, buf.data(), buf.size());
  ASSERT_EQ(req_bytes, 2U + 8U + 3U);
  EXPECT_EQ(encode_getset_request(req, buf.data(), req_bytes - 1), 0U);
  EXPECT_EQ(encode_getset_request(req, buf.data(), 5), 0U);  // inside the 64-bit integer
  const GetSetResponse resp = full_response();
  const std::size_t resp_bytes = encode_getset_response(resp, buf.data(), buf.size());
  ASSERT_GT(resp_bytes, 0U);
  EXPECT_EQ(encode_getset_response(resp, buf.data(), resp_bytes - 1), 0U);
  const ExecuteOpcodeRequest op{kOpcodeErase, 0};
  EXPECT_EQ(encode_execute_opcode_request(op, buf.data(), buf.size()), kExecuteOpcodeBytes);
  EXPECT_EQ(encode_execute_opcode_request(op, buf.data(), kExecuteOpcodeBytes - 1), 0U);
  const ExecuteOpcodeResponse op_resp{0, true};
  EXPECT_EQ(encode_execute_opcode_response(op_resp, buf.data(), buf.size()), kExecuteOpcodeBytes);
  EXPECT_EQ(encode_execute_opcode_response(op_resp, buf.data(), kExecuteOpcodeBytes - 1), 0U);
}

TEST(ParamServicesBranches, GetSetRequestDecoderRefusesEachMalformedPayload) {
  std::array<std::uint8_t, 512> buf{};
  GetSetRequest m;
  EXPECT_FALSE(decode_getset_request(buf.data(), kGetSetRequestMaxBytes + 1, m));
  EXPECT_FALSE(decode_getset_request(buf.data(), 1, m));  // not even the 13-bit index
  // Value tag 5 (bits 13..15 of the stream: the low three bits of byte 1).
  buf[1] = 5;
  EXPECT_FALSE(decode_getset_request(buf.data(), 2, m));
  // A string whose length byte says 129.
  GetSetRequest s;
  s.value.tag = ParamValueTag::kString;
  s.value.string_length = 3;
  const std::size_t n = encode_getset_request(s, buf.data(), buf.size());
  ASSERT_EQ(n, 2U + 1U + 3U);
  GetSetRequest back;
  ASSERT_TRUE(decode_getset_request(buf.data(), n, back));
  EXPECT_EQ(back.value.string_length, 3U);
  buf[2] = 129;
  EXPECT_FALSE(decode_getset_request(buf.data(), n, m));
  buf[2] = 3;
  EXPECT_FALSE(decode_getset_request(buf.data(), 4, m));  // the string cut short
  // A tail name of 93 bytes after an empty value.
  std::array<std::uint8_t, 2 + kParamNameMaxBytes + 1> long_name{};
  EXPECT_FALSE(decode_getset_request(long_name.data(), long_name.size(), m));
  EXPECT_TRUE(decode_getset_request(long_name.data(), long_name.size() - 1, m));
  EXPECT_EQ(m.name.length, kParamNameMaxBytes);
}

TEST(ParamServicesBranches, AStringLongerThanItsMaximumIsEncodedAtItsMaximum) {
  std::array<std::uint8_t, 512> buf{};
  GetSetRequest s;
  s.value.tag = ParamValueTag::kString;
  s.value.string_length = 200;  // a caller's error: at most 128 go out
  const std::size_t n = encode_getset_request(s, buf.data(), buf.size());
  EXPECT_EQ(n, 2U + 1U + kParamStringMaxBytes);
  GetSetRequest back;
  ASSERT_TRUE(decode_getset_request(buf.data(), n, back));
  EXPECT_EQ(back.value.string_length, kParamStringMaxBytes);
}

TEST(ParamServicesBranches, GetSetResponseDecoderRefusesABadTagInEachField) {
  std::array<std::uint8_t, 512> buf{};
  GetSetResponse m;
  EXPECT_FALSE(decode_getset_response(buf.data(), kGetSetResponseMaxBytes + 1, m));
  const GetSetResponse good = full_response();
  const std::size_t n = encode_getset_response(good, buf.data(), buf.size());
  ASSERT_TRUE(decode_getset_response(buf.data(), n, m));
  EXPECT_EQ(m.default_value.integer, -7);
  EXPECT_EQ(m.min_value.integer, -100);
  // Layout: void5 + tag3 | real 4 B | void5 + tag3 | int 8 B | void6 + tag2 | real 4 B |
  // void6 + tag2 | int 8 B | name. A tag sits in the low bits of bytes 0, 5, 14 and 19.
  struct Field {
    std::size_t byte;
    std::uint8_t bad_tag;
  };
  for (const Field f : {Field{0, 5}, Field{5, 7}, Field{14, 3}, Field{19, 3}}) {
    std::array<std::uint8_t, 512> bad = buf;
    bad[f.byte] = static_cast<std::uint8_t>((bad[f.byte] & ~0x07U) | f.bad_tag);
    EXPECT_FALSE(decode_getset_response(bad.data(), n, m)) << f.byte;
  }
  EXPECT_FALSE(decode_getset_response(buf.data(), 10, m));  // cut inside the default value
}

TEST(ParamServicesBranches, ExecuteOpcodeIsExactlySevenBytes) {
  std::array<std::uint8_t, 16> buf{};
  const ExecuteOpcodeRequest op{kOpcodeErase, 0};
  ASSERT_EQ(encode_execute_opcode_request(op, buf.data(), buf.size()), kExecuteOpcodeBytes);
  ExecuteOpcodeRequest back;
  EXPECT_TRUE(decode_execute_opcode_request(buf.data(), kExecuteOpcodeBytes, back));
  EXPECT_EQ(back.opcode, kOpcodeErase);
  EXPECT_FALSE(decode_execute_opcode_request(buf.data(), kExecuteOpcodeBytes - 1, back));
  EXPECT_FALSE(decode_execute_opcode_request(buf.data(), kExecuteOpcodeBytes + 1, back));
  ExecuteOpcodeResponse resp;
  EXPECT_FALSE(decode_execute_opcode_response(buf.data(), kExecuteOpcodeBytes + 1, resp));
}

TEST(ParamServicesBranches, AStreamCutBeforeATagOrALengthIsRefused) {
  std::array<std::uint8_t, 512> buf{};
  GetSetResponse m;
  EXPECT_FALSE(decode_getset_response(buf.data(), 0, m));  // no value tag at all
  const std::size_t n = encode_getset_response(full_response(), buf.data(), buf.size());
  ASSERT_GT(n, 14U);
  EXPECT_FALSE(decode_getset_response(buf.data(), 14, m));  // cut before max_value's tag
  GetSetRequest s;
  s.value.tag = ParamValueTag::kString;
  ASSERT_EQ(encode_getset_request(s, buf.data(), buf.size()), 3U);
  GetSetRequest back;
  EXPECT_FALSE(decode_getset_request(buf.data(), 2, back));  // cut before the string's length
}

TEST(ParamServicesBranches, ANameLengthBeyondItsArrayGoesOutAtItsMaximum) {
  std::array<std::uint8_t, 512> buf{};
  GetSetRequest req;
  req.name = ParamName::of(std::string(kParamNameMaxBytes, 'q'));
  req.name.length = 200;  // a caller's error: at most 92 bytes go out
  const std::size_t n = encode_getset_request(req, buf.data(), buf.size());
  EXPECT_EQ(n, 2U + kParamNameMaxBytes);
  GetSetRequest back;
  ASSERT_TRUE(decode_getset_request(buf.data(), n, back));
  EXPECT_EQ(back.name.length, kParamNameMaxBytes);
}

TEST(ParamServicesBranches, ExecuteOpcodeResponseCarriesARefusal) {
  std::array<std::uint8_t, 16> buf{};
  const ExecuteOpcodeResponse refused{0, false};
  ASSERT_EQ(encode_execute_opcode_response(refused, buf.data(), buf.size()), kExecuteOpcodeBytes);
  ExecuteOpcodeResponse back{0, true};
  ASSERT_TRUE(decode_execute_opcode_response(buf.data(), kExecuteOpcodeBytes, back));
  EXPECT_FALSE(back.ok);
}

}  // namespace
}  // namespace fc::protocol
