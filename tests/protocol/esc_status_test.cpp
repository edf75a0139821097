// uavcan.equipment.esc.Status (esc_status.hpp, esc_status_receiver.hpp): the layout the DSDL
// gives (signature and 110 bits recomputed from the definition), the three-frame transfer,
// a round trip within float16's half step, and one test per refusal reason of the receiver.
// uavcan.protocol.RestartNode (restart_node.hpp): the magic's bytes and the response bit.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "dsdl_signature.hpp"
#include "firmware/protocol/esc_status.hpp"
#include "firmware/protocol/esc_status_receiver.hpp"
#include "firmware/protocol/restart_node.hpp"

namespace fc::protocol {
namespace {

EscStatusMessage sample(std::uint8_t index) {
  EscStatusMessage m;
  m.error_count = 0x01020304U;
  m.voltage_v = 14.8F;
  m.current_a = 3.25F;
  m.temperature_k = 298.15F;
  m.rpm = -4321;
  m.power_rating_pct = 42;
  m.esc_index = index;
  return m;
}

TEST(EscStatus, SignatureAndSizeFollowFromTheDsdl) {
  // uavcan/equipment/esc/1034.Status.uavcan (fields; it declares no constants).
  const auto fields = protocol_test::parse_dsdl_fields(
      "uint32 error_count\nfloat16 voltage\nfloat16 current\nfloat16 temperature\nint18 rpm\n"
      "uint7 power_rating_pct\nuint5 esc_index\n");
  EXPECT_EQ(protocol_test::static_bit_length(fields), kEscStatusPayloadBits);
  EXPECT_EQ(protocol_test::crc64_we(protocol_test::normalised_definition("uavcan.equipment.esc.Status", fields)),
            kEscStatusSignature);
}

TEST(EscStatus, ThreeFramesWithTheTransferCrcFirst) {
  EscStatusFrames f{};
  ASSERT_EQ(encode_esc_status(sample(2), 9, kPlantNodeId, f), 3U);
  const EscStatusPayload p = pack_esc_status(sample(2));
  const std::uint16_t crc = transfer_crc(kEscStatusSignature, p.data(), p.size());
  EXPECT_EQ(f[0].data[0], crc & 0xFFU);
  EXPECT_EQ(f[0].data[1], crc >> 8U);
  EXPECT_EQ(f[0].data[2], 0x04);  // error_count, little-endian
  EXPECT_EQ(f[0].data[5], 0x01);
  const std::uint8_t dlcs[3] = {8, 8, 3};
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_TRUE(f[i].extended);
    EXPECT_EQ(f[i].id, (26U << 24) | (1034U << 8) | kPlantNodeId);
    ASSERT_EQ(f[i].dlc, dlcs[i]);
    const TailByte t = decode_tail_byte(f[i].data[f[i].dlc - 1U]);
    EXPECT_EQ(t.start_of_transfer, i == 0);
    EXPECT_EQ(t.end_of_transfer, i == 2);
    EXPECT_EQ(t.toggle, i == 1);
    EXPECT_EQ(t.transfer_id, 9);
  }
  // Byte 13 holds stream bits 104..111: power_rating_pct's last bit (42 = 0b0101010, MSB
  // first from bit 98: its bit 0 = 0 at 104), esc_index 2 = 0b00010 at 105..109, padding 0.
  EXPECT_EQ(p[13], 0b00001000);
  EXPECT_EQ(encode_esc_status(sample(0), 0, 0, f), 0U);  // anonymous: no multi-frame transfer
}

TEST(EscStatus, RoundTripWithinFloat16HalfStep) {
  EscStatusReceiver rx;
  for (std::uint8_t i = 0; i < kEscCount; ++i) {
    EscStatusFrames f{};
    ASSERT_EQ(encode_esc_status(sample(i), i, kPlantNodeId, f), 3U);
    EscStatusMessage out;
    EXPECT_FALSE(rx.accept(f[0], 1000U * i, out));
    EXPECT_FALSE(rx.accept(f[1], 1000U * i, out));
    ASSERT_TRUE(rx.accept(f[2], 1000U * i, out));
    EXPECT_EQ(out.error_count, 0x01020304U);
    // float16: relative half step 2^-11 of the value's binade.
    EXPECT_NEAR(out.voltage_v, 14.8F, 8.0F * 0x1p-11F);
    EXPECT_NEAR(out.current_a, 3.25F, 0.0F);  // exactly representable
    EXPECT_NEAR(out.temperature_k, 298.15F, 256.0F * 0x1p-11F);
    EXPECT_EQ(out.rpm, -4321);
    EXPECT_EQ(out.power_rating_pct, 42);
    EXPECT_EQ(out.esc_index, i);
  }
  EXPECT_EQ(rx.counters().accepted, 4U);
  EXPECT_EQ(rx.counters().rejected(), 0U);
}

TEST(EscStatus, EncoderSaturatesRpmAndPower) {
  EscStatusMessage m = sample(1);
  m.rpm = 1'000'000;
  m.power_rating_pct = 200;
  EXPECT_EQ(unpack_esc_status(pack_esc_status(m)).rpm, kEscRpmMax);
  EXPECT_EQ(unpack_esc_status(pack_esc_status(m)).power_rating_pct, 127);
  m.rpm = -1'000'000;
  EXPECT_EQ(unpack_esc_status(pack_esc_status(m)).rpm, -kEscRpmMax - 1);
}

// --- Every refusal, counted under its reason -----------------------------------------

struct Fixture {
  EscStatusReceiver rx{};
  EscStatusMessage out{};
  EscStatusFrames frames(const EscStatusMessage& m, std::uint8_t tid) const {
    EscStatusFrames f{};
    encode_esc_status(m, tid, kPlantNodeId, f);
    return f;
  }
  bool feed(const EscStatusFrames& f, std::uint64_t t = 0) {
    bool done = false;
    for (const CanFrame& x : f) done = rx.accept(x, t, out) || done;
    return done;
  }
};

TEST(EscStatusReceiver, RefusesFramesOfAnotherKind) {
  Fixture s;
  EscStatusFrames f = s.frames(sample(0), 0);
  CanFrame x = f[0];
  x.extended = false;
  EXPECT_FALSE(s.rx.accept(x, 0, s.out));
  EXPECT_EQ(s.rx.counters().not_extended, 1U);
  x = f[0];
  x.id = make_message_id(26, 1030, kPlantNodeId);
  EXPECT_FALSE(s.rx.accept(x, 0, s.out));
  EXPECT_EQ(s.rx.counters().unknown_id, 1U);
  x = f[0];
  x.id = make_message_id(26, kEscStatusDataTypeId, 21);
  EXPECT_FALSE(s.rx.accept(x, 0, s.out));
  EXPECT_EQ(s.rx.counters().wrong_source_node, 1U);
  x = f[0];
  x.dlc = 0;
  EXPECT_FALSE(s.rx.accept(x, 0, s.out));
  x.dlc = 9;
  EXPECT_FALSE(s.rx.accept(x, 0, s.out));
  EXPECT_EQ(s.rx.counters().wrong_dlc, 2U);
  EXPECT_EQ(s.rx.counters().rejected(), 5U);
  EXPECT_EQ(s.rx.counters().accepted, 0U);
}

TEST(EscStatusReceiver, RefusesBrokenTransfers) {
  Fixture s;
  const EscStatusFrames f = s.frames(sample(0), 3);
  EXPECT_FALSE(s.rx.accept(f[1], 0, s.out));  // no start
  EXPECT_EQ(s.rx.counters().missing_start, 1U);
  EXPECT_FALSE(s.rx.accept(f[0], 0, s.out));
  EXPECT_FALSE(s.rx.accept(f[0], 0, s.out));  // the start again: a repeated frame
  EXPECT_EQ(s.rx.counters().wrong_toggle, 1U);
  EXPECT_FALSE(s.rx.accept(f[2], 0, s.out));  // skips the middle frame: toggle 0 expected 1
  EXPECT_EQ(s.rx.counters().wrong_toggle, 2U);
  EXPECT_TRUE(s.rx.accept(f[1], 0, s.out) || s.rx.accept(f[2], 0, s.out));  // the transfer survives

  const EscStatusFrames g = s.frames(sample(1), 4);
  EXPECT_FALSE(s.rx.accept(g[0], 0, s.out));
  const EscStatusFrames h = s.frames(sample(1), 5);
  EXPECT_FALSE(s.rx.accept(h[0], 0, s.out));  // a new start drops transfer 4
  EXPECT_EQ(s.rx.counters().missing_frame, 1U);
  EXPECT_FALSE(s.rx.accept(h[1], 200'000, s.out));  // open for 200 ms: dropped, then no start
  EXPECT_EQ(s.rx.counters().transfer_timeout, 1U);
  EXPECT_EQ(s.rx.counters().missing_start, 2U);

  CanFrame single = g[0];
  single.data[7] = encode_tail_byte(TailByte{true, true, false, 6});
  EXPECT_FALSE(s.rx.accept(single, 300'000, s.out));
  CanFrame toggled = g[0];
  toggled.data[7] = encode_tail_byte(TailByte{true, false, true, 6});
  EXPECT_FALSE(s.rx.accept(toggled, 300'000, s.out));
  EXPECT_EQ(s.rx.counters().malformed_transfer, 2U);
  // A short middle frame; then a transfer one frame too long.
  const EscStatusFrames k = s.frames(sample(1), 7);
  EXPECT_FALSE(s.rx.accept(k[0], 300'000, s.out));
  CanFrame short_middle = k[1];
  short_middle.dlc = 4;
  short_middle.data[3] = k[1].data[7];
  EXPECT_FALSE(s.rx.accept(short_middle, 300'000, s.out));
  EXPECT_EQ(s.rx.counters().malformed_transfer, 3U);
  const EscStatusFrames l = s.frames(sample(1), 8);
  EXPECT_FALSE(s.rx.accept(l[0], 300'000, s.out));
  CanFrame full_third = l[1];
  full_third.data[7] = encode_tail_byte(TailByte{false, false, false, 8});
  EXPECT_FALSE(s.rx.accept(l[1], 300'000, s.out));
  EXPECT_FALSE(s.rx.accept(full_third, 300'000, s.out));  // 7 + 7 + 7 > 16 bytes
  EXPECT_EQ(s.rx.counters().malformed_transfer, 4U);
  EXPECT_EQ(s.rx.counters().accepted, 1U);
}

TEST(EscStatusReceiver, RefusesBadCrcAndOldTransferIds) {
  Fixture s;
  EscStatusFrames f = s.frames(sample(0), 10);
  f[0].data[0] ^= 0x01U;
  EXPECT_FALSE(s.feed(f));
  EXPECT_EQ(s.rx.counters().bad_crc, 1U);
  ASSERT_TRUE(s.feed(s.frames(sample(0), 10), 1000));
  EXPECT_FALSE(s.feed(s.frames(sample(1), 10), 2000));  // duplicate
  EXPECT_EQ(s.rx.counters().duplicate_transfer_id, 1U);
  EXPECT_FALSE(s.feed(s.frames(sample(1), 9), 3000));   // 1 behind
  EXPECT_EQ(s.rx.counters().stale_transfer_id, 1U);
  EXPECT_TRUE(s.feed(s.frames(sample(1), 9), 3000 + 1'000'000));  // after the window: any is new
}

TEST(EscStatusReceiver, RefusesUnknownIndexAndInvalidValues) {
  Fixture s;
  std::uint8_t tid = 0;
  EXPECT_FALSE(s.feed(s.frames(sample(4), tid++)));  // four ESCs: 0..3
  EXPECT_EQ(s.rx.counters().unknown_esc_index, 1U);
  const float inf = std::numeric_limits<float>::infinity();
  EscStatusMessage m = sample(0);
  m.current_a = -inf;
  EXPECT_FALSE(s.feed(s.frames(m, tid++)));
  m = sample(0);
  m.voltage_v = -1.0F;
  EXPECT_FALSE(s.feed(s.frames(m, tid++)));
  m = sample(0);
  m.temperature_k = -5.0F;
  EXPECT_FALSE(s.feed(s.frames(m, tid++)));
  EXPECT_EQ(s.rx.counters().invalid_value, 3U);
  m = sample(0);
  m.temperature_k = std::numeric_limits<float>::quiet_NaN();  // not measured: accepted, counted
  EXPECT_TRUE(s.feed(s.frames(m, tid++)));
  EXPECT_TRUE(std::isnan(s.out.temperature_k));
  EXPECT_EQ(s.rx.counters().not_measured_values, 1U);
  EXPECT_EQ(s.rx.counters().rejected(), 4U);
}

// --- RestartNode ----------------------------------------------------------------------

TEST(RestartNode, MagicIsFortyBitsLittleEndian) {
  const CanFrame f = encode_restart_node_request(kRestartNodeMagic, kFlightControllerNodeId, 3, 100);
  ASSERT_EQ(f.dlc, 6);
  const std::uint8_t bytes[5] = {0x1E, 0x1B, 0x55, 0xCE, 0xAC};
  for (std::size_t i = 0; i < 5; ++i) EXPECT_EQ(f.data[i], bytes[i]) << i;
  EXPECT_EQ(f.id, (30U << 24) | (5U << 16) | (1U << 15) | (10U << 8) | (1U << 7) | 100U);
  RestartNodeRequest r;
  ASSERT_EQ(decode_restart_node_request(f, kFlightControllerNodeId, r), RestartRequestDecode::kOk);
  EXPECT_EQ(r.magic, kRestartNodeMagic);
  EXPECT_EQ(r.transfer_id, 3);
  EXPECT_EQ(r.id.source_node_id, 100);
  EXPECT_EQ(decode_restart_node_request(f, 11, r), RestartRequestDecode::kNotRestartRequest);
  CanFrame short_frame = f;
  short_frame.dlc = 5;
  EXPECT_EQ(decode_restart_node_request(short_frame, kFlightControllerNodeId, r), RestartRequestDecode::kMalformed);
  CanFrame multi = f;
  multi.data[5] = encode_tail_byte(TailByte{true, false, false, 3});
  EXPECT_EQ(decode_restart_node_request(multi, kFlightControllerNodeId, r), RestartRequestDecode::kMalformed);
}

TEST(RestartNode, ResponseCarriesOkAndTheRequestsTransferId) {
  RestartNodeRequest r;
  ASSERT_EQ(decode_restart_node_request(encode_restart_node_request(kRestartNodeMagic, 10, 17, 100, 12), 10, r),
            RestartRequestDecode::kOk);
  for (const bool ok : {true, false}) {
    const CanFrame f = encode_restart_node_response(r, 10, ok);
    EXPECT_EQ(f.id >> 24, 12U);  // the request's priority
    bool got = !ok;
    std::uint8_t tid = 0;
    ASSERT_TRUE(decode_restart_node_response(f, 10, 100, got, tid));
    EXPECT_EQ(got, ok);
    EXPECT_EQ(tid, 17);
    EXPECT_FALSE(decode_restart_node_response(f, 10, 101, got, tid));
  }
}

}  // namespace
}  // namespace fc::protocol
