// The mode machine transition by transition: a whole flight, every command in every mode
// against the table of firmware/app/README.md, kill from every mode, no re-arm.
#include <gtest/gtest.h>

#include <limits>

#include "tests/unit/flight_mode_test_support.hpp"

namespace fc::app {
namespace {

using mode_test::auto_count;
using mode_test::command;
using mode_test::go_to;
using mode_test::Harness;
using mode_test::start;
using mode_test::takeoff_to;

template <typename T>
class FlightModeTransitions : public ::testing::Test {};
using Scalars = ::testing::Types<float, double>;
TYPED_TEST_SUITE(FlightModeTransitions, Scalars);

template <typename T>
T distance(const VehicleState<T>& s, const Vec3<T>& p) {
  return (Vec3<T>(s.position_m[0], s.position_m[1], s.position_m[2]) - p).norm();
}

TYPED_TEST(FlightModeTransitions, AWholeFlight) {
  using T = TypeParam;
  Harness<T> h;
  h.state.position_m = {T(2), T(-1), T(0)};
  h.state.euler_rad[2] = T(0.3);
  h.arm();
  // Takeoff: a fresh controller on its first tick, a rest-to-rest climb straight up.
  FlightModeOutput<T> out = h.tick(takeoff_to(T(1.5)));
  EXPECT_EQ(out.mode, FlightMode::kTakeoff);
  EXPECT_EQ(out.drive, RotorDrive::kClosedLoop);
  EXPECT_TRUE(out.start_flight);
  EXPECT_EQ(out.reference.velocity_m_s.norm(), T(0));
  EXPECT_FALSE(h.tick().start_flight);
  ASSERT_TRUE(h.run_until_mode(FlightMode::kHover, 10.0));
  EXPECT_EQ(auto_count(h, AutoTransition::kTakeoffComplete), 1U);
  const Vec3<T> above(T(2), T(-1), T(-1.5));
  EXPECT_LE((h.machine.hover_point_m() - above).norm(), T(1e-5));
  EXPECT_NEAR(h.last.reference.yaw_rad, T(0.3), T(1e-6));
  // Go to a point, arrive, hover there.
  const Vec3<T> target(T(3), T(0), T(-2));
  out = h.tick(go_to(target));
  EXPECT_EQ(out.command_result, CommandResult::kAccepted);
  EXPECT_EQ(out.mode, FlightMode::kTrajectory);
  ASSERT_TRUE(h.run_until_mode(FlightMode::kHover, 20.0));
  EXPECT_EQ(auto_count(h, AutoTransition::kPathComplete), 1U);
  EXPECT_LE((h.machine.hover_point_m() - target).norm(), T(1e-5));
  // A helix from the hover point; it starts at rest where the vehicle is.
  out = h.tick(start<T>(ReferenceKind::kHelix));
  EXPECT_EQ(out.command_result, CommandResult::kAccepted);
  EXPECT_LE((out.reference.position_m - target).norm(), T(1e-6));
  EXPECT_EQ(out.reference.velocity_m_s.norm(), T(0));
  h.run_for(20.0);
  EXPECT_EQ(h.machine.mode(), FlightMode::kTrajectory);  // a periodic reference has no end
  // Hold where the reference is now, then land and disarm on touchdown.
  const Vec3<T> here = h.last.reference.position_m;
  out = h.tick(command<T>(CommandKind::kHold));
  EXPECT_EQ(out.mode, FlightMode::kHover);
  EXPECT_LE((out.reference.position_m - here).norm(), T(1e-3));
  EXPECT_EQ(h.tick(command<T>(CommandKind::kLand)).mode, FlightMode::kLand);
  ASSERT_TRUE(h.run_until_mode(FlightMode::kDisarmed, 30.0));
  EXPECT_EQ(auto_count(h, AutoTransition::kTouchdown), 1U);
  EXPECT_EQ(h.last.drive, RotorDrive::kStopped);
  EXPECT_NEAR(h.state.position_m[2], T(0), T(1e-6));
  // No re-arm without a command.
  h.run_for(30.0);
  EXPECT_EQ(h.machine.mode(), FlightMode::kDisarmed);
  EXPECT_EQ(h.machine.counters().arms, 1U);
}

TYPED_TEST(FlightModeTransitions, TouchdownNeedsTheConfirmationTimeAtRest) {
  using T = TypeParam;
  Harness<T> h;
  h.reach(FlightMode::kLand);
  ASSERT_TRUE(h.run_for(30.0, [&](const FlightModeOutput<T>&) { return h.state.position_m[2] >= T(0); }));
  const double confirm_s = double(h.machine.config().touchdown_confirm_s);
  h.run_for(confirm_s - 0.01);
  EXPECT_EQ(h.machine.mode(), FlightMode::kLand);
  EXPECT_TRUE(h.run_until_mode(FlightMode::kDisarmed, 0.02));
}

TYPED_TEST(FlightModeTransitions, LandingOnAnObstacleAboveTheArmingHeight) {
  using T = TypeParam;
  Harness<T> h;
  h.reach(FlightMode::kLand);
  // A roof at 0.5 m: the vehicle stops there while the reference keeps descending.
  h.follow = false;
  h.state.position_m[2] = T(-0.5);
  h.state.velocity_m_s = {T(0), T(0), T(0)};
  ASSERT_TRUE(h.run_until_mode(FlightMode::kDisarmed, 30.0));
  // The reference had to be the margin below the vehicle first.
  EXPECT_GT(h.machine.counters().auto_transitions[static_cast<std::size_t>(AutoTransition::kTouchdown)], 0U);
}

/// The table of README.md: which commands each mode accepts (kill: every mode, tested apart).
/// A command is a ground-station message: in failsafe-hold it regains the link first, so the
/// command is judged in hover.
bool accepted_in(CommandKind kind, FlightMode mode) {
  if (mode == FlightMode::kFailsafeHold) mode = FlightMode::kHover;
  switch (kind) {
    case CommandKind::kArm: return mode == FlightMode::kDisarmed;
    case CommandKind::kDisarm: return mode == FlightMode::kArmed;
    case CommandKind::kTakeoff: return mode == FlightMode::kArmed;
    case CommandKind::kHold:
      return mode == FlightMode::kTakeoff || mode == FlightMode::kHover || mode == FlightMode::kTrajectory ||
             mode == FlightMode::kLand || mode == FlightMode::kFailsafeHold;
    case CommandKind::kGoTo: return mode == FlightMode::kHover;
    case CommandKind::kStartReference: return mode == FlightMode::kHover;
    case CommandKind::kLand:
      return mode == FlightMode::kTakeoff || mode == FlightMode::kHover || mode == FlightMode::kTrajectory ||
             mode == FlightMode::kFailsafeHold;
    case CommandKind::kAcknowledgeBootFaults: return mode == FlightMode::kDisarmed;
    default: return false;
  }
}

FlightMode mode_after(CommandKind kind, FlightMode mode) {
  switch (kind) {
    case CommandKind::kArm: return FlightMode::kArmed;
    case CommandKind::kDisarm: return FlightMode::kDisarmed;
    case CommandKind::kTakeoff: return FlightMode::kTakeoff;
    case CommandKind::kHold: return FlightMode::kHover;
    case CommandKind::kGoTo: return FlightMode::kTrajectory;
    case CommandKind::kStartReference: return FlightMode::kTrajectory;
    case CommandKind::kLand: return FlightMode::kLand;
    default: return mode;
  }
}

TYPED_TEST(FlightModeTransitions, EveryCommandInEveryModeFollowsTheTable) {
  using T = TypeParam;
  for (std::size_t m = 0; m < kFlightModeCount; ++m) {
    for (std::size_t k = 1; k < kCommandKindCount; ++k) {
      const auto mode = static_cast<FlightMode>(m);
      const auto kind = static_cast<CommandKind>(k);
      if (kind == CommandKind::kKill) continue;
      Harness<T> h;
      h.reach(mode);
      ASSERT_EQ(h.machine.mode(), mode);
      FlightCommand<T> c = command<T>(kind);
      c.height_m = T(1);
      c.position_m = h.machine.hover_point_m() + Vec3<T>(T(1), T(0), T(0));
      c.reference = ReferenceKind::kLemniscate;
      const FlightModeOutput<T> out = h.tick(c);
      const std::string what = std::string(command_kind_name(kind)) + " in " + std::string(flight_mode_name(mode));
      // The platform clears its boot faults on exactly the accepted acknowledge, never otherwise.
      EXPECT_EQ(out.acknowledge_boot_faults, kind == CommandKind::kAcknowledgeBootFaults && accepted_in(kind, mode)) << what;
      if (accepted_in(kind, mode)) {
        EXPECT_EQ(out.command_result, CommandResult::kAccepted) << what << ": " << command_result_name(out.command_result);
        EXPECT_EQ(out.mode, mode_after(kind, mode)) << what;
      } else {
        EXPECT_EQ(out.command_result, CommandResult::kWrongMode) << what;
        const FlightMode unchanged = mode == FlightMode::kFailsafeHold ? FlightMode::kHover : mode;
        EXPECT_EQ(out.mode, unchanged) << what;
        EXPECT_EQ(h.machine.counters().command_results[static_cast<std::size_t>(CommandResult::kWrongMode)], 1U);
      }
    }
  }
}

TYPED_TEST(FlightModeTransitions, KillStopsTheRotorsOnTheSameTickFromEveryMode) {
  using T = TypeParam;
  for (std::size_t m = 0; m < kFlightModeCount; ++m) {
    const auto mode = static_cast<FlightMode>(m);
    Harness<T> h;
    h.reach(mode);
    ASSERT_EQ(h.machine.mode(), mode);
    const FlightModeOutput<T> out = h.tick(command<T>(CommandKind::kKill));
    EXPECT_EQ(out.command_result, CommandResult::kAccepted) << flight_mode_name(mode);
    EXPECT_EQ(out.mode, FlightMode::kDisarmed) << flight_mode_name(mode);
    EXPECT_EQ(out.drive, RotorDrive::kStopped) << flight_mode_name(mode);
    for (const T w : out.rotor_command.rotor_speed_rad_s) EXPECT_EQ(w, T(0));
    EXPECT_EQ(h.machine.counters().kills, 1U);
    h.run_for(15.0);
    EXPECT_EQ(h.machine.mode(), FlightMode::kDisarmed) << "re-armed after a kill from " << flight_mode_name(mode);
  }
}

TYPED_TEST(FlightModeTransitions, KillWinsOverEveryConditionOnTheSameTick) {
  using T = TypeParam;
  Harness<T> h;
  h.reach(FlightMode::kHover);
  h.state_alive = false;  // the state also goes stale ...
  h.run_for(0.05);
  h.state.position_m[0] = std::numeric_limits<T>::quiet_NaN();  // ... and garbage arrives
  const FlightModeOutput<T> out = h.tick(command<T>(CommandKind::kKill));
  EXPECT_EQ(out.mode, FlightMode::kDisarmed);
  EXPECT_EQ(out.drive, RotorDrive::kStopped);
}

TYPED_TEST(FlightModeTransitions, BadArgumentsAreRefusedAndChangeNothing) {
  using T = TypeParam;
  const T nan = std::numeric_limits<T>::quiet_NaN();
  Harness<T> h;
  h.arm();
  for (const T height : {T(0), T(-1), nan, T(10.5), std::numeric_limits<T>::infinity()}) {
    EXPECT_EQ(h.tick(takeoff_to(height)).command_result, CommandResult::kBadArgument) << height;
    EXPECT_EQ(h.machine.mode(), FlightMode::kArmed);
  }
  ASSERT_EQ(h.tick(takeoff_to(T(1))).command_result, CommandResult::kAccepted);
  ASSERT_TRUE(h.run_until_mode(FlightMode::kHover, 10.0));
  const Vec3<T> hover = h.machine.hover_point_m();
  EXPECT_EQ(h.tick(go_to(Vec3<T>(nan, T(0), T(-1)))).command_result, CommandResult::kBadArgument);
  EXPECT_EQ(h.tick(go_to(Vec3<T>(hover + Vec3<T>(T(21), T(0), T(0))))).command_result, CommandResult::kBadArgument);
  EXPECT_EQ(h.tick(start<T>(static_cast<ReferenceKind>(9))).command_result, CommandResult::kBadArgument);
  FlightCommand<T> corrupted;
  corrupted.kind = static_cast<CommandKind>(200);
  EXPECT_EQ(h.tick(corrupted).command_result, CommandResult::kUnknownCommand);
  EXPECT_EQ(h.machine.mode(), FlightMode::kHover);
  EXPECT_EQ(h.machine.hover_point_m(), hover);
  EXPECT_EQ(h.machine.counters().command_results[static_cast<std::size_t>(CommandResult::kBadArgument)], 8U);
  EXPECT_EQ(h.machine.counters().command_results[static_cast<std::size_t>(CommandResult::kUnknownCommand)], 1U);
}

TYPED_TEST(FlightModeTransitions, AReferenceStartsOnlyFromASettledHover) {
  using T = TypeParam;
  Harness<T> h;
  h.reach(FlightMode::kHover);
  h.follow = false;
  h.state.position_m[0] += T(0.2);  // blown off the hover point
  EXPECT_EQ(h.tick(start<T>(ReferenceKind::kHelix)).command_result, CommandResult::kNotSettled);
  EXPECT_EQ(h.tick(go_to(h.machine.hover_point_m())).command_result, CommandResult::kNotSettled);
  h.state.position_m[0] -= T(0.2);
  h.state.velocity_m_s[1] = T(0.3);  // on the point, but moving
  EXPECT_EQ(h.tick(start<T>(ReferenceKind::kHelix)).command_result, CommandResult::kNotSettled);
  h.state.velocity_m_s[1] = T(0);
  EXPECT_EQ(h.tick(start<T>(ReferenceKind::kHelix)).command_result, CommandResult::kAccepted);
}

TYPED_TEST(FlightModeTransitions, ReferencesTheAuthorityCannotFollowAreRefusedBeforeTheyStart) {
  using T = TypeParam;
  typename ReferenceTrajectory<T>::Params shapes;
  shapes.helix.angular_rate_rad_s = T(3);  // R w^2 = 9 m/s^2 on a 1 m radius
  shapes.lemniscate.half_width_x_m = T(-1);
  Harness<T> h(FlightModeConfig<T>{}, shapes);
  h.reach(FlightMode::kHover);
  EXPECT_EQ(h.tick(start<T>(ReferenceKind::kHelix)).command_result, CommandResult::kBeyondAuthority);
  EXPECT_EQ(h.tick(start<T>(ReferenceKind::kLemniscate)).command_result, CommandResult::kReferenceRefused);
  EXPECT_EQ(h.tick(start<T>(ReferenceKind::kPaperHelix)).command_result, CommandResult::kNotRelative);
  EXPECT_EQ(h.machine.mode(), FlightMode::kHover);
  // Waypoints with the default square fly and end in hover at the last corner.
  EXPECT_EQ(h.tick(start<T>(ReferenceKind::kWaypoints)).command_result, CommandResult::kAccepted);
  const Vec3<T> start_point = h.machine.hover_point_m();
  ASSERT_TRUE(h.run_until_mode(FlightMode::kHover, 60.0));
  EXPECT_LE((h.machine.hover_point_m() - (start_point + Vec3<T>(T(0), T(0), T(-1)))).norm(), T(1e-4));
  // Starting "hover" while hovering is accepted and changes nothing.
  EXPECT_EQ(h.tick(start<T>(ReferenceKind::kHover)).command_result, CommandResult::kAccepted);
  EXPECT_EQ(h.machine.mode(), FlightMode::kHover);
}

TYPED_TEST(FlightModeTransitions, HoldAbortsALanding) {
  using T = TypeParam;
  Harness<T> h;
  h.reach(FlightMode::kLand);
  h.run_for(1.0);
  const T z_m = h.last.reference.position_m.z();
  const FlightModeOutput<T> out = h.tick(command<T>(CommandKind::kHold));
  EXPECT_EQ(out.mode, FlightMode::kHover);
  EXPECT_NEAR(out.reference.position_m.z(), z_m, T(1e-3));
  h.run_for(5.0);
  EXPECT_EQ(h.machine.mode(), FlightMode::kHover);
}

TYPED_TEST(FlightModeTransitions, ATimeThatRunsBackwardsIsCountedAndTakenAsNoTimeElapsed) {
  using T = TypeParam;
  Harness<T> h;
  h.reach(FlightMode::kTakeoff);
  const T z_before = h.tick().reference.position_m.z();
  h.now_us -= 500'000;
  const FlightModeOutput<T> out = h.tick();
  EXPECT_EQ(out.mode, FlightMode::kTakeoff);
  EXPECT_LE(out.reference.position_m.z(), T(0));
  EXPECT_GE(out.reference.position_m.z(), z_before - T(1e-3));
  EXPECT_GE(h.machine.counters().time_reversals, 1U);
}

}  // namespace
}  // namespace fc::app
