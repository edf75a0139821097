// The service-request reassembly (ServiceRequestReceiver, firmware/protocol/service_transfer.hpp:
// classic, single- or multi-frame with the transfer CRC) as the parameter service instantiates it
// (GetSet 11, ExecuteOpcode 10, GetNodeInfo 1; payloads up to kGetSetRequestMaxBytes), and, on the
// same frames, the parameter service itself (firmware/app/parameter_service.hpp) with its
// request decoders, the registry and a storage double, on a stream of arbitrary frames
// (frame_stream.hpp).
//
// Invariants, after every frame:
//   ServiceRequestReceiver
//   - a rejection leaves `out` untouched and `accepted` unchanged; it adds one to at most one
//     verdict counter (unknown_source_frames together with unknown_source_requests for a start
//     frame), plus one to transfer_timeout or dropped_transfer when it also closed the open
//     transfer; a frame that neither completes nor is counted joined the open transfer (a
//     start frame opens a new one) and may only add transfer_timeout or dropped_transfer;
//   - an acceptance adds exactly one to `accepted` (plus at most transfer_timeout or
//     dropped_transfer), comes from an extended request frame to this node from an allowed
//     client of a served service, with an end-of-transfer tail, and holds at most
//     kGetSetRequestMaxBytes;
//   - no counter decreases;
//   - frame accounting per complete transfer: an accepted transfer took exactly
//     transfer_frame_count(length) frames (the ones that joined it and its end frame);
//   - round trip: encode_transfer of the accepted payload with its ID, the service's signature
//     and its transfer ID gives the frames that made it, data bytes and DLC bit for bit, and IDs
//     up to the priority bits: the receiver, like libcanard v0's transfer descriptor (data
//     type, transfer kind, source, destination), does not compare a continuation's priority
//     with its start's; a run comparing whole IDs found such a transfer within 60 s.
//   ParameterService
//   - its transport counters equal the standalone receiver's;
//   - a frame that completes no request gets no answer and changes no service counter;
//   - a completed request is answered (response frames) exactly when its payload decodes
//     (decode_getset_request / decode_execute_opcode_request, an empty GetNodeInfo request),
//     with one more getset_requests / opcode_requests / node_info_requests; otherwise it is
//     refused with one more malformed_requests and no frame; response_encode_failures stays 0;
//   - the answer is a response transfer from this node to the requester, of the request's
//     service, priority and transfer ID, with a valid tail sequence and CRC, whose payload the
//     matching response decoder reads;
//   - every registry value stays inside its descriptor's range (a boolean 0 or 1).
#include <array>
#include <cmath>
#include <cstddef>
#include <cstring>
#include <vector>

#include "firmware/app/parameter_service.hpp"
#include "firmware/protocol/get_node_info.hpp"
#include "firmware/protocol/param_services.hpp"
#include "firmware/protocol/service_transfer.hpp"
#include "tests/fuzz/frame_stream.hpp"

