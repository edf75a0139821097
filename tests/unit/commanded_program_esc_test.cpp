// fc_node's commanded program with the ESCs' esc.Status (commanded_program.hpp): arming refused
// before every ESC reported and while an error count rises, accepted otherwise; in flight a
// loss of the statuses is counted and is not a failsafe (the mode stays); restart() starts
// the application again disarmed, with the ESC knowledge and the uptime from zero.
#include <gtest/gtest.h>

#include <cstdint>

#include "firmware/app/flight_command_from_bus.hpp"
#include "firmware/app/flight_status_code.hpp"
#include "firmware/app/linux/commanded_program.hpp"
#include "firmware/protocol/esc_status.hpp"
#include "firmware/protocol/flight_command.hpp"

namespace fc::app::linux_node {
namespace {

using Program = CommandedProgram<float, 16, 16>;

struct Rig {
  Program program{};
  Program::LogRing log{};
  Program::ModeLogRing mode_log{};
  std::uint64_t now_us = 0;
  std::uint8_t command_tid = 0, esc_tid = 0;
  std::uint32_t errors[4] = {0, 0, 0, 0};

  Rig() {
    FlightControllerConfig<float> c = FlightControllerConfig<float>::flight();
    c.position_law = PositionLawKind::kPpcNdicHdo;
    c.set_decay_rates(FlightControllerConfig<float>::kFeasibleDecayRates);
    EXPECT_TRUE(program.configure(c));
  }
  void esc_status(std::uint8_t index) {
    protocol::EscStatusMessage m;
    m.esc_index = index;
    m.error_count = errors[index];
    m.voltage_v = 14.8F;
    m.temperature_k = 298.15F;
    protocol::EscStatusFrames f{};
    ASSERT_EQ(protocol::encode_esc_status(m, esc_tid, protocol::kPlantNodeId, f), 3U);
    esc_tid = protocol::next_transfer_id(esc_tid);
    for (const auto& frame : f) ASSERT_TRUE(program.offer_esc_status(frame, now_us, now_us));
  }
  /// `ms` ticks at 1 kHz on a level vehicle at rest on the ground; the ESCs at 10 Hz if `escs`.
  void run_ms(int ms, bool escs) {
    for (int i = 0; i < ms; ++i) {
      if (escs && now_us % 25'000 == 0) esc_status(static_cast<std::uint8_t>((now_us / 25'000) % 4));
      StateInput<float> in;
      in.has_state = true;
      in.time_us = now_us;
      program.tick(now_us, in, log, mode_log);
      now_us += 1000;
    }
  }
  CommandResult command(CommandKind kind) {
    FlightCommand<double> c;
    c.kind = kind;
    const protocol::CanFrame f = protocol::encode_flight_command(
        to_flight_command_message(c, protocol::kFlightControllerNodeId), command_tid, protocol::kGroundStationNodeId);
    command_tid = protocol::next_transfer_id(command_tid);
    EXPECT_TRUE(program.offer_frame(f, now_us));
    run_ms(1, false);
    FlightStatusCode code;
    EXPECT_TRUE(unpack_flight_status(program.node_status(now_us).vendor_specific_status_code, code));
    return code.last_result;
  }
};

TEST(CommandedProgramEsc, ArmRefusedUntilEveryEscReportsAndWhileErrorsRise) {
  Rig r;
  r.run_ms(100, false);
  EXPECT_EQ(r.command(CommandKind::kArm), CommandResult::kEscsNotReporting);
  r.run_ms(200, true);  // every ESC reported once (at 0..75 ms of this run)
  r.errors[2] = 1;      // ESC 2 counts an error
  r.run_ms(100, true);
  EXPECT_EQ(r.command(CommandKind::kArm), CommandResult::kEscErrorsRising);
  r.run_ms(1100, true);  // 1 s after the rise, the count steady
  EXPECT_EQ(r.command(CommandKind::kArm), CommandResult::kAccepted);
  EXPECT_EQ(r.program.mode(), FlightMode::kArmed);
}

TEST(CommandedProgramEsc, LossInFlightIsCountedNotAFailsafe) {
  Rig r;
  r.run_ms(300, true);
  ASSERT_EQ(r.command(CommandKind::kArm), CommandResult::kAccepted);
  r.run_ms(100, true);
  r.run_ms(700, false);  // silent: stale 0.5 s after the last status
  EXPECT_EQ(r.program.mode(), FlightMode::kArmed);  // no failsafe
  EXPECT_EQ(r.program.esc_losses_in_flight(), 1U);
  // Each ESC reports every 100 ms: the one heard longest before the silence (at most 100 ms
  // before it) goes stale 0.5 s after its status, so 200..300 of the 700 silent ticks.
  EXPECT_GE(r.program.armed_ticks_without_esc_status(), 700U - 500U);
  EXPECT_LE(r.program.armed_ticks_without_esc_status(), 700U - 500U + 100U);
  r.run_ms(100, true);  // back: counted once, the count does not grow
  EXPECT_EQ(r.program.esc_losses_in_flight(), 1U);
}

