// The parameter service end to end at the frame level: a ground tool's GetSet and
// ExecuteOpcode requests as CAN frames in, the node's responses decoded; every parameter
// listed by index; a set refused while armed; malformed requests and unknown nodes counted
// and not answered; save, then a restart (new registry, new store, the same flash) reads the
// values back.
#include <gtest/gtest.h>

#include <vector>

#include "firmware/app/parameter_service.hpp"
#include "firmware/parameters/apply_parameters.hpp"
#include "firmware/protocol/transfer_id.hpp"
#include "tests/unit/stm32f4_flash_model.hpp"

namespace {

using namespace fc::protocol;
using fc::app::FlashParameterStorage;
using fc::app::ParameterService;
using fc::app::ResponseFrames;
using fc::params::ParameterId;
using fc::params::ParameterRegistry;
using fc::params::ParameterStore;
using fc::params::SetResult;
using flash_model::Stm32f4FlashModel;

constexpr std::uint8_t kNode = kFlightControllerNodeId;
constexpr std::uint8_t kTool = kGroundStationNodeId;
constexpr fc::params::StoreConfig kConfig{10, 11, 1000};

/// A ground tool: encodes requests into frames and reassembles the node's responses.
struct Tool {
  std::uint8_t node = kTool;
  std::uint8_t transfer_id = 0;

