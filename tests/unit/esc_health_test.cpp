// The ESC health rules of firmware/app/esc_health_monitor.hpp (reporting within 0.5 s,
// inclusive; an error count that rose within 1 s, or went down: a restarted ESC) and the
// RestartNode judging of firmware/app/restart_node_service.hpp (armed, wrong magic, unknown
// source, malformed: each refused or ignored and counted).
#include <gtest/gtest.h>

#include <cstdint>

#include "firmware/app/esc_health_monitor.hpp"
#include "firmware/app/parameter_service.hpp"
#include "firmware/app/restart_node_service.hpp"

namespace fc::app {
namespace {

protocol::EscStatusMessage status(std::uint8_t index, std::uint32_t errors) {
  protocol::EscStatusMessage m;
  m.esc_index = index;
  m.error_count = errors;
  return m;
}

void all_report(EscHealthMonitor& m, std::uint64_t t, std::uint32_t errors = 0) {
  for (std::uint8_t i = 0; i < 4; ++i) m.on_status(status(i, errors), t);
}

TEST(EscHealthMonitor, NotReportingUntilEveryEscHasReported) {
  EscHealthMonitor m;
  EXPECT_FALSE(m.evaluate(0).reporting);
  EXPECT_EQ(m.evaluate(0).stale_mask, 0xF);
  for (std::uint8_t i = 0; i < 3; ++i) m.on_status(status(i, 0), 1000);
  EXPECT_FALSE(m.evaluate(1000).reporting);
  EXPECT_EQ(m.evaluate(1000).stale_mask, 0x8);
  m.on_status(status(3, 0), 1000);
  EXPECT_TRUE(m.evaluate(1000).reporting);
  EXPECT_TRUE(m.evaluate(1000).errors_steady);  // the first count is the baseline
}

TEST(EscHealthMonitor, StaleAfterTheTimeoutInclusive) {
  EscHealthMonitor m;
  all_report(m, 1'000'000);
  EXPECT_TRUE(m.evaluate(1'500'000).reporting);   // 0.5 s old: still fresh
  EXPECT_FALSE(m.evaluate(1'500'001).reporting);  // 1 us more: stale
  m.on_status(status(2, 0), 1'400'000);
  EXPECT_EQ(m.evaluate(1'600'000).stale_mask, 0xB);  // only ESC 2 reported again
  EXPECT_TRUE(m.evaluate(0).reporting);  // a time before the statuses: age 0, defined
}

TEST(EscHealthMonitor, RisingOrResetErrorCountHoldsForTheWindow) {
  EscHealthMonitor m;
  all_report(m, 0, 5);
  m.on_status(status(1, 6), 100'000);  // one more error on ESC 1
  EXPECT_FALSE(m.evaluate(100'000).errors_steady);
  EXPECT_EQ(m.evaluate(100'000).rising_mask, 0x2);
  EXPECT_FALSE(m.evaluate(1'100'000).errors_steady);  // 1 s after the rise: inclusive
  EXPECT_TRUE(m.evaluate(1'100'001).errors_steady);
  m.on_status(status(3, 0), 2'000'000);  // ESC 3 restarted: its count reset
  EXPECT_EQ(m.evaluate(2'000'000).rising_mask, 0x8);
  EXPECT_EQ(m.error_rises(), 2U);
  EXPECT_EQ(m.error_count_resets(), 1U);
  m.on_status(status(3, 0), 2'100'000);  // unchanged from now on
  EXPECT_TRUE(m.evaluate(3'000'001).errors_steady);
  m.on_status(status(9, 1), 0);  // an index beyond the four ESCs: ignored
  EXPECT_EQ(m.statuses(3), 3U);
}

// --- RestartNode ----------------------------------------------------------------------

constexpr std::uint8_t kOwn = protocol::kFlightControllerNodeId;

bool response_ok(const protocol::CanFrame& f) {
  bool ok = false;
  std::uint8_t tid = 0;
  EXPECT_TRUE(protocol::decode_restart_node_response(f, kOwn, protocol::kGroundStationNodeId, ok, tid));
  return ok;
}

TEST(RestartNodeService, AcceptedOnlyDisarmedWithTheMagic) {
  RestartNodeService s(kOwn, kDefaultParameterClients);
  protocol::CanFrame resp;
  const auto request = [](std::uint64_t magic, std::uint8_t source = protocol::kGroundStationNodeId) {
    return protocol::encode_restart_node_request(magic, kOwn, 1, source);
  };
  EXPECT_EQ(s.handle(request(protocol::kRestartNodeMagic), true, resp), RestartDecision::kRefused);
  EXPECT_FALSE(response_ok(resp));
  EXPECT_EQ(s.handle(request(protocol::kRestartNodeMagic + 1), false, resp), RestartDecision::kRefused);
  EXPECT_FALSE(response_ok(resp));
  EXPECT_EQ(s.handle(request(protocol::kRestartNodeMagic, 55), false, resp), RestartDecision::kIgnored);
  protocol::CanFrame short_frame = request(protocol::kRestartNodeMagic);
  short_frame.dlc = 3;
  EXPECT_EQ(s.handle(short_frame, false, resp), RestartDecision::kIgnored);
  EXPECT_EQ(s.handle(protocol::encode_restart_node_request(protocol::kRestartNodeMagic, 11, 1, 100), false, resp),
            RestartDecision::kNotMine);
  EXPECT_EQ(s.handle(request(protocol::kRestartNodeMagic), false, resp), RestartDecision::kAccepted);
  EXPECT_TRUE(response_ok(resp));
  const RestartNodeCounters& c = s.counters();
  EXPECT_EQ(c.refused_armed, 1U);
  EXPECT_EQ(c.refused_bad_magic, 1U);
  EXPECT_EQ(c.unknown_source, 1U);
  EXPECT_EQ(c.malformed, 1U);
  EXPECT_EQ(c.accepted, 1U);
}

}  // namespace
}  // namespace fc::app
