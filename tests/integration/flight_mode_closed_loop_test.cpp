// The mode machine flying the firmware's FlightController against the independent plant
// (paper disturbances, perturbed parameters), in float as the image flies: arm, takeoff,
// hover within 1 cm, the helix from the hover point inside the PPC envelope, hold, kill.
// The plant has no ground, so landing and touchdown are left to the mode machine's own tests.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "firmware/app/flight_controller.hpp"
#include "firmware/app/flight_mode_machine.hpp"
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
  ClosedLoop() : vehicle_(sil::VehicleScenario{}, fc::VehicleState<double>{}) {
    fc::FlightControllerConfig<T> c = fc::FlightControllerConfig<T>::paper();
    c.position_law = fc::PositionLawKind::kPpcNdicHdo;
    c.set_decay_rates(fc::FlightControllerConfig<T>::kFeasibleDecayRates);
    EXPECT_EQ(controller_->configure(c), fc::FlightController<T>::ConfigureResult::kOk);
    fc::app::FlightModeConfig<T> m;
    m.vehicle = c.vehicle;
    m.tilt_max_rad = c.tilt_max_rad;
    m.lift_min_over_weight = c.lift_min_over_weight;
    m.lift_max_over_weight = c.lift_max_over_weight;
    EXPECT_TRUE(machine_.configure(m));
    health_.fault_record_unread = false;
    health_.crystal_running = true;
    health_.watchdog_reset_unacknowledged = false;
    health_.parameters_valid = true;
    health_.escs_reporting = true;
  }

  fc::app::FlightModeOutput<T> tick(fc::app::FlightCommand<T> command = {}) {
    const std::uint64_t now_us = tick_ * kTickUs;
    fc::app::FlightModeInputs<T> in;
    in.now_us = now_us;
    in.has_state = true;
    in.state_time_us = now_us;
    in.state = fc::cast_state<T>(vehicle_.measure());
    in.has_link = true;
    in.link_time_us = now_us;
    in.health = health_;
    in.command = command;
    last_ = machine_.update(in);
    fc::RotorCommand<double> applied{};
    if (last_.drive == RotorDrive::kClosedLoop) {
      if (last_.start_flight) controller_->reset();
      const fc::RotorCommand<T> c = controller_->tick(in.state, last_.reference);
      for (std::size_t i = 0; i < 4; ++i) applied.rotor_speed_rad_s[i] = c.rotor_speed_rad_s[i];
    } else {
      for (std::size_t i = 0; i < 4; ++i) applied.rotor_speed_rad_s[i] = last_.rotor_command.rotor_speed_rad_s[i];
    }
    last_applied_ = applied;
    vehicle_.step(applied);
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

  fc::app::FlightModeMachine<T> machine_;
  std::unique_ptr<fc::FlightController<T>> controller_ = std::make_unique<fc::FlightController<T>>();
  sil::VehicleSimulation vehicle_;
  fc::app::HealthInputs health_{};
  fc::app::FlightModeOutput<T> last_{};
  fc::RotorCommand<double> last_applied_{};
  std::uint64_t tick_ = 0;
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
  for (int k = 0; k < 15000 && loop.machine_.mode() == FlightMode::kTakeoff; ++k) loop.tick();
  ASSERT_EQ(loop.machine_.mode(), FlightMode::kHover);
  // Hover for 20 s; over the last 5 s every axis within 1 cm of the hover point.
  double worst_hover_m = 0.0;
  for (int k = 0; k < 20000; ++k) {
    loop.tick();
    if (k >= 15000) worst_hover_m = std::fmax(worst_hover_m, loop.error_m().cwiseAbs().maxCoeff());
  }
  ASSERT_EQ(loop.machine_.mode(), FlightMode::kHover);
  EXPECT_LT(worst_hover_m, 0.01);
  // The helix from the hover point: inside the controller's own envelope on every tick, the
  // PPC transform never clamped, never at the tilt limit.
  fc::app::FlightCommand<T> helix = command(CommandKind::kStartReference);
  helix.reference = fc::ReferenceKind::kHelix;
  ASSERT_EQ(loop.tick(helix).command_result, CommandResult::kAccepted);
  const std::uint32_t clamps_before = loop.controller_->status().envelope_clamp_count;
  const std::uint32_t tilt_before = loop.controller_->status().tilt_limited_count;
  double worst_over_rho = 0.0;
  double worst_helix_m = 0.0;
  for (int k = 0; k < 30000; ++k) {
    loop.tick();
    const fc::Vec3<double> e = loop.error_m();
    for (int i = 0; i < 3; ++i) {
      worst_over_rho =
          std::fmax(worst_over_rho, std::fabs(e[i]) / static_cast<double>(loop.controller_->status().envelope_m[i]));
    }
    worst_helix_m = std::fmax(worst_helix_m, e.cwiseAbs().maxCoeff());
  }
  ASSERT_EQ(loop.machine_.mode(), FlightMode::kTrajectory);
  EXPECT_LT(worst_over_rho, 1.0);
  EXPECT_LT(worst_helix_m, 0.01);
  EXPECT_EQ(loop.controller_->status().envelope_clamp_count, clamps_before);
  EXPECT_EQ(loop.controller_->status().tilt_limited_count, tilt_before);
  // Hold, then kill: the rotors get 0 rad/s on the kill's own tick.
  EXPECT_EQ(loop.tick(command(CommandKind::kHold)).mode, FlightMode::kHover);
  for (int k = 0; k < 2000; ++k) loop.tick();
  const auto out = loop.tick(command(CommandKind::kKill));
  EXPECT_EQ(out.mode, FlightMode::kDisarmed);
  for (const double w : loop.last_applied_.rotor_speed_rad_s) EXPECT_EQ(w, 0.0);
}

}  // namespace