namespace {
using namespace fc::protocol;

constexpr std::uint8_t kOwnNode = kFlightControllerNodeId;
constexpr std::size_t kMaxPayload = kGetSetRequestMaxBytes;
constexpr std::array<ServedService, 3> kServices{{{kParamGetSetServiceId, kParamGetSetSignature},
                                                  {kParamExecuteOpcodeServiceId, kParamExecuteOpcodeSignature},
                                                  {kGetNodeInfoServiceId, kGetNodeInfoSignature}}};
using Receiver = ServiceRequestReceiver<kMaxPayload, kServices.size()>;
using Transfer = ServiceTransfer<kMaxPayload>;

constexpr std::size_t kCounterCount = sizeof(ServiceReceiverCounters) / sizeof(std::uint32_t);
static_assert(sizeof(ServiceReceiverCounters) == kCounterCount * sizeof(std::uint32_t));
constexpr std::size_t index_of(std::size_t offset) { return offset / sizeof(std::uint32_t); }
constexpr std::size_t kAccepted = index_of(offsetof(ServiceReceiverCounters, accepted));
constexpr std::size_t kTimeout = index_of(offsetof(ServiceReceiverCounters, transfer_timeout));
constexpr std::size_t kDropped = index_of(offsetof(ServiceReceiverCounters, dropped_transfer));
constexpr std::size_t kUnknownFrames = index_of(offsetof(ServiceReceiverCounters, unknown_source_frames));
constexpr std::size_t kUnknownRequests = index_of(offsetof(ServiceReceiverCounters, unknown_source_requests));

using CounterArray = std::array<std::uint32_t, kCounterCount>;
template <typename Counters>
std::array<std::uint32_t, sizeof(Counters) / sizeof(std::uint32_t)> as_array(const Counters& c) {
  static_assert(sizeof(Counters) % sizeof(std::uint32_t) == 0);
  std::array<std::uint32_t, sizeof(Counters) / sizeof(std::uint32_t)> a{};
  std::memcpy(a.data(), &c, sizeof c);
  return a;
}

std::uint64_t signature_of(std::uint8_t type) {
  for (const ServedService& s : kServices) {
    if (s.service_type_id == type) return s.signature;
  }
  FUZZ_CHECK(false);
  return 0;
}

bool same_frame_bits(const CanFrame& a, const CanFrame& b) {
  return a.extended == b.extended && a.dlc == b.dlc && (a.id & ~0x1F000000U) == (b.id & ~0x1F000000U) &&
         std::memcmp(a.data.data(), b.data.data(), a.dlc) == 0;
}

/// The harness's view of the transfer being reassembled: the frames that joined it.
struct OpenFrames {
  std::vector<CanFrame> frames;
};

void check_round_trip(const Transfer& t, const std::vector<CanFrame>& made_of) {
  std::array<CanFrame, transfer_frame_count(kMaxPayload)> again{};
  const std::size_t n = encode_transfer(make_service_id(t.id), signature_of(t.id.service_type_id), t.payload.data(),
                                        t.length, t.transfer_id, again);
  FUZZ_CHECK(n == transfer_frame_count(t.length) && n == made_of.size());
  for (std::size_t i = 0; i < n; ++i) {
    CanFrame e = again[i];
    e.extended = true;
    FUZZ_CHECK(same_frame_bits(e, made_of[i]));
  }
}

bool feed_receiver(Receiver& rx, const CanFrame& frame, std::uint64_t t_us, OpenFrames& open, Transfer& out) {
  const CounterArray before = as_array(rx.counters());
  out = Transfer{};
  out.length = 0xDEAD;  // a sentinel a rejection must leave in place
  out.payload[0] = 0xA5;
  const bool accepted = rx.accept(frame, t_us, out);
  const CounterArray after = as_array(rx.counters());
  std::size_t verdicts = 0;
  for (std::size_t i = 0; i < kCounterCount; ++i) {
    FUZZ_CHECK(after[i] >= before[i]);
    if (after[i] == before[i]) continue;
    FUZZ_CHECK(after[i] == before[i] + 1U);
    if (i != kTimeout && i != kDropped && i != kUnknownRequests) ++verdicts;
  }
  FUZZ_CHECK(!(after[kTimeout] != before[kTimeout] && after[kDropped] != before[kDropped]));
  if (after[kUnknownRequests] != before[kUnknownRequests]) FUZZ_CHECK(after[kUnknownFrames] == before[kUnknownFrames] + 1U);
  const TailByte tail = decode_tail_byte(frame.data[frame.dlc == 0 ? 0 : frame.dlc - 1U]);
  if (after[kTimeout] != before[kTimeout] || after[kDropped] != before[kDropped]) open.frames.clear();
  if (!accepted) {
    FUZZ_CHECK(after[kAccepted] == before[kAccepted] && verdicts <= 1U);
    FUZZ_CHECK(out.length == 0xDEAD && out.payload[0] == 0xA5);
    if (verdicts == 0U) {  // joined (or opened) the open transfer
      FUZZ_CHECK(frame.dlc == 8U && !tail.end_of_transfer);
      if (tail.start_of_transfer) open.frames.clear();
      open.frames.push_back(frame);
    } else if (after[kTimeout] == before[kTimeout] && after[kDropped] == before[kDropped]) {
      // A verdict on a frame of the open transfer may have closed it (too long, bad CRC,
      // malformed): the next joining frame must then be a start, which clears the list.
    }
    return false;
  }
  FUZZ_CHECK(after[kAccepted] == before[kAccepted] + 1U && verdicts == 1U);
  ServiceId id{};
  FUZZ_CHECK(frame.extended && decode_service_id(frame.id, id) && id.request);
  FUZZ_CHECK(id.destination_node_id == kOwnNode && id.source_node_id != 0U && tail.end_of_transfer);
  FUZZ_CHECK(out.length <= kMaxPayload && out.id.source_node_id == id.source_node_id &&
             out.id.service_type_id == id.service_type_id && out.transfer_id == tail.transfer_id);
  std::vector<CanFrame> made_of;
  if (!tail.start_of_transfer) made_of = open.frames;
  made_of.push_back(frame);
  open.frames.clear();
  check_round_trip(out, made_of);
  return true;
}

/// The parameter service's storage: succeeds or fails as the fuzzer chose.
struct StorageDouble {
  bool works = true;
  bool save_parameters(const fc::params::ParameterRegistry& /*registry*/) const { return works; }
  bool erase_parameters() const { return works; }
};
using Service = fc::app::ParameterService<StorageDouble>;

/// The response's payload (CRC checked) from its frames; false if the frames are not one transfer.
bool response_payload(const fc::app::ResponseFrames& frames, std::size_t n, std::uint64_t signature,
                      std::uint8_t transfer_id, std::vector<std::uint8_t>& payload) {
  payload.clear();
  for (std::size_t i = 0; i < n; ++i) {
    const CanFrame& f = frames[i];
    if (f.dlc == 0U || f.dlc > 8U) return false;
    const TailByte t = decode_tail_byte(f.data[f.dlc - 1U]);
    if (t.start_of_transfer != (i == 0) || t.end_of_transfer != (i + 1 == n) || t.toggle != (i % 2 == 1) ||
        t.transfer_id != transfer_id) {
      return false;
    }
    for (std::size_t k = 0; k + 1U < f.dlc; ++k) payload.push_back(f.data[k]);
  }
  if (n == 1U) return true;
  if (payload.size() < 2U) return false;
  const auto crc = static_cast<std::uint16_t>(payload[0] | (payload[1] << 8));
  payload.erase(payload.begin(), payload.begin() + 2);
  return transfer_crc(signature, payload.data(), payload.size()) == crc;
}

void check_service(Service& service, const CanFrame& frame, std::uint64_t t_us, const Receiver& rx, bool completed,
                   const Transfer& request, const fc::params::ParameterRegistry& registry) {
  const fc::app::ParameterServiceCounters before = service.counters();
  fc::app::ResponseFrames response{};
  const std::size_t n = service.handle(frame, t_us, response);
  const fc::app::ParameterServiceCounters& c = service.counters();
  FUZZ_CHECK(as_array(service.transport_counters()) == as_array(rx.counters()));
  FUZZ_CHECK(c.response_encode_failures == 0U);
  const auto a = as_array(before);
  const auto b = as_array(c);
  for (std::size_t i = 0; i < a.size(); ++i) FUZZ_CHECK(b[i] >= a[i]);
  if (!completed) {
    FUZZ_CHECK(n == 0U && a == b);
    return;
  }
  const std::uint8_t type = request.id.service_type_id;
  bool decodes = false;
  std::uint32_t answered_before = 0;
  std::uint32_t answered_after = 0;
  if (type == kParamGetSetServiceId) {
    GetSetRequest req;
    decodes = decode_getset_request(request.payload.data(), request.length, req);
    answered_before = before.getset_requests;
    answered_after = c.getset_requests;
  } else if (type == kParamExecuteOpcodeServiceId) {
    ExecuteOpcodeRequest req;
    decodes = decode_execute_opcode_request(request.payload.data(), request.length, req);
    answered_before = before.opcode_requests;
    answered_after = c.opcode_requests;
  } else {
    FUZZ_CHECK(type == kGetNodeInfoServiceId);
    decodes = request.length == 0U;
    answered_before = before.node_info_requests;
    answered_after = c.node_info_requests;
  }
  if (!decodes) {
    FUZZ_CHECK(n == 0U && c.malformed_requests == before.malformed_requests + 1U && answered_after == answered_before);
    return;
  }
  FUZZ_CHECK(n > 0U && answered_after == answered_before + 1U && c.malformed_requests == before.malformed_requests);
  for (std::size_t i = 0; i < n; ++i) {
    ServiceId id{};
    FUZZ_CHECK(response[i].extended && decode_service_id(response[i].id, id) && !id.request);
    FUZZ_CHECK(id.source_node_id == kOwnNode && id.destination_node_id == request.id.source_node_id &&
               id.service_type_id == type && id.priority == request.id.priority);
  }
  std::vector<std::uint8_t> payload;
  FUZZ_CHECK(response_payload(response, n, signature_of(type), request.transfer_id, payload));
  if (type == kParamGetSetServiceId) {
    GetSetResponse resp;
    FUZZ_CHECK(decode_getset_response(payload.data(), payload.size(), resp));
  } else if (type == kParamExecuteOpcodeServiceId) {
    ExecuteOpcodeResponse resp;
    FUZZ_CHECK(decode_execute_opcode_response(payload.data(), payload.size(), resp));
  }
  for (std::size_t i = 0; i < fc::params::ParameterRegistry::size(); ++i) {
    const fc::params::ParameterDescriptor* d = fc::params::ParameterRegistry::descriptor(i);
    const fc::params::ParameterValue v = registry.get(i);
    FUZZ_CHECK(d != nullptr && v.type == d->type);
    if (v.type == fc::params::ParameterType::kReal) {
      FUZZ_CHECK(std::isfinite(v.real) && v.real >= d->min_value && v.real <= d->max_value);
    } else if (v.type == fc::params::ParameterType::kInteger) {
      FUZZ_CHECK(static_cast<float>(v.integer) >= d->min_value && static_cast<float>(v.integer) <= d->max_value);
    } else {
      FUZZ_CHECK(v.integer == 0 || v.integer == 1);
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  fc::fuzz::FuzzInput in(data, size);
  // First byte: armed (bit 0), a failing storage (bit 1), the DroneCAN GUI tool (127) allowed
  // besides the ground station (bit 2).
  const auto config_byte = in.take<std::uint8_t>();
  const bool armed = (config_byte & 1U) != 0;  // read by the registry through its context pointer
  StorageDouble storage{(config_byte & 2U) == 0};
  AllowedClients clients{{kGroundStationNodeId, 0, 0, 0}};
  if ((config_byte & 4U) != 0) clients.node_ids[1] = 127;
  fc::params::ParameterRegistry registry([](const void* armed_flag) { return *static_cast<const bool*>(armed_flag); },
                                         &armed);
  Service service(kOwnNode, registry, storage, clients);
  Receiver rx(kOwnNode, clients, kServices);
  OpenFrames open;
  Transfer request;
  fc::fuzz::FrameStream stream(in, fc::fuzz::kClassicData);
  fc::fuzz::StreamFrame sf;
  while (stream.next(sf)) {
    const CanFrame frame = fc::fuzz::classic_frame(sf);
    const bool completed = feed_receiver(rx, frame, sf.time_us, open, request);
    check_service(service, frame, sf.time_us, rx, completed, request, registry);
  }
  return 0;
}
