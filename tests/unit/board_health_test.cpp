// The STM32F405 image's pre-arm health (firmware/app/stm32f405/board_health.hpp): each boot
// fact refuses the arm with its own reason, through the mode machine's pre-arm check.
#include <gtest/gtest.h>

#include "firmware/app/stm32f405/board_health.hpp"

namespace fc::app {
namespace {

BoardHealthFacts good_board() { return BoardHealthFacts{false, true, false, true, false}; }
EscHealth escs_ok() { return EscHealth{true, true, 0, 0}; }

CommandResult arm_answer(const HealthInputs& h) {
  FlightModeMachine<float> m;
  EXPECT_TRUE(m.configure(FlightModeConfig<float>{}));
  FlightModeInputs<float> in;
  in.now_us = 1000;
  in.has_state = true;
  in.state_time_us = 1000;
  in.has_link = true;
  in.link_time_us = 1000;
  in.health = h;
  in.command.kind = CommandKind::kArm;
  return m.update(in).command_result;
}

TEST(BoardHealth, AHealthyBoardArms) { EXPECT_EQ(arm_answer(board_health(good_board(), escs_ok())), CommandResult::kAccepted); }

TEST(BoardHealth, TheDefaultsRefuse) {
  EXPECT_EQ(arm_answer(board_health(BoardHealthFacts{}, escs_ok())), CommandResult::kFaultRecordUnread);
}

TEST(BoardHealth, EachFactRefusesWithItsReason) {
  BoardHealthFacts f = good_board();
  f.fault_record_pending = true;
  EXPECT_EQ(arm_answer(board_health(f, escs_ok())), CommandResult::kFaultRecordUnread);
  f = good_board();
  f.clock_from_crystal = false;  // the HSI fallback
  EXPECT_EQ(arm_answer(board_health(f, escs_ok())), CommandResult::kCrystalNotRunning);
  f = good_board();
  f.watchdog_resets_unacknowledged = true;
  EXPECT_EQ(arm_answer(board_health(f, escs_ok())), CommandResult::kWatchdogResetUnacknowledged);
  f = good_board();
  f.application_configured = false;
  EXPECT_EQ(arm_answer(board_health(f, escs_ok())), CommandResult::kParametersInvalid);
  EXPECT_EQ(arm_answer(board_health(good_board(), EscHealth{false, true, 1, 0})), CommandResult::kEscsNotReporting);
  EXPECT_EQ(arm_answer(board_health(good_board(), EscHealth{true, false, 0, 2})), CommandResult::kEscErrorsRising);
}

TEST(BoardHealth, AnAcknowledgeClearsTheFaultRecordAndTheWatchdogResetOnly) {
  BoardHealthFacts f = good_board();
  f.fault_record_pending = true;
  f.watchdog_resets_unacknowledged = true;
  f.boot_faults_acknowledged = true;
  EXPECT_EQ(arm_answer(board_health(f, escs_ok())), CommandResult::kAccepted);
  f.clock_from_crystal = false;  // an acknowledge is about the past boots, not the clock now
  EXPECT_EQ(arm_answer(board_health(f, escs_ok())), CommandResult::kCrystalNotRunning);
  f = good_board();
  f.boot_faults_acknowledged = true;
  EXPECT_EQ(arm_answer(board_health(f, EscHealth{false, true, 1, 0})), CommandResult::kEscsNotReporting);
}

// The sequence the image flies after a faulted run: the arm is refused for the record, an
// acknowledge-faults is accepted and raises the output the board acts on, and the board's
// facts (as flight_loops.cpp feeds them back) then let the next arm through.
TEST(BoardHealth, RefusedThenAcknowledgedThenArmed) {
  FlightModeMachine<float> m;
  ASSERT_TRUE(m.configure(FlightModeConfig<float>{}));
  BoardHealthFacts facts = good_board();
  facts.fault_record_pending = true;
  facts.watchdog_resets_unacknowledged = true;
  FlightModeInputs<float> in;
  in.has_state = true;
  in.has_link = true;
  auto tick = [&](std::uint64_t now_us, CommandKind kind) {
    in.now_us = in.state_time_us = in.link_time_us = now_us;
    in.health = board_health(facts, escs_ok());
    in.command.kind = kind;
    const FlightModeOutput<float> out = m.update(in);
    if (out.acknowledge_boot_faults) facts.boot_faults_acknowledged = true;
    return out;
  };
  EXPECT_EQ(tick(1000, CommandKind::kArm).command_result, CommandResult::kFaultRecordUnread);
  const FlightModeOutput<float> ack = tick(2000, CommandKind::kAcknowledgeBootFaults);
  EXPECT_EQ(ack.command_result, CommandResult::kAccepted);
  EXPECT_TRUE(ack.acknowledge_boot_faults);
  EXPECT_EQ(ack.mode, FlightMode::kDisarmed);
  EXPECT_FALSE(tick(3000, CommandKind::kNone).acknowledge_boot_faults);  // one tick only
  EXPECT_EQ(tick(4000, CommandKind::kArm).command_result, CommandResult::kAccepted);
  EXPECT_EQ(m.counters().boot_fault_acknowledges, 1U);
  EXPECT_EQ(m.counters().arm_refusals[static_cast<std::size_t>(CommandResult::kFaultRecordUnread)], 1U);
  // Armed, a second acknowledge is refused and raises nothing.
  const FlightModeOutput<float> armed_ack = tick(5000, CommandKind::kAcknowledgeBootFaults);
  EXPECT_EQ(armed_ack.command_result, CommandResult::kWrongMode);
  EXPECT_FALSE(armed_ack.acknowledge_boot_faults);
  EXPECT_EQ(m.counters().boot_fault_acknowledges, 1U);
}

}  // namespace
}  // namespace fc::app
