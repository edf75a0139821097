// The uavcan.equipment.esc.Status receiver (firmware/protocol/esc_status_receiver.hpp,
// classic, three frames with the transfer CRC) and, on the same frames, the RestartNode
// request decoder (firmware/protocol/restart_node.hpp) with fc_node's judge of it
// (firmware/app/restart_node_service.hpp), on a stream of arbitrary frames (frame_stream.hpp).
//
// Invariants, after every frame:
//   esc.Status
//   - a rejection (accept() false) leaves `out`, the statuses stored so far (one per
//     esc_index, as a user keeps them) and `accepted` / `not_measured_values` untouched; it
//     adds one to at most one verdict counter, plus one to transfer_timeout or missing_frame
//     when it also dropped the open transfer, and changes no other counter;
//   - an acceptance adds exactly one to `accepted` (and one to `not_measured_values` iff a
//     value is NaN), nothing else; it comes from an extended frame of DLC 3 (the end of a
//     16-byte stream) and stores esc_index < esc_count, voltage and temperature NaN or in
//     [0, 65504] (float16's largest), current NaN or within +-65504, rpm an int18, power
//     rating <= 127;
//   - no counter decreases; not_measured_values <= accepted;
//   - frame accounting (check_frame_accounting, frame_stream.hpp): every frame fed is
//     counted on its own (id, source, DLC, missing start, wrong toggle), or belongs to a
//     transfer that was counted (3 frames for accepted / bad CRC / transfer ID / unknown ESC
//     index / invalid value, 1-2 for a missing frame or timeout, 1-3 for a malformed one), or
//     to the open transfer (0-2 frames);
//   - round trip: an accepted status re-encoded by encode_esc_status with its transfer ID
//     gives three frames (DLC 8, 8, 3) a fresh receiver accepts, to the same values bit for
//     bit (a NaN to a NaN: float16 keeps no NaN payload).
//   RestartNode
//   - kOk only for an extended service request of type 5 to this node from a node other
//     than 0, DLC 6, a single-frame tail with toggle 0, a magic below 2^40; re-encoding it
//     (encode_restart_node_request with its magic, transfer ID, source and priority) gives
//     the frame's ID and its 6 bytes back;
//   - the service says kNotMine exactly when the decoder says "not a restart request", and
//     then counts nothing; otherwise exactly one of its counters grows by one: malformed for
//     a malformed frame, unknown_source for a well-formed one from a node not allowed,
//     refused_bad_magic for any other magic, refused_armed when armed, else accepted;
//   - a refusal or an acceptance answers with a response frame that decode_restart_node_response
//     reads as from this node to the requester, with the request's transfer ID and priority,
//     ok exactly for kAccepted.
#include <array>
#include <cmath>
#include <cstddef>
#include <cstring>

#include "firmware/app/restart_node_service.hpp"
#include "firmware/protocol/esc_status_receiver.hpp"
#include "firmware/protocol/flight_command.hpp"
#include "firmware/protocol/restart_node.hpp"
#include "tests/fuzz/frame_stream.hpp"

