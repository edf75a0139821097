// The mode machine flying the firmware's FlightController against the independent plant
// (paper disturbances, perturbed parameters), in float as the image flies: arm, takeoff,
// hover within 1 cm, the helix from the hover point inside the PPC envelope, hold, kill.
// The plant has no ground, so landing and touchdown are left to the mode machine's own tests.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>

#include "firmware/app/flight_application.hpp"
#include "sil/plant/vehicle_simulation.hpp"

namespace {

using T = float;
using fc::app::CommandKind;
using fc::app::CommandResult;
using fc::app::FlightMode;
using fc::app::RotorDrive;

constexpr std::uint64_t kTickUs = 1000;

class ClosedLoop {
 public:
  static sil::VehicleScenario scenario(bool paper_disturbances) {
    sil::VehicleScenario s;  // the paper's perturbed plant (C_L 5 % below nominal), ideal sensors
    s.disturbances.enabled = paper_disturbances;
    return s;
  }

  explicit ClosedLoop(bool paper_disturbances = true) : vehicle_(scenario(paper_disturbances), fc::VehicleState<double>{}) {
    fc::FlightControllerConfig<T> c = fc::FlightControllerConfig<T>::paper();
    c.position_law = fc::PositionLawKind::kPpcNdicHdo;
    c.set_decay_rates(fc::FlightControllerConfig<T>::kFeasibleDecayRates);
    EXPECT_EQ(app_->configure(c, fc::app::FlightModeConfig<T>{}, fc::ReferenceTrajectory<T>::Params{}),
              fc::app::FlightApplication<T>::ConfigureResult::kOk);
    health_.fault_record_unread = false;
    health_.crystal_running = true;
    health_.watchdog_reset_unacknowledged = false;
    health_.parameters_valid = true;
    health_.escs_reporting = true;
    health_.esc_errors_steady = true;
  }

  fc::app::FlightModeOutput<T> tick(fc::app::FlightCommand<T> command = {}) {
    const std::uint64_t now_us = tick_ * kTickUs;
    fc::app::FlightModeInputs<T> in;
    in.now_us = now_us;
    in.has_state = true;
    if (state_alive_) {
      state_time_us_ = now_us;
      state_ = fc::cast_state<T>(vehicle_.measure());
    }
    in.state_time_us = state_time_us_;
    in.state = state_;
    in.has_link = true;
    in.link_time_us = now_us;
    in.health = health_;
    in.command = command;
    const auto r = app_->tick(in);
    last_ = r.mode;
    for (std::size_t i = 0; i < 4; ++i) last_applied_.rotor_speed_rad_s[i] = r.command.rotor_speed_rad_s[i];
    vehicle_.step(last_applied_);
    ++tick_;
    return last_;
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
  fc::app::FlightMode mode() const { return app_->machine().mode(); }
  const fc::FlightControllerStatus<T>& status() const { return app_->controller().status(); }

  // The application holds the controller: large, so off the stack.
  std::unique_ptr<fc::app::FlightApplication<T>> app_ = std::make_unique<fc::app::FlightApplication<T>>();
  sil::VehicleSimulation vehicle_;
  fc::app::HealthInputs health_{};
  fc::app::FlightModeOutput<T> last_{};
  fc::RotorCommand<double> last_applied_{};
  std::uint64_t tick_ = 0;
  bool state_alive_ = true;  ///< false: no new state reaches the controller (the link is cut)
  std::uint64_t state_time_us_ = 0;
  fc::VehicleState<T> state_{};
};

fc::app::FlightCommand<T> command(CommandKind kind) {
  fc::app::FlightCommand<T> c;
  c.kind = kind;
  return c;
}

TEST(FlightModeClosedLoop, TakeoffHoverHelixHoldKill) {
  ClosedLoop loop;
  ASSERT_EQ(loop.tick(command(CommandKind::kArm)).command_result, CommandResult::kAccepted);
  fc::app::FlightCommand<T> takeoff = command(CommandKind::kTakeoff);
  takeoff.height_m = 1.5F;
  ASSERT_EQ(loop.tick(takeoff).command_result, CommandResult::kAccepted);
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
  fc::app::FlightCommand<T> helix = command(CommandKind::kStartReference);
  helix.reference = fc::ReferenceKind::kHelix;
  ASSERT_EQ(loop.tick(helix).command_result, CommandResult::kAccepted);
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
  EXPECT_EQ(loop.tick(command(CommandKind::kHold)).mode, FlightMode::kHover);
  for (int k = 0; k < 2000; ++k) loop.tick();
  const auto out = loop.tick(command(CommandKind::kKill));
  EXPECT_EQ(out.mode, FlightMode::kDisarmed);
  for (const double w : loop.last_applied_.rotor_speed_rad_s) EXPECT_EQ(w, 0.0);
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
  EXPECT_EQ(loop.tick(command(CommandKind::kArm)).command_result, CommandResult::kAccepted);
  fc::app::FlightCommand<T> takeoff = command(CommandKind::kTakeoff);
  takeoff.height_m = 3.0F;
  EXPECT_EQ(loop.tick(takeoff).command_result, CommandResult::kAccepted);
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
    for (const double w : loop.last_applied_.rotor_speed_rad_s) EXPECT_EQ(w, loop.last_applied_.rotor_speed_rad_s[0]);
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
  for (const double w : loop.last_applied_.rotor_speed_rad_s) EXPECT_EQ(w, 0.0);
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
