// The ppcfc.FlightCommand receiver (firmware/protocol/flight_command.hpp, classic, one frame)
// as fc_node runs it (own node kFlightControllerNodeId, commands from kGroundStationNodeId) and,
// on the same frames, decode_node_status (firmware/protocol/node_status.hpp) from any node, on a
// stream of arbitrary frames (frame_stream.hpp).
//
// Invariants, after every frame:
//   FlightCommand
//   - every frame adds exactly one to exactly one status count, the one last_status() names;
//     no count decreases;
//   - a rejection leaves `out` untouched;
//   - kOk only for an extended message frame of type 20402 from the ground station, DLC 8,
//     a single-frame tail with toggle 0, for this node, kind < 9, reference < 5, every
//     position code in -8191..8191, and not the last accepted transfer ID within 2 s of its
//     acceptance (the harness keeps its own copy of that state); kRetransmission exactly
//     when an otherwise valid command repeats it;
//   - round trip: an accepted command re-encoded by encode_flight_command with its transfer ID
//     gives the frame's 8 bytes back bit for bit, and the frame's ID with its priority.
//   NodeStatus
//   - true only for an extended message frame of type 341 within 29 bits, DLC 8, single-frame
//     tail; false leaves the output untouched; re-encoding with the frame's transfer ID and
//     source gives its 8 bytes and (with its priority) its ID back bit for bit.
#include <array>
#include <cstddef>
#include <cstring>

#include "firmware/protocol/flight_command.hpp"
#include "firmware/protocol/node_status.hpp"
#include "tests/fuzz/frame_stream.hpp"

