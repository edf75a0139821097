// No heap on the ESC status path: the encoder, the receiver over a whole transfer, the health
// monitor and the RestartNode judging, with every global allocation function hooked and
// counted only around those calls.
#include <gtest/gtest.h>

#include "firmware/app/esc_health_monitor.hpp"
#include "firmware/app/parameter_service.hpp"
#include "firmware/app/restart_node_service.hpp"
#include "firmware/protocol/esc_status_receiver.hpp"
#include "tests/support/counting_allocator_hooks.hpp"

using fc::test::g_allocations;
using fc::test::g_counting;

namespace {

TEST(EscStatusNoHeap, CodecReceiverMonitorAndRestartAllocateNothing) {
  fc::protocol::EscStatusReceiver rx;
  fc::app::EscHealthMonitor monitor;
  fc::app::RestartNodeService restart(fc::protocol::kFlightControllerNodeId, fc::app::kDefaultParameterClients);
  g_counting = true;
  std::size_t accepted = 0;
  for (std::uint8_t i = 0; i < 4; ++i) {
    fc::protocol::EscStatusMessage m;
    m.esc_index = i;
    m.voltage_v = 14.8F;
    fc::protocol::EscStatusFrames f{};
    fc::protocol::encode_esc_status(m, i, fc::protocol::kPlantNodeId, f);
    fc::protocol::EscStatusMessage out;
    for (const auto& frame : f) {
      if (rx.accept(frame, 1000U * i, out)) {
        monitor.on_status(out, 1000U * i);
        ++accepted;
      }
    }
  }
  const fc::app::EscHealth h = monitor.evaluate(4000);
  fc::protocol::CanFrame resp;
  const auto d = restart.handle(fc::protocol::encode_restart_node_request(fc::protocol::kRestartNodeMagic, 10, 0, 100),
                                false, resp);
  g_counting = false;
  EXPECT_EQ(g_allocations, 0U);
  EXPECT_EQ(accepted, 4U);
  EXPECT_TRUE(h.reporting);
  EXPECT_EQ(d, fc::app::RestartDecision::kAccepted);
}

}  // namespace
