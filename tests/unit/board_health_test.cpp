// The STM32F405 image's pre-arm health (firmware/app/stm32f405/board_health.hpp): each boot
// fact refuses the arm with its own reason, through the mode machine's pre-arm check.
#include <gtest/gtest.h>

#include "firmware/app/stm32f405/board_health.hpp"

namespace fc::app {
namespace {

BoardHealthFacts good_board() { return BoardHealthFacts{false, true, false, true}; }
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
  f.fault_record_taken = true;
  EXPECT_EQ(arm_answer(board_health(f, escs_ok())), CommandResult::kFaultRecordUnread);
  f = good_board();
  f.clock_from_crystal = false;  // the HSI fallback
  EXPECT_EQ(arm_answer(board_health(f, escs_ok())), CommandResult::kCrystalNotRunning);
  f = good_board();
  f.watchdog_reset = true;
  EXPECT_EQ(arm_answer(board_health(f, escs_ok())), CommandResult::kWatchdogResetUnacknowledged);
  f = good_board();
  f.application_configured = false;
  EXPECT_EQ(arm_answer(board_health(f, escs_ok())), CommandResult::kParametersInvalid);
  EXPECT_EQ(arm_answer(board_health(good_board(), EscHealth{false, true, 1, 0})), CommandResult::kEscsNotReporting);
  EXPECT_EQ(arm_answer(board_health(good_board(), EscHealth{true, false, 0, 2})), CommandResult::kEscErrorsRising);
}

}  // namespace
}  // namespace fc::app
