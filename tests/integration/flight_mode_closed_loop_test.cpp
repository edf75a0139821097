// The mode machine flying the firmware's FlightController against the independent plant
// (paper disturbances, perturbed parameters), in float, in the paper's configuration: arm, takeoff,
// hover within 1 cm, the helix from the hover point inside the PPC envelope, hold, kill.
// The plant has no ground, so landing and touchdown are left to the mode machine's own tests.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>

#include "tests/integration/application_plant_loop.hpp"

namespace {

using T = float;
using fc::app::CommandKind;
using fc::app::CommandResult;
using fc::app::FlightMode;
using fc::app::mode_test::command;
using fc::app::mode_test::start;
using fc::app::mode_test::takeoff_to;

/// The paper's controller on the state the plant measures (ideal sensors), or on the last one
/// when the state is cut.
class ClosedLoop : public fc::app::mode_test::ApplicationPlantLoop {
 public:
  static sil::VehicleScenario scenario(bool paper_disturbances) {
    sil::VehicleScenario s;  // the paper's perturbed plant (C_L 5 % below nominal), ideal sensors
    s.disturbances.enabled = paper_disturbances;
    return s;
  }

  explicit ClosedLoop(bool paper_disturbances = true)
      : ApplicationPlantLoop(scenario(paper_disturbances), fc::FlightControllerConfig<T>::paper()) {}

  fc::app::FlightModeOutput<T> tick(const fc::app::FlightCommand<T>& command = {}) {
    if (state_alive_) {
      state_time_us_ = now_us();
      state_ = fc::cast_state<T>(vehicle_.measure());
    }
    fc::app::FlightModeInputs<T> in;
    in.has_state = true;
    in.state_time_us = state_time_us_;
    in.state = state_;
    return tick_application(in, command);
  }

  /// The true position's distance from the reference this tick tracked, per axis (m).
  fc::Vec3<double> error_m() const {
    const fc::VehicleState<double> s = vehicle_.truth();
    fc::Vec3<double> e;
    for (int i = 0; i < 3; ++i) {
      e[i] = s.position_m[static_cast<std::size_t>(i)] - static_cast<double>(last_.reference.position_m[i]);
    }
    return e;
  }
  const fc::FlightControllerStatus<T>& status() const { return app_->controller().status(); }