namespace {
using namespace fc::protocol;
using S = FlightCommandDecodeStatus;

using CountArray = std::array<std::uint32_t, kFlightCommandDecodeStatusCount>;
CountArray counts_of(const FlightCommandReceiver& rx) {
  CountArray a{};
  for (std::size_t i = 0; i < a.size(); ++i) a[i] = rx.count(static_cast<S>(i));
  return a;
}

bool same_command(const FlightCommandMessage& a, const FlightCommandMessage& b) {
  return a.target_node_id == b.target_node_id && a.kind == b.kind && a.reference == b.reference &&
         a.position_code == b.position_code;
}

/// The harness's own model of the retransmission state.
struct LastAccepted {
  bool present = false;
  std::uint8_t transfer_id = 0;
  std::uint64_t time_us = 0;
  bool repeats(std::uint8_t tid, std::uint64_t now_us) const {
    return present && now_us >= time_us && now_us - time_us < kFlightCommandTransferIdTimeoutUs && tid == transfer_id;
  }
};

/// Whether the frame is a valid command for this node, ignoring the retransmission check.
bool valid_command(const CanFrame& frame) {
  if (!frame.extended || frame.dlc != kFlightCommandDlc) return false;
  const CanIdFields id = decode_can_id(frame.id);
  if (!id.fits_29_bits || id.service_not_message || id.data_type_id != kFlightCommandDataTypeId) return false;
  if (id.source_node_id != kGroundStationNodeId) return false;
  const TailByte tail = decode_tail_byte(frame.data[7]);
  if (!tail.start_of_transfer || !tail.end_of_transfer || tail.toggle) return false;
  const std::uint8_t* p = frame.data.data();
  if (dsdl_read_unsigned(p, 7, 0, 7) != kFlightControllerNodeId) return false;
  if (dsdl_read_unsigned(p, 7, 7, 4) >= kFlightCommandKindCount) return false;
  if (dsdl_read_unsigned(p, 7, 11, 3) >= kFlightCommandReferenceCount) return false;
  for (std::size_t i = 0; i < 3; ++i) {
    if (dsdl_read_signed(p, 7, 14 + 14 * i, 14) == kFlightCommandPositionInvalidCode) return false;
  }
  return true;
}

void feed_command(FlightCommandReceiver& rx, const CanFrame& frame, std::uint64_t t_us, LastAccepted& last) {
  const CountArray before = counts_of(rx);
  FlightCommandMessage out;
  out.target_node_id = 0xA5;  // a sentinel a rejection must leave in place
  out.position_code = {-8192, 1234, -8192};
  const FlightCommandMessage out_before = out;
  const bool accepted = rx.accept(frame, t_us, out);
  const CountArray after = counts_of(rx);
  std::size_t changed = 0;
  for (std::size_t i = 0; i < after.size(); ++i) {
    FUZZ_CHECK(after[i] >= before[i]);
    if (after[i] == before[i]) continue;
    FUZZ_CHECK(after[i] == before[i] + 1U && static_cast<S>(i) == rx.last_status());
    ++changed;
  }
  FUZZ_CHECK(changed == 1U);
  FUZZ_CHECK(accepted == (rx.last_status() == S::kOk));
  const bool valid = valid_command(frame);
  const std::uint8_t tid = decode_tail_byte(frame.data[7]).transfer_id;
  FUZZ_CHECK((rx.last_status() == S::kRetransmission) == (valid && last.repeats(tid, t_us)));
  FUZZ_CHECK(accepted == (valid && !last.repeats(tid, t_us)));
  if (!accepted) {
    FUZZ_CHECK(same_command(out, out_before));
    return;
  }
  FUZZ_CHECK(out.target_node_id == kFlightControllerNodeId && out.kind < kFlightCommandKindCount &&
             out.reference < kFlightCommandReferenceCount);
  for (const std::int16_t c : out.position_code) {
    FUZZ_CHECK(c > kFlightCommandPositionInvalidCode && c <= kFlightCommandPositionMaxCode);
  }
  const CanFrame again = encode_flight_command(out, tid, kGroundStationNodeId);
  const std::uint8_t priority = decode_can_id(frame.id).priority;
  FUZZ_CHECK(again.extended && again.dlc == frame.dlc);
  FUZZ_CHECK(make_message_id(priority, kFlightCommandDataTypeId, kGroundStationNodeId) == frame.id);
  FUZZ_CHECK(std::memcmp(again.data.data(), frame.data.data(), kFlightCommandDlc) == 0);
  last = LastAccepted{true, tid, t_us};
}

bool same_status(const NodeStatusMessage& a, const NodeStatusMessage& b) {
  return a.uptime_s == b.uptime_s && a.health == b.health && a.mode == b.mode && a.sub_mode == b.sub_mode &&
         a.vendor_specific_status_code == b.vendor_specific_status_code;
}

void check_node_status(const CanFrame& frame) {
  NodeStatusMessage out;
  out.uptime_s = 0xDEADBEEFU;  // a sentinel a rejection must leave in place
  out.vendor_specific_status_code = 0xBEEF;
  const NodeStatusMessage out_before = out;
  std::uint8_t from = 0xFF;
  const CanIdFields id = decode_can_id(frame.id);
  const TailByte tail = decode_tail_byte(frame.data[7]);
  const bool expected = frame.extended && frame.dlc == kNodeStatusDlc && id.fits_29_bits && !id.service_not_message &&
                        id.data_type_id == kNodeStatusDataTypeId && tail.start_of_transfer && tail.end_of_transfer &&
                        !tail.toggle;
  const bool decoded = decode_node_status(frame, 0, out, &from);
  FUZZ_CHECK(decoded == expected);
  if (!decoded) {
    FUZZ_CHECK(same_status(out, out_before) && from == 0xFF);
    return;
  }
  FUZZ_CHECK(from == id.source_node_id && out.sub_mode <= 7U);
  const CanFrame again = encode_node_status(out, tail.transfer_id, from);
  FUZZ_CHECK(make_message_id(id.priority, kNodeStatusDataTypeId, from) == frame.id);
  FUZZ_CHECK(std::memcmp(again.data.data(), frame.data.data(), kNodeStatusDlc) == 0);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  fc::fuzz::FuzzInput in(data, size);
  FlightCommandReceiver rx(kFlightControllerNodeId, kGroundStationNodeId);
  LastAccepted last;
  fc::fuzz::FrameStream stream(in, fc::fuzz::kClassicData);
  fc::fuzz::StreamFrame sf;
  while (stream.next(sf)) {
    const CanFrame frame = fc::fuzz::classic_frame(sf);
    feed_command(rx, frame, sf.time_us, last);
    check_node_status(frame);
  }
  return 0;
}