namespace {
using namespace fc::protocol;

constexpr float kFloat16Max = 65504.0F;
constexpr std::size_t kCounterCount = sizeof(EscStatusReceiverCounters) / sizeof(std::uint32_t);
static_assert(sizeof(EscStatusReceiverCounters) == kCounterCount * sizeof(std::uint32_t));
constexpr std::size_t kAcceptedIndex = offsetof(EscStatusReceiverCounters, accepted) / sizeof(std::uint32_t);
constexpr std::size_t kNotMeasuredIndex =
    offsetof(EscStatusReceiverCounters, not_measured_values) / sizeof(std::uint32_t);
constexpr std::size_t kMissingFrameIndex = offsetof(EscStatusReceiverCounters, missing_frame) / sizeof(std::uint32_t);
constexpr std::size_t kTimeoutIndex = offsetof(EscStatusReceiverCounters, transfer_timeout) / sizeof(std::uint32_t);
/// fc_node's RestartNode clients (parameter_service.hpp's kDefaultParameterClients).
constexpr AllowedClients kClients{{kGroundStationNodeId, 0, 0, 0}};

using CounterArray = std::array<std::uint32_t, kCounterCount>;
CounterArray as_array(const EscStatusReceiverCounters& c) {
  CounterArray a{};
  std::memcpy(a.data(), &c, sizeof c);
  return a;
}

bool same_float(float a, float b) {
  return (std::isnan(a) && std::isnan(b)) || std::memcmp(&a, &b, sizeof a) == 0;
}
// Field by field: the struct's padding is not a value.
bool same_status(const EscStatusMessage& a, const EscStatusMessage& b) {
  return a.error_count == b.error_count && same_float(a.voltage_v, b.voltage_v) &&
         same_float(a.current_a, b.current_a) && same_float(a.temperature_k, b.temperature_k) && a.rpm == b.rpm &&
         a.power_rating_pct == b.power_rating_pct && a.esc_index == b.esc_index;
}
bool nan_or_within(float v, float lo, float hi) { return std::isnan(v) || (v >= lo && v <= hi); }

/// What a user of the receiver keeps: the latest status of each ESC.
struct Stored {
  std::array<EscStatusMessage, kEscIndexMax + 1U> status{};
  std::array<bool, kEscIndexMax + 1U> present{};
  bool operator==(const Stored& o) const {
    for (std::size_t i = 0; i < status.size(); ++i) {
      if (present[i] != o.present[i] || !same_status(status[i], o.status[i])) return false;
    }
    return true;
  }
};

void check_accepted_values(const EscStatusMessage& m, const EscStatusReceiverConfig& config) {
  FUZZ_CHECK(m.esc_index < config.esc_count);
  FUZZ_CHECK(nan_or_within(m.voltage_v, 0.0F, kFloat16Max));
  FUZZ_CHECK(nan_or_within(m.temperature_k, 0.0F, kFloat16Max));
  FUZZ_CHECK(nan_or_within(m.current_a, -kFloat16Max, kFloat16Max));
  FUZZ_CHECK(m.rpm >= -kEscRpmMax - 1 && m.rpm <= kEscRpmMax);
  FUZZ_CHECK(m.power_rating_pct <= kEscPowerRatingMaxPct);
}

void check_round_trip(const EscStatusMessage& m, std::uint8_t transfer_id, const EscStatusReceiverConfig& config) {
  EscStatusFrames frames{};
  FUZZ_CHECK(encode_esc_status(m, transfer_id, config.source_node_id, frames) == kEscStatusFrameCount);
  FUZZ_CHECK(frames[0].dlc == 8U && frames[1].dlc == 8U && frames[2].dlc == 3U);
  EscStatusReceiver fresh(config);
  EscStatusMessage again{};
  FUZZ_CHECK(!fresh.accept(frames[0], 0, again) && !fresh.accept(frames[1], 0, again));
  FUZZ_CHECK(fresh.accept(frames[2], 0, again));
  FUZZ_CHECK(same_status(again, m));
}

bool feed_esc(EscStatusReceiver& rx, const CanFrame& frame, std::uint64_t t_us, Stored& stored) {
  const CounterArray before = as_array(rx.counters());
  const Stored stored_before = stored;
  EscStatusMessage out{};
  out.error_count = 0xDEADBEEFU;  // a sentinel a rejection must leave in place
  const EscStatusMessage out_before = out;
  const bool accepted = rx.accept(frame, t_us, out);
  const CounterArray after = as_array(rx.counters());
  std::size_t changed = 0;
  bool dropped_open = false;
  for (std::size_t i = 0; i < kCounterCount; ++i) {
    FUZZ_CHECK(after[i] >= before[i]);  // no counter decreases
    if (after[i] == before[i]) continue;
    FUZZ_CHECK(after[i] == before[i] + 1U);
    ++changed;
    dropped_open = dropped_open || i == kMissingFrameIndex || i == kTimeoutIndex;
  }
  FUZZ_CHECK(rx.counters().not_measured_values <= rx.counters().accepted);
  if (accepted) {
    FUZZ_CHECK(after[kAcceptedIndex] == before[kAcceptedIndex] + 1U);
    const bool has_nan = std::isnan(out.voltage_v) || std::isnan(out.current_a) || std::isnan(out.temperature_k);
    FUZZ_CHECK(after[kNotMeasuredIndex] == before[kNotMeasuredIndex] + (has_nan ? 1U : 0U));
    FUZZ_CHECK(changed == (has_nan ? 2U : 1U));
    FUZZ_CHECK(frame.extended && frame.dlc == 3U && decode_tail_byte(frame.data[2]).end_of_transfer);
    check_accepted_values(out, rx.config());
    check_round_trip(out, decode_tail_byte(frame.data[2]).transfer_id, rx.config());
    stored.status[out.esc_index] = out;
    stored.present[out.esc_index] = true;
  } else {
    FUZZ_CHECK(after[kAcceptedIndex] == before[kAcceptedIndex]);
    FUZZ_CHECK(after[kNotMeasuredIndex] == before[kNotMeasuredIndex]);
    FUZZ_CHECK(same_status(out, out_before) && stored == stored_before);
    FUZZ_CHECK(changed <= 1U || (changed == 2U && dropped_open));
  }
  return accepted;
}

fc::fuzz::TransferVerdicts verdicts(const EscStatusReceiverCounters& c) {
  fc::fuzz::TransferVerdicts v;
  v.own = std::uint64_t{c.not_extended} + c.unknown_id + c.wrong_source_node + c.wrong_dlc + c.missing_start +
          c.wrong_toggle;
  v.whole = std::uint64_t{c.accepted} + c.bad_crc + c.duplicate_transfer_id + c.stale_transfer_id +
            c.unknown_esc_index + c.invalid_value;
  v.dropped_short = std::uint64_t{c.missing_frame} + c.transfer_timeout;
  v.malformed = c.malformed_transfer;
  return v;
}

std::uint32_t counter_sum(const fc::app::RestartNodeCounters& c) {
  return c.accepted + c.refused_armed + c.refused_bad_magic + c.unknown_source + c.malformed;
}

void check_restart(fc::app::RestartNodeService& service, const CanFrame& frame, bool armed) {
  using fc::app::RestartDecision;
  constexpr std::uint8_t own = kFlightControllerNodeId;
  RestartNodeRequest r;
  const RestartRequestDecode decoded = decode_restart_node_request(frame, own, r);
  if (decoded == RestartRequestDecode::kOk) {
    FUZZ_CHECK(frame.extended && frame.dlc == kRestartNodeRequestDlc);
    FUZZ_CHECK(r.id.request && r.id.service_type_id == kRestartNodeServiceId && r.id.destination_node_id == own);
    FUZZ_CHECK(r.id.source_node_id != 0U && r.magic < (std::uint64_t{1} << 40U));
    const CanFrame again = encode_restart_node_request(r.magic, own, r.transfer_id, r.id.source_node_id, r.id.priority);
    FUZZ_CHECK(again.id == frame.id && again.dlc == frame.dlc);
    FUZZ_CHECK(std::memcmp(again.data.data(), frame.data.data(), kRestartNodeRequestDlc) == 0);
  }
  const fc::app::RestartNodeCounters before = service.counters();
  CanFrame response{};
  const RestartDecision decision = service.handle(frame, armed, response);
  const fc::app::RestartNodeCounters& c = service.counters();
  FUZZ_CHECK((decision == RestartDecision::kNotMine) == (decoded == RestartRequestDecode::kNotRestartRequest));
  FUZZ_CHECK(counter_sum(c) == counter_sum(before) + (decision == RestartDecision::kNotMine ? 0U : 1U));
  if (decoded == RestartRequestDecode::kMalformed) {
    FUZZ_CHECK(decision == RestartDecision::kIgnored && c.malformed == before.malformed + 1U);
  }
  if (decoded != RestartRequestDecode::kOk) return;
  if (!kClients.contains(r.id.source_node_id)) {
    FUZZ_CHECK(decision == RestartDecision::kIgnored && c.unknown_source == before.unknown_source + 1U);
    return;
  }
  if (r.magic != kRestartNodeMagic) {
    FUZZ_CHECK(decision == RestartDecision::kRefused && c.refused_bad_magic == before.refused_bad_magic + 1U);
  } else if (armed) {
    FUZZ_CHECK(decision == RestartDecision::kRefused && c.refused_armed == before.refused_armed + 1U);
  } else {
    FUZZ_CHECK(decision == RestartDecision::kAccepted && c.accepted == before.accepted + 1U);
  }
  bool ok = !(decision == RestartDecision::kAccepted);
  std::uint8_t transfer_id = 0xFF;
  FUZZ_CHECK(decode_restart_node_response(response, own, r.id.source_node_id, ok, transfer_id));
  FUZZ_CHECK(ok == (decision == RestartDecision::kAccepted) && transfer_id == r.transfer_id);
  ServiceId response_id{};
  FUZZ_CHECK(decode_service_id(response.id, response_id) && response_id.priority == r.id.priority);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  fc::fuzz::FuzzInput in(data, size);
  // First byte: a short transfer timeout sometimes (bit 0, the rest its length), no
  // transfer-ID window (bit 7). Second: another ESC count (bit 0; 0..31 from the rest),
  // the vehicle armed for RestartNode (bit 7).
  EscStatusReceiverConfig config;
  const auto config_byte = in.take<std::uint8_t>();
  if ((config_byte & 1U) != 0) config.transfer_timeout_us = 100U * (config_byte >> 1U);
  if ((config_byte & 0x80U) != 0) config.transfer_id_timeout_us = 0;
  const auto node_byte = in.take<std::uint8_t>();
  if ((node_byte & 1U) != 0) config.esc_count = static_cast<std::uint8_t>((node_byte >> 1U) & 0x1FU);
  const bool armed = (node_byte & 0x80U) != 0;
  EscStatusReceiver rx(config);
  fc::app::RestartNodeService restart(kFlightControllerNodeId, kClients);
  Stored stored;
  fc::fuzz::FrameStream stream(in, fc::fuzz::kClassicData);
  fc::fuzz::StreamFrame sf;
  while (stream.next(sf)) {
    const CanFrame frame = fc::fuzz::classic_frame(sf);
    feed_esc(rx, frame, sf.time_us, stored);
    fc::fuzz::check_frame_accounting(stream.frames(), verdicts(rx.counters()), kEscStatusFrameCount);
    check_restart(restart, frame, armed);
  }
  return 0;
}
