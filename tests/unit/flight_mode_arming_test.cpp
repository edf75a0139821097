// Arming and disarming: only an explicit arm command arms, only when every pre-arm check
// passes, each refusal names its reason and counts it; disarm on command on the ground only.
#include <gtest/gtest.h>

#include <limits>

#include "tests/unit/flight_mode_test_support.hpp"

namespace fc::app {
namespace {

using mode_test::command;
using mode_test::Harness;

template <typename T>
class FlightModeArming : public ::testing::Test {};
using Scalars = ::testing::Types<float, double>;
TYPED_TEST_SUITE(FlightModeArming, Scalars);

TYPED_TEST(FlightModeArming, NeverArmsWithoutACommand) {
  using T = TypeParam;
  Harness<T> h;
  h.run_for(30.0);  // fresh, level, still, healthy: everything but the command
  EXPECT_EQ(h.machine.mode(), FlightMode::kDisarmed);
  EXPECT_EQ(h.last.drive, RotorDrive::kStopped);
  for (const T w : h.last.rotor_command.rotor_speed_rad_s) EXPECT_EQ(w, T(0));
  EXPECT_EQ(h.machine.counters().arms, 0U);
  const FlightModeOutput<T> out = h.tick(command<T>(CommandKind::kArm));
  EXPECT_EQ(out.command_result, CommandResult::kAccepted);
  EXPECT_EQ(out.mode, FlightMode::kArmed);
  EXPECT_EQ(out.drive, RotorDrive::kIdle);
  for (const T w : out.rotor_command.rotor_speed_rad_s) EXPECT_EQ(w, h.machine.config().idle_rotor_speed_rad_s);
  EXPECT_EQ(h.machine.counters().arms, 1U);
}

/// One spoiled input per case: the arm is refused with exactly that reason, counted once
/// under it, and accepted once the input is repaired.
template <typename T, typename Spoil, typename Repair>
void expect_refused(CommandResult reason, Spoil spoil, Repair repair) {
  Harness<T> h;
  h.run_for(0.1);
  spoil(h);
  const FlightModeOutput<T> out = h.tick(command<T>(CommandKind::kArm));
  EXPECT_EQ(out.command_result, reason) << command_result_name(out.command_result);
  EXPECT_EQ(out.mode, FlightMode::kDisarmed);
  EXPECT_EQ(out.drive, RotorDrive::kStopped);
  EXPECT_EQ(h.machine.counters().arm_refusals[static_cast<std::size_t>(reason)], 1U);
  EXPECT_EQ(h.machine.counters().command_results[static_cast<std::size_t>(reason)], 1U);
  std::uint32_t refusals = 0;
  for (const std::uint32_t n : h.machine.counters().arm_refusals) refusals += n;
  EXPECT_EQ(refusals, 1U);
  // Still refused without a new command... and the refusal does not arm it later either.
  h.run_for(1.0);
  EXPECT_EQ(h.machine.mode(), FlightMode::kDisarmed);
  repair(h);
  h.run_for(0.01);
  EXPECT_EQ(h.tick(command<T>(CommandKind::kArm)).command_result, CommandResult::kAccepted);
}

TYPED_TEST(FlightModeArming, EachPreArmCheckRefusesWithItsReason) {
  using T = TypeParam;
  using H = Harness<T>;
  const T nan = std::numeric_limits<T>::quiet_NaN();
  const auto fresh = [](H& h) {
    h.has_state = true;
    h.state_alive = true;
  };
  expect_refused<T>(CommandResult::kStateStale, [](H& h) { h.state_alive = false; h.run_for(0.051); }, fresh);
  expect_refused<T>(
      CommandResult::kStateStale,
      [](H& h) {
        h.has_state = false;
        h.state_alive = false;
      },
      fresh);
  expect_refused<T>(CommandResult::kStateImplausible, [&](H& h) { h.state.velocity_m_s[1] = nan; },
                    [](H& h) { h.state.velocity_m_s[1] = T(0); });
  expect_refused<T>(CommandResult::kStateImplausible, [](H& h) { h.state.position_m[0] = T(2e4); },
                    [](H& h) { h.state.position_m[0] = T(0); });
  expect_refused<T>(CommandResult::kNotLevel, [](H& h) { h.state.euler_rad[0] = T(0.2); },
                    [](H& h) { h.state.euler_rad[0] = T(0.1); });
  expect_refused<T>(CommandResult::kNotLevel, [](H& h) { h.state.euler_rad[1] = T(-0.2); },
                    [](H& h) { h.state.euler_rad[1] = T(0); });
  expect_refused<T>(CommandResult::kNotStill, [](H& h) { h.state.velocity_m_s[2] = T(0.2); },
                    [](H& h) { h.state.velocity_m_s[2] = T(0.05); });
  expect_refused<T>(CommandResult::kNotStill, [](H& h) { h.state.body_rate_rad_s[0] = T(0.3); },
                    [](H& h) { h.state.body_rate_rad_s[0] = T(0); });
  expect_refused<T>(CommandResult::kFaultRecordUnread, [](H& h) { h.health.fault_record_unread = true; },
                    [](H& h) { h.health.fault_record_unread = false; });
  expect_refused<T>(CommandResult::kCrystalNotRunning, [](H& h) { h.health.crystal_running = false; },
                    [](H& h) { h.health.crystal_running = true; });
  expect_refused<T>(CommandResult::kWatchdogResetUnacknowledged,
                    [](H& h) { h.health.watchdog_reset_unacknowledged = true; },
                    [](H& h) { h.health.watchdog_reset_unacknowledged = false; });
  expect_refused<T>(CommandResult::kParametersInvalid, [](H& h) { h.health.parameters_valid = false; },
                    [](H& h) { h.health.parameters_valid = true; });
  expect_refused<T>(CommandResult::kEscsNotReporting, [](H& h) { h.health.escs_reporting = false; },
                    [](H& h) { h.health.escs_reporting = true; });
  expect_refused<T>(CommandResult::kEscErrorsRising, [](H& h) { h.health.esc_errors_steady = false; },
                    [](H& h) { h.health.esc_errors_steady = true; });
}

TYPED_TEST(FlightModeArming, StateAgeLimitIsInclusive) {
  using T = TypeParam;
  Harness<T> h;
  h.run_for(0.1);
  h.state_alive = false;
  h.run_for(0.049);  // the newest sample is 49 ms old at the next tick... 50 ms: still fresh
  EXPECT_EQ(h.machine.pre_arm_check({h.now_us + 1000, true, h.state_time_us, h.state, true, h.now_us,
                                     h.health, {}}),
            CommandResult::kAccepted);
  EXPECT_EQ(h.machine.pre_arm_check({h.now_us + 2000, true, h.state_time_us, h.state, true, h.now_us,
                                     h.health, {}}),
            CommandResult::kStateStale);
}

TYPED_TEST(FlightModeArming, TheFirstFailingCheckIsReportedInTheDocumentedOrder) {
  using T = TypeParam;
  Harness<T> h;
  h.state.euler_rad[0] = T(0.5);  // not level
  h.state.velocity_m_s[0] = T(1);  // not still
  h.health = HealthInputs{};       // every health flag refuses
  EXPECT_EQ(h.tick(command<T>(CommandKind::kArm)).command_result, CommandResult::kNotLevel);
  h.state.euler_rad[0] = T(0);
  EXPECT_EQ(h.tick(command<T>(CommandKind::kArm)).command_result, CommandResult::kNotStill);
  h.state.velocity_m_s[0] = T(0);
  EXPECT_EQ(h.tick(command<T>(CommandKind::kArm)).command_result, CommandResult::kFaultRecordUnread);
}

TYPED_TEST(FlightModeArming, DefaultHealthRefusesAndAnUnconfiguredMachineNeverArms) {
  using T = TypeParam;
  Harness<T> h;
  h.health = HealthInputs{};
  EXPECT_NE(h.tick(command<T>(CommandKind::kArm)).command_result, CommandResult::kAccepted);

  FlightModeConfig<T> bad;
  bad.descent_lift_end_over_weight = T(1.2);  // a descent that climbs
  FlightModeMachine<T> unconfigured;
  EXPECT_FALSE(unconfigured.configure(bad));
  FlightModeInputs<T> in;
  in.now_us = 1000;
  in.has_state = true;
  in.state_time_us = 1000;
  in.has_link = true;
  in.link_time_us = 1000;
  in.health = mode_test::healthy();
  in.command = command<T>(CommandKind::kArm);
  EXPECT_EQ(unconfigured.update(in).command_result, CommandResult::kParametersInvalid);
  EXPECT_EQ(unconfigured.mode(), FlightMode::kDisarmed);
}

TYPED_TEST(FlightModeArming, ArmIsRefusedInEveryModeButDisarmed) {
  using T = TypeParam;
  for (std::size_t m = 1; m < kFlightModeCount; ++m) {
    const auto mode = static_cast<FlightMode>(m);
    Harness<T> h;
    h.reach(mode);
    ASSERT_EQ(h.machine.mode(), mode);
    const FlightModeOutput<T> out = h.tick(command<T>(CommandKind::kArm));
    EXPECT_EQ(out.command_result, CommandResult::kWrongMode) << flight_mode_name(mode);
    EXPECT_EQ(h.machine.counters().arm_refusals[static_cast<std::size_t>(CommandResult::kWrongMode)], 1U);
  }
}

TYPED_TEST(FlightModeArming, DisarmOnTheGroundOnly) {
  using T = TypeParam;
  Harness<T> h;
  EXPECT_EQ(h.tick(command<T>(CommandKind::kDisarm)).command_result, CommandResult::kWrongMode);  // already
  h.arm();
  const FlightModeOutput<T> out = h.tick(command<T>(CommandKind::kDisarm));
  EXPECT_EQ(out.command_result, CommandResult::kAccepted);
  EXPECT_EQ(out.mode, FlightMode::kDisarmed);
  EXPECT_EQ(out.drive, RotorDrive::kStopped);
  for (const FlightMode mode : {FlightMode::kTakeoff, FlightMode::kHover, FlightMode::kTrajectory, FlightMode::kLand,
                                FlightMode::kFailsafeHold, FlightMode::kFailsafeDescent}) {
    Harness<T> flying;
    flying.reach(mode);
    EXPECT_EQ(flying.tick(command<T>(CommandKind::kDisarm)).command_result, CommandResult::kWrongMode)
        << flight_mode_name(mode);
    // A command is a ground-station message: in failsafe-hold it brings the link back first.
    EXPECT_EQ(flying.machine.mode(), mode == FlightMode::kFailsafeHold ? FlightMode::kHover : mode);
  }
}

TYPED_TEST(FlightModeArming, ArmedIdleDisarmsAfterItsTimeoutWithoutATakeoff) {
  using T = TypeParam;
  Harness<T> h;
  h.arm();
  const double idle_s = double(h.machine.config().idle_disarm_after_s);
  h.run_for(idle_s - 0.002);
  EXPECT_EQ(h.machine.mode(), FlightMode::kArmed);
  EXPECT_TRUE(h.run_until_mode(FlightMode::kDisarmed, 0.01));
  EXPECT_EQ(h.machine.counters().auto_transitions[static_cast<std::size_t>(AutoTransition::kIdleTimeout)], 1U);
  h.run_for(20.0);
  EXPECT_EQ(h.machine.mode(), FlightMode::kDisarmed);
  EXPECT_EQ(h.machine.counters().arms, 1U);
}

}  // namespace
}  // namespace fc::app