TEST(CommandedProgramEsc, RestartStartsDisarmedWithoutEscKnowledge) {
  Rig r;
  r.run_ms(2500, true);
  ASSERT_EQ(r.command(CommandKind::kArm), CommandResult::kAccepted);
  ASSERT_EQ(r.command(CommandKind::kDisarm), CommandResult::kAccepted);
  EXPECT_EQ(r.program.node_status(r.now_us).uptime_s, 2U);
  r.program.restart(r.now_us);
  FlightControllerConfig<float> c = FlightControllerConfig<float>::flight();
  c.position_law = PositionLawKind::kPpcNdicHdo;
  c.set_decay_rates(FlightControllerConfig<float>::kFeasibleDecayRates);
  ASSERT_TRUE(r.program.configure(c));
  EXPECT_EQ(r.program.node_status(r.now_us).uptime_s, 0U);
  EXPECT_EQ(r.program.mode(), FlightMode::kDisarmed);
  EXPECT_EQ(r.command(CommandKind::kArm), CommandResult::kEscsNotReporting);  // the ESCs must be heard again
  r.run_ms(100, true);
  EXPECT_EQ(r.command(CommandKind::kArm), CommandResult::kAccepted);
  EXPECT_EQ(r.program.restarts(), 1U);
}

// --boot-faults: the board's faults refuse in the pre-arm order (the record first, then the
// watchdog), a restart is not an acknowledge (on the board a reset keeps both,
// board_health.hpp), an acknowledge-faults clears both, and a restart after it keeps them clear.
TEST(CommandedProgramEsc, BootFaultsRefuseUntilAcknowledgedAndARestartIsNoAcknowledge) {
  Rig r;
  r.program.set_boot_faults(true, true);
  r.run_ms(300, true);
  EXPECT_EQ(r.command(CommandKind::kArm), CommandResult::kFaultRecordUnread);
  const auto restart = [&r] {
    r.program.restart(r.now_us);
    FlightControllerConfig<float> c = FlightControllerConfig<float>::flight();
    c.position_law = PositionLawKind::kPpcNdicHdo;
    c.set_decay_rates(FlightControllerConfig<float>::kFeasibleDecayRates);
    ASSERT_TRUE(r.program.configure(c));
    r.run_ms(300, true);
  };
  restart();
  EXPECT_EQ(r.command(CommandKind::kArm), CommandResult::kFaultRecordUnread);
  r.program.set_boot_faults(false, true);  // the watchdog alone: its own reason
  EXPECT_EQ(r.command(CommandKind::kArm), CommandResult::kWatchdogResetUnacknowledged);
  r.program.set_boot_faults(true, true);
  EXPECT_EQ(r.command(CommandKind::kAcknowledgeBootFaults), CommandResult::kAccepted);
  EXPECT_EQ(r.command(CommandKind::kArm), CommandResult::kAccepted);
  EXPECT_EQ(r.command(CommandKind::kAcknowledgeBootFaults), CommandResult::kWrongMode);  // armed
  ASSERT_EQ(r.command(CommandKind::kDisarm), CommandResult::kAccepted);
  restart();
  EXPECT_EQ(r.command(CommandKind::kArm), CommandResult::kAccepted);
}

// --schedule position-deferred reaches the flight: the same inputs in the two orders give the
// same commands until the closed loop starts, then different ones.
TEST(CommandedProgramEsc, TheImagesScheduleIsAppliedToTheCommandedFlight) {
  Rig first;
  Rig deferred;
  deferred.program.set_schedule(LoopSchedule::kPositionDeferred);
  RotorCommand<float> a{}, b{};
  std::uint32_t differing_ticks = 0;
  const auto tick_both = [&](int ms) {
    for (int i = 0; i < ms; ++i) {
      for (Rig* r : {&first, &deferred}) {
        if (r->now_us % 25'000 == 0) r->esc_status(static_cast<std::uint8_t>((r->now_us / 25'000) % 4));
        StateInput<float> in;
        in.has_state = true;
        in.time_us = r->now_us;
        (r == &first ? a : b) = r->program.tick(r->now_us, in, r->log, r->mode_log).command;
        r->now_us += 1000;
      }
      differing_ticks += a.rotor_speed_rad_s != b.rotor_speed_rad_s ? 1U : 0U;
    }
  };
  tick_both(300);
  ASSERT_EQ(first.command(CommandKind::kArm), CommandResult::kAccepted);
  ASSERT_EQ(deferred.command(CommandKind::kArm), CommandResult::kAccepted);
  FlightCommand<double> takeoff;
  takeoff.kind = CommandKind::kTakeoff;
  takeoff.height_m = 1.0;
  for (Rig* r : {&first, &deferred}) {
    ASSERT_TRUE(r->program.offer_frame(protocol::encode_flight_command(
                                           to_flight_command_message(takeoff, protocol::kFlightControllerNodeId),
                                           r->command_tid, protocol::kGroundStationNodeId),
                                       r->now_us));
  }
  tick_both(1);
  EXPECT_EQ(differing_ticks, 0U);  // nothing flown in closed loop yet
  tick_both(500);
  // At least on each of the 100 position ticks: there tick()'s order flies the new setpoint,
  // the image's the one before.
  EXPECT_GE(differing_ticks, 100U);
}

// A node started at a later time on its clock (lockstep: a process restarted mid-flight sees
// the plant's sample time): its uptime starts at 0 there and counts whole seconds from it,
// however long the clock ran before; a second start changes nothing.
TEST(CommandedProgramEsc, UptimeCountsFromTheFirstTickOnTheNodesClock) {
  Rig r;
  const std::uint64_t first_tick_us = 10'000'000U;
  EXPECT_EQ(r.program.node_status(0).uptime_s, 0U);  // before any tick
  r.program.start_uptime_clock(first_tick_us);
  EXPECT_EQ(r.program.node_status(first_tick_us).uptime_s, 0U);
  EXPECT_EQ(r.program.node_status(first_tick_us + 999'999U).uptime_s, 0U);
  r.program.start_uptime_clock(first_tick_us + 1'500'000U);
  EXPECT_EQ(r.program.node_status(first_tick_us + 2'000'000U).uptime_s, 2U);
}


}  // namespace
}  // namespace fc::app::linux_node
