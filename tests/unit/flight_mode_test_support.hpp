// A harness for the flight mode machine: a 1 kHz clock, a vehicle that follows every
// closed-loop reference exactly (the machine's logic, not the controller, is under test) and
// stands on flat ground at z = 0, a ground-station link, and the boot health, each of which a
// test can spoil.
#pragma once

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>

#include "firmware/app/flight_mode_machine.hpp"

namespace fc::app::mode_test {

inline HealthInputs healthy() {
  HealthInputs h;
  h.fault_record_unread = false;
  h.crystal_running = true;
  h.watchdog_reset_unacknowledged = false;
  h.parameters_valid = true;
  h.escs_reporting = true;
  h.esc_errors_steady = true;
  return h;
}

template <typename T>
FlightCommand<T> command(CommandKind kind) {
  FlightCommand<T> c;
  c.kind = kind;
  return c;
}
template <typename T>
FlightCommand<T> takeoff_to(T height_m) {
  FlightCommand<T> c = command<T>(CommandKind::kTakeoff);
  c.height_m = height_m;
  return c;
}
template <typename T>
FlightCommand<T> go_to(const Vec3<T>& position_m) {
  FlightCommand<T> c = command<T>(CommandKind::kGoTo);
  c.position_m = position_m;
  return c;
}
template <typename T>
FlightCommand<T> start(ReferenceKind kind) {
  FlightCommand<T> c = command<T>(CommandKind::kStartReference);
  c.reference = kind;
  return c;
}

/// The modes with the vehicle flown in the air on the closed loop: each failsafe starts from any of them.
inline constexpr std::array<FlightMode, 5> kFlyingModes = {FlightMode::kTakeoff, FlightMode::kHover, FlightMode::kTrajectory,
                                                          FlightMode::kLand, FlightMode::kFailsafeHold};

template <typename T>
class Harness {
 public:
  static constexpr std::uint64_t kTickUs = 1000;

  Harness() { EXPECT_TRUE(machine.configure(FlightModeConfig<T>{})); }
  Harness(const FlightModeConfig<T>& config, const typename ReferenceTrajectory<T>::Params& shapes) {
    EXPECT_TRUE(machine.configure(config, shapes));
  }

  /// One tick with `c`; the vehicle then moves as the output says.
  FlightModeOutput<T> tick(const FlightCommand<T>& c = FlightCommand<T>{}) {
    now_us += kTickUs;
    if (link_alive || c.kind != CommandKind::kNone) {  // a command is a ground-station message too
      has_link = true;
      link_time_us = now_us;
    }
    if (state_alive) state_time_us = now_us;
    FlightModeInputs<T> in;
    in.now_us = now_us;
    in.has_state = has_state;
    in.state_time_us = state_time_us;
    in.state = state;
    in.has_link = has_link;
    in.link_time_us = link_time_us;
    in.health = health;
    in.command = c;
    in.position_dead_reckoned_us = position_dead_reckoned_us;
    last = machine.update(in);
    if (follow && last.drive == RotorDrive::kClosedLoop) follow_reference(last.reference);
    return last;
  }

  /// Ticks for `seconds` without a command; stops early once `until` holds (if given).
  template <typename Until>
  bool run_for(double seconds, Until until) {
    const auto ticks = static_cast<std::uint64_t>(std::llround(seconds * 1000.0));
    for (std::uint64_t i = 0; i < ticks; ++i) {
      tick();
      if (until(last)) return true;
    }
    return false;
  }
  void run_for(double seconds) {
    run_for(seconds, [](const FlightModeOutput<T>&) { return false; });
  }
  bool run_until_mode(FlightMode mode, double max_seconds) {
    return run_for(max_seconds, [mode](const FlightModeOutput<T>& o) { return o.mode == mode; });
  }

  // --- Reaching each mode the ordinary way.
  void arm() { ASSERT_EQ(tick(command<T>(CommandKind::kArm)).command_result, CommandResult::kAccepted); }
  void reach_hover(T height_m = T(1)) {
    arm();
    ASSERT_EQ(tick(takeoff_to(height_m)).command_result, CommandResult::kAccepted);
    ASSERT_TRUE(run_until_mode(FlightMode::kHover, 30.0));
  }
  void reach(FlightMode mode) {
    switch (mode) {
      case FlightMode::kDisarmed:
        return;
      case FlightMode::kArmed:
        return arm();
      case FlightMode::kTakeoff:
        arm();
        ASSERT_EQ(tick(takeoff_to(T(1))).command_result, CommandResult::kAccepted);
        return;
      case FlightMode::kHover:
        return reach_hover();
      case FlightMode::kTrajectory:
        reach_hover();
        ASSERT_EQ(tick(start<T>(ReferenceKind::kHelix)).command_result, CommandResult::kAccepted);
        return;
      case FlightMode::kLand:
        reach_hover();
        ASSERT_EQ(tick(command<T>(CommandKind::kLand)).command_result, CommandResult::kAccepted);
        return;
      case FlightMode::kFailsafeHold:
        reach_hover();
        link_alive = false;
        ASSERT_TRUE(run_until_mode(FlightMode::kFailsafeHold, 5.0));
        return;
      case FlightMode::kFailsafeDescent:
        reach_hover();
        state_alive = false;
        ASSERT_TRUE(run_until_mode(FlightMode::kFailsafeDescent, 1.0));
        return;
    }
  }

  FlightModeMachine<T> machine;
  std::uint64_t now_us = 1'000'000;
  VehicleState<T> state{};  ///< at rest on the ground at the origin
  bool has_state = true;
  bool state_alive = true;  ///< each tick brings a fresh state sample
  std::uint64_t position_dead_reckoned_us = 0;  ///< an estimator's time since its last accepted fix
  std::uint64_t state_time_us = 0;
  bool has_link = true;
  bool link_alive = true;   ///< each tick brings a ground-station heartbeat
  std::uint64_t link_time_us = 0;
  bool follow = true;       ///< the vehicle follows the closed-loop reference exactly
  HealthInputs health = healthy();
  FlightModeOutput<T> last{};

 private:
  void follow_reference(const PositionReference<T>& ref) {
    for (int i = 0; i < 3; ++i) {
      state.position_m[static_cast<std::size_t>(i)] = ref.position_m[i];
      state.velocity_m_s[static_cast<std::size_t>(i)] = ref.velocity_m_s[i];
    }
    state.euler_rad[2] = ref.yaw_rad;
    // The ground holds the vehicle up (z down: z > 0 is below the ground).
    if (state.position_m[2] > T(0)) {
      state.position_m[2] = T(0);
      state.velocity_m_s[2] = T(0);
    }
  }
};

/// How often the machine has taken the automatic transition `cause`.
template <typename T>
std::uint32_t auto_count(const Harness<T>& h, AutoTransition cause) {
  return h.machine.counters().auto_transitions[static_cast<std::size_t>(cause)];
}

}  // namespace fc::app::mode_test