  std::vector<CanFrame> request(std::uint8_t service, std::uint64_t signature, const std::uint8_t* p, std::size_t n) {
    std::array<CanFrame, 40> frames{};
    const std::size_t count = encode_transfer(make_service_id(ServiceId{30, service, true, kNode, node}), signature,
                                              p, n, transfer_id, frames);
    transfer_id = next_transfer_id(transfer_id);
    return std::vector<CanFrame>(frames.begin(), frames.begin() + count);
  }
  std::vector<CanFrame> getset(const GetSetRequest& req) {
    std::uint8_t buf[kGetSetRequestMaxBytes]{};
    const std::size_t n = encode_getset_request(req, buf, sizeof buf);
    return request(kParamGetSetServiceId, kParamGetSetSignature, buf, n);
  }
  std::vector<CanFrame> opcode(std::uint8_t op) {
    std::uint8_t buf[kExecuteOpcodeBytes]{};
    encode_execute_opcode_request(ExecuteOpcodeRequest{op, 0}, buf, sizeof buf);
    return request(kParamExecuteOpcodeServiceId, kParamExecuteOpcodeSignature, buf, sizeof buf);
  }
};

/// Reassembles a response transfer (test side: the frames are known to be one transfer).
std::vector<std::uint8_t> response_payload(const ResponseFrames& frames, std::size_t n, std::uint8_t expect_service,
                                           std::uint8_t expect_tid) {
  std::vector<std::uint8_t> bytes;
  for (std::size_t i = 0; i < n; ++i) {
    ServiceId id;
    EXPECT_TRUE(decode_service_id(frames[i].id, id));
    EXPECT_FALSE(id.request);
    EXPECT_EQ(id.service_type_id, expect_service);
    EXPECT_EQ(id.source_node_id, kNode);
    EXPECT_EQ(id.destination_node_id, kTool);
    const TailByte tail = decode_tail_byte(frames[i].data[frames[i].dlc - 1U]);
    EXPECT_EQ(tail.transfer_id, expect_tid);
    EXPECT_EQ(tail.start_of_transfer, i == 0);
    EXPECT_EQ(tail.end_of_transfer, i + 1 == n);
    EXPECT_EQ(tail.toggle, (i % 2) == 1);
    bytes.insert(bytes.end(), frames[i].data.begin(), frames[i].data.begin() + frames[i].dlc - 1);
  }
  if (n > 1) {
    const std::uint16_t crc = static_cast<std::uint16_t>(bytes[0] | (bytes[1] << 8));
    bytes.erase(bytes.begin(), bytes.begin() + 2);
    const std::uint64_t sig = expect_service == kParamGetSetServiceId ? kParamGetSetSignature
                              : expect_service == kGetNodeInfoServiceId ? kGetNodeInfoSignature
                                                                        : kParamExecuteOpcodeSignature;
    EXPECT_EQ(transfer_crc(sig, bytes.data(), bytes.size()), crc);
  }
  return bytes;
}

template <typename Service>
std::size_t feed(Service& s, const std::vector<CanFrame>& frames, ResponseFrames& out) {
  std::size_t n = 0;
  for (const CanFrame& f : frames) n = s.handle(f, 0, out);
  return n;
}

struct Node {
  explicit Node(Stm32f4FlashModel& flash, const bool* armed)
      : registry([](const void* c) { return *static_cast<const bool*>(c); }, armed),
        store(flash, kConfig),
        storage(store),
        service(kNode, registry, storage) {
    store.load(registry);
  }
  ParameterRegistry registry;
  ParameterStore<Stm32f4FlashModel> store;
  FlashParameterStorage<Stm32f4FlashModel> storage;
  ParameterService<FlashParameterStorage<Stm32f4FlashModel>> service;
};

GetSetResponse getset(Node& node, Tool& tool, const GetSetRequest& req) {
  ResponseFrames out{};
  const std::uint8_t tid = tool.transfer_id;
  const std::size_t n = feed(node.service, tool.getset(req), out);
  EXPECT_GT(n, 0U);
  const auto bytes = response_payload(out, n, kParamGetSetServiceId, tid);
  GetSetResponse resp;
  EXPECT_TRUE(decode_getset_response(bytes.data(), bytes.size(), resp));
  return resp;
}

GetSetRequest by_name(std::string_view name) {
  GetSetRequest r;
  r.name = ParamName::of(name);
  return r;
}

TEST(ParameterService, ListsEveryParameterByIndexThenAnEmptyEnd) {
  Stm32f4FlashModel flash;
  bool armed = false;
  Node node(flash, &armed);
  Tool tool;
  for (std::size_t i = 0; i <= ParameterRegistry::size(); ++i) {
    GetSetRequest req;
    req.index = static_cast<std::uint16_t>(i);
    const GetSetResponse r = getset(node, tool, req);
    const auto* d = ParameterRegistry::descriptor(i);
    if (d == nullptr) {
      EXPECT_EQ(r.value.tag, ParamValueTag::kEmpty);
      EXPECT_EQ(r.name.length, 0);
      continue;
    }
    EXPECT_EQ(r.name.view(), d->name);
    switch (d->type) {
      case fc::params::ParameterType::kReal:
        EXPECT_EQ(r.value.tag, ParamValueTag::kReal);
        EXPECT_EQ(r.value.real, static_cast<float>(d->default_value));
        EXPECT_EQ(r.max_value.real, static_cast<float>(d->max_value));
        EXPECT_EQ(r.min_value.real, static_cast<float>(d->min_value));
        break;
      case fc::params::ParameterType::kInteger:
        EXPECT_EQ(r.value.tag, ParamValueTag::kInteger);
        EXPECT_EQ(r.value.integer, static_cast<std::int64_t>(d->default_value));
        EXPECT_EQ(r.max_value.integer, static_cast<std::int64_t>(d->max_value));
        break;
      case fc::params::ParameterType::kBoolean:
        EXPECT_EQ(r.value.tag, ParamValueTag::kBoolean);
        EXPECT_EQ(r.max_value.tag, NumericValueTag::kEmpty);
        break;
    }
    EXPECT_EQ(r.default_value.tag, r.value.tag);
  }
  EXPECT_EQ(node.service.counters().getset_requests, ParameterRegistry::size() + 1);
  EXPECT_EQ(node.service.counters().getset_unknown, 1U);
}

TEST(ParameterService, SetByNameWhileDisarmedRefusedWhileArmed) {
  Stm32f4FlashModel flash;
  bool armed = false;
  Node node(flash, &armed);
  Tool tool;
  GetSetRequest req = by_name("fm.link_hold_s");
  req.value.tag = ParamValueTag::kReal;
  req.value.real = 25.0F;
  EXPECT_EQ(getset(node, tool, req).value.real, 25.0F);
  armed = true;
  req.value.real = 40.0F;
  const GetSetResponse refused = getset(node, tool, req);
  EXPECT_EQ(refused.value.real, 25.0F);  // unchanged: the client sees the refusal
  EXPECT_EQ(node.registry.counters().count(SetResult::kArmed), 1U);
  // Save refused while armed too.
  ResponseFrames out{};
  const std::uint8_t tid = tool.transfer_id;
  const std::size_t n = feed(node.service, tool.opcode(kOpcodeSave), out);
  const auto bytes = response_payload(out, n, kParamExecuteOpcodeServiceId, tid);
  ExecuteOpcodeResponse resp;
  ASSERT_TRUE(decode_execute_opcode_response(bytes.data(), bytes.size(), resp));
  EXPECT_FALSE(resp.ok);
  EXPECT_EQ(node.service.counters().opcode_refused_armed, 1U);
  EXPECT_EQ(flash.erases, 0U);
}

TEST(ParameterService, WrongTypeOutOfRangeAndUnknownAreRefusedAndCounted) {
  Stm32f4FlashModel flash;
  bool armed = false;
  Node node(flash, &armed);
  Tool tool;
  GetSetRequest req = by_name("ctl.gate.accept_after");
  req.value.tag = ParamValueTag::kReal;  // an integer parameter
  req.value.real = 5.0F;
  EXPECT_EQ(getset(node, tool, req).value.integer, 3);
  req.value.tag = ParamValueTag::kString;
  req.value.string_length = 1;
  EXPECT_EQ(getset(node, tool, req).value.integer, 3);
  req.value.tag = ParamValueTag::kInteger;
  req.value.integer = 1LL << 40;  // beyond int32 and the range
  EXPECT_EQ(getset(node, tool, req).value.integer, 3);
  req.value.integer = 0;  // below min 1
  EXPECT_EQ(getset(node, tool, req).value.integer, 3);
  GetSetRequest unknown = by_name("no.such");
  unknown.value.tag = ParamValueTag::kReal;
  const GetSetResponse u = getset(node, tool, unknown);
  EXPECT_EQ(u.value.tag, ParamValueTag::kEmpty);
  EXPECT_EQ(u.name.length, 0);
  const auto& c = node.registry.counters();
  EXPECT_EQ(c.count(SetResult::kWrongType), 2U);
  EXPECT_EQ(c.count(SetResult::kOutOfRange), 2U);
  EXPECT_EQ(c.count(SetResult::kUnknownParameter), 1U);
  EXPECT_EQ(c.count(SetResult::kOk), 0U);
}

TEST(ParameterService, MalformedRequestsAndUnknownNodesGetNoAnswerAndACount) {
  Stm32f4FlashModel flash;
  bool armed = false;
  Node node(flash, &armed);
  Tool tool;
  ResponseFrames out{};
  // A GetSet payload with union tag 7.
  const std::uint8_t bad_getset[2] = {0x00, 0x07};
  EXPECT_EQ(feed(node.service, tool.request(kParamGetSetServiceId, kParamGetSetSignature, bad_getset, 2), out), 0U);
  // An ExecuteOpcode of 3 bytes.
  const std::uint8_t short_opcode[3] = {0, 0, 0};
  EXPECT_EQ(feed(node.service,
                 tool.request(kParamExecuteOpcodeServiceId, kParamExecuteOpcodeSignature, short_opcode, 3), out),
            0U);
  // A GetNodeInfo request with a byte in it.
  const std::uint8_t one = 1;
  EXPECT_EQ(feed(node.service, tool.request(kGetNodeInfoServiceId, kGetNodeInfoSignature, &one, 1), out), 0U);
  EXPECT_EQ(node.service.counters().malformed_requests, 3U);
  // A well-formed set from node 55 (not an allowed client) and from the DroneCAN GUI tool's 127.
  for (const std::uint8_t stranger : {std::uint8_t{55}, std::uint8_t{127}}) {
    Tool other{stranger, 0};
    GetSetRequest req = by_name("fm.link_hold_s");
    req.value.tag = ParamValueTag::kReal;
    req.value.real = 30.0F;
    EXPECT_EQ(feed(node.service, other.getset(req), out), 0U);
  }
  EXPECT_EQ(node.service.transport_counters().unknown_source_requests, 2U);
  EXPECT_EQ(node.registry.get(ParameterId::kLinkHold).real, 10.0F);
  // An unknown opcode: answered with ok = false, counted.
  const std::uint8_t tid = tool.transfer_id;
  const std::size_t n = feed(node.service, tool.opcode(9), out);
  const auto bytes = response_payload(out, n, kParamExecuteOpcodeServiceId, tid);
  ExecuteOpcodeResponse resp;
  ASSERT_TRUE(decode_execute_opcode_response(bytes.data(), bytes.size(), resp));
  EXPECT_FALSE(resp.ok);
  EXPECT_EQ(node.service.counters().opcode_unknown, 1U);
}

TEST(ParameterService, AListedClientIsServed) {
  Stm32f4FlashModel flash;
  bool armed = false;
  ParameterRegistry registry;
  ParameterStore<Stm32f4FlashModel> store(flash, kConfig);
  FlashParameterStorage<Stm32f4FlashModel> storage(store);
  ParameterService service(kNode, registry, storage, AllowedClients{{kTool, 127, 0, 0}});
  Tool gui{127, 0};
  ResponseFrames out{};
  EXPECT_GT(feed(service, gui.getset(by_name("ctl.law")), out), 0U);
  (void)armed;
}

TEST(ParameterService, GetNodeInfoIsAnswered) {
  Stm32f4FlashModel flash;
  bool armed = false;
  Node node(flash, &armed);
  NodeInfo info;
  info.status.uptime_s = 12;
  set_node_name(info, "org.ppcfc.fc");
  node.service.set_node_info(info);
  Tool tool;
  ResponseFrames out{};
  const std::uint8_t tid = tool.transfer_id;
  const std::size_t n = feed(node.service, tool.request(kGetNodeInfoServiceId, kGetNodeInfoSignature, nullptr, 0), out);
  ASSERT_EQ(n, transfer_frame_count(41 + 12));
  const auto bytes = response_payload(out, n, kGetNodeInfoServiceId, tid);
  ASSERT_EQ(bytes.size(), 41U + 12U);
  EXPECT_EQ(bytes[0], 12);
  EXPECT_EQ(std::string(bytes.begin() + 41, bytes.end()), "org.ppcfc.fc");
}

TEST(ParameterService, SavedParametersAreReadBackAfterARestart) {
  Stm32f4FlashModel flash;
  bool armed = false;
  {
    Node node(flash, &armed);
    Tool tool;
    GetSetRequest a = by_name("ctl.att.k_rate_roll_1_s");
    a.value.tag = ParamValueTag::kReal;
    a.value.real = 7.5F;
    getset(node, tool, a);
    GetSetRequest b = by_name("ctl.gate.accept_after");
    b.value.tag = ParamValueTag::kInteger;
    b.value.integer = 5;
    getset(node, tool, b);
    GetSetRequest c = by_name("ctl.hdo.constant_mode");
    c.value.tag = ParamValueTag::kBoolean;
    c.value.boolean = 0;
    getset(node, tool, c);
    ResponseFrames out{};
    const std::uint8_t tid = tool.transfer_id;
    const std::size_t n = feed(node.service, tool.opcode(kOpcodeSave), out);
    const auto bytes = response_payload(out, n, kParamExecuteOpcodeServiceId, tid);
    ExecuteOpcodeResponse resp;
    ASSERT_TRUE(decode_execute_opcode_response(bytes.data(), bytes.size(), resp));
    EXPECT_TRUE(resp.ok);
    EXPECT_EQ(node.service.counters().saves, 1U);
  }
  // Power cycle: a new node (registry, store, service) over the same flash.
  Stm32f4FlashModel rebooted = flash.restarted();
  Node after(rebooted, &armed);
  Tool tool;
  EXPECT_EQ(getset(after, tool, by_name("ctl.att.k_rate_roll_1_s")).value.real, 7.5F);
  EXPECT_EQ(getset(after, tool, by_name("ctl.gate.accept_after")).value.integer, 5);
  EXPECT_EQ(getset(after, tool, by_name("ctl.hdo.constant_mode")).value.boolean, 0);
  const auto config = fc::params::apply_parameters<float>(after.registry);
  EXPECT_EQ(config.controller.attitude_k_rate_1_s[0], 7.5F);
  EXPECT_EQ(config.controller.gate_accept_after, 5);
  EXPECT_FALSE(config.controller.hdo_constant_mode);
  // Erase, restart: defaults.
  ResponseFrames out{};
  feed(after.service, tool.opcode(kOpcodeErase), out);
  EXPECT_EQ(after.service.counters().erases, 1U);
  Stm32f4FlashModel rebooted2 = rebooted.restarted();
  Node fresh(rebooted2, &armed);
  EXPECT_EQ(fresh.registry.words(), ParameterRegistry{}.words());
  EXPECT_EQ(rebooted.overprogrammed_words + flash.overprogrammed_words, 0U);
}

}  // namespace