  bool state_alive_ = true;  ///< false: no new state reaches the controller (the link is cut)
  std::uint64_t state_time_us_ = 0;
  fc::VehicleState<T> state_{};
};

TEST(FlightModeClosedLoop, TakeoffHoverHelixHoldKill) {
  ClosedLoop loop;
  ASSERT_EQ(loop.tick(command<T>(CommandKind::kArm)).command_result, CommandResult::kAccepted);
  ASSERT_EQ(loop.tick(takeoff_to(1.5F)).command_result, CommandResult::kAccepted);
  // Takeoff to hover: the arrival tolerance (5 cm, 0.1 m/s) is met within 15 s.
  for (int k = 0; k < 15000 && loop.mode() == FlightMode::kTakeoff; ++k) loop.tick();
  ASSERT_EQ(loop.mode(), FlightMode::kHover);
  // Hover for 20 s; over the last 5 s every axis within 1 cm of the hover point.
  double worst_hover_m = 0.0;
  for (int k = 0; k < 20000; ++k) {
    loop.tick();
    if (k >= 15000) worst_hover_m = std::fmax(worst_hover_m, loop.error_m().cwiseAbs().maxCoeff());
  }
  ASSERT_EQ(loop.mode(), FlightMode::kHover);
  EXPECT_LT(worst_hover_m, 0.01);
  // The helix from the hover point: inside the controller's own envelope on every tick, the
  // PPC transform never clamped, never at the tilt limit.
  ASSERT_EQ(loop.tick(start<T>(fc::ReferenceKind::kHelix)).command_result, CommandResult::kAccepted);
  const std::uint32_t clamps_before = loop.status().envelope_clamp_count;
  const std::uint32_t tilt_before = loop.status().tilt_limited_count;
  double worst_over_rho = 0.0;
  double worst_helix_m = 0.0;
  for (int k = 0; k < 30000; ++k) {
    loop.tick();
    const fc::Vec3<double> e = loop.error_m();
    for (int i = 0; i < 3; ++i) {
      worst_over_rho =
          std::fmax(worst_over_rho, std::fabs(e[i]) / static_cast<double>(loop.status().envelope_m[i]));
    }
    worst_helix_m = std::fmax(worst_helix_m, e.cwiseAbs().maxCoeff());
  }
  ASSERT_EQ(loop.mode(), FlightMode::kTrajectory);
  EXPECT_LT(worst_over_rho, 1.0);
  EXPECT_LT(worst_helix_m, 0.01);
  EXPECT_EQ(loop.status().envelope_clamp_count, clamps_before);
  EXPECT_EQ(loop.status().tilt_limited_count, tilt_before);
  // Hold, then kill: the rotors get 0 rad/s on the kill's own tick.
  EXPECT_EQ(loop.tick(command<T>(CommandKind::kHold)).mode, FlightMode::kHover);
  for (int k = 0; k < 2000; ++k) loop.tick();
  const auto out = loop.tick(command<T>(CommandKind::kKill));
  EXPECT_EQ(out.mode, FlightMode::kDisarmed);
  for (const double w : loop.applied_.rotor_speed_rad_s) EXPECT_EQ(w, 0.0);
  EXPECT_EQ(loop.app_->flights_started(), 1U);
}

struct DescentRecord {
  double fallen_m = 0.0;
  double duration_s = 0.0;
  double speed_at_stop_m_s = 0.0;
  double max_tilt_rad = 0.0;
  double tilt_at_1s_rad = 0.0;
};

/// Hover 3 m up, cut the state, record the open-loop descent on the plant's truth.
DescentRecord descend_after_state_loss(ClosedLoop& loop) {
  DescentRecord r;
  EXPECT_EQ(loop.tick(command<T>(CommandKind::kArm)).command_result, CommandResult::kAccepted);
  EXPECT_EQ(loop.tick(takeoff_to(3.0F)).command_result, CommandResult::kAccepted);
  for (int k = 0; k < 20000 && loop.mode() != FlightMode::kHover; ++k) loop.tick();
  EXPECT_EQ(loop.mode(), FlightMode::kHover);
  for (int k = 0; k < 5000; ++k) loop.tick();
  loop.state_alive_ = false;
  int ticks_to_failsafe = 0;
  while (loop.mode() == FlightMode::kHover && ticks_to_failsafe < 1000) {
    loop.tick();
    ++ticks_to_failsafe;
  }
  EXPECT_EQ(loop.mode(), FlightMode::kFailsafeDescent);
  EXPECT_EQ(ticks_to_failsafe, 51);  // the first tick on which the newest sample is older than 50 ms
  const double z0_m = loop.vehicle_.truth().position_m[2];
  int ticks = 0;
  while (loop.mode() == FlightMode::kFailsafeDescent) {
    for (const double w : loop.applied_.rotor_speed_rad_s) EXPECT_EQ(w, loop.applied_.rotor_speed_rad_s[0]);
    const fc::VehicleState<double> s = loop.vehicle_.truth();
    const double tilt = std::fmax(std::fabs(s.euler_rad[0]), std::fabs(s.euler_rad[1]));
    r.max_tilt_rad = std::fmax(r.max_tilt_rad, tilt);
    if (ticks == 1000) r.tilt_at_1s_rad = tilt;
    r.speed_at_stop_m_s = s.velocity_m_s[2];
    loop.tick();
    ++ticks;
  }
  r.duration_s = 1e-3 * ticks;
  r.fallen_m = loop.vehicle_.truth().position_m[2] - z0_m;
  EXPECT_EQ(loop.mode(), FlightMode::kDisarmed);
  for (const double w : loop.applied_.rotor_speed_rad_s) EXPECT_EQ(w, 0.0);
  std::printf("descent: %.3f m in %.3f s, %.3f m/s at the stop, tilt %.4f rad at 1 s, max %.4f rad\n", r.fallen_m,
              r.duration_s, r.speed_at_stop_m_s, r.tilt_at_1s_rad, r.max_tilt_rad);
  // No re-arm: the state comes back, the machine stays disarmed.
  loop.state_alive_ = true;
  for (int k = 0; k < 5000; ++k) loop.tick();
  EXPECT_EQ(loop.mode(), FlightMode::kDisarmed);
  return r;
}

TEST(FlightModeClosedLoop, StateLossInStillAirGivesTheBoundedLevelDescentThenStopsTheRotors) {
  ClosedLoop loop(false);
  const DescentRecord r = descend_after_state_loss(loop);
  const fc::app::FlightModeConfig<T>& c = loop.app_->machine().config();
  EXPECT_NEAR(r.duration_s, double(c.descent_stop_after_s), 2e-3);
  // The plant's rotors give 5 % less lift than the controller's nominal coefficient.
  const double bound_m_s = double(fc::app::descent_speed_bound_m_s(c, c.descent_stop_after_s, T(0.05)));
  EXPECT_GT(r.speed_at_stop_m_s, 0.0);  // it descends
  EXPECT_LE(r.speed_at_stop_m_s, bound_m_s);
  EXPECT_LT(r.max_tilt_rad, 1e-3);  // equal rotors, no disturbance torque: level
}

// The limit docs/flight-modes.md states: without a state there is no feedback, and the paper's
// disturbance torques (1 to 2 rad/s^2 of angular acceleration) tumble a vehicle on equal
// rotors within a second. This records that the failsafe is NOT bounded then.
TEST(FlightModeClosedLoop, StateLossUnderThePapersDisturbanceTorquesIsNotLevel) {
  ClosedLoop loop(true);
  const DescentRecord r = descend_after_state_loss(loop);
  EXPECT_GT(r.tilt_at_1s_rad, 0.5);
}

}  // namespace
