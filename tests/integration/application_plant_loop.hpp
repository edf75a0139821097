// The flight application (float, as the image flies) closed over the independent plant in
// process, one 1 kHz tick at a time. A test's loop says what the mode machine sees of the
// vehicle (whether there is a state, the state, its time, the position's dead-reckoned time);
// this adds a live ground-station link and a healthy boot, and the plant applies the rotor
// command from the tick that computed it.
#pragma once

#include <gtest/gtest.h>

#include <cstddef>
#include <cstdint>
#include <memory>

#include "firmware/app/flight_application.hpp"
#include "sil/plant/vehicle_simulation.hpp"
#include "tests/unit/flight_mode_test_support.hpp"

namespace fc::app::mode_test {

class ApplicationPlantLoop {
 public:
  using T = float;
  static constexpr std::uint64_t kTickUs = 1000;

  /// `controller` with the position law PPC+NDIC+HDO at the feasible decay rates; the default
  /// mode configuration and reference shapes.
  ApplicationPlantLoop(const ::sil::VehicleScenario& scenario, FlightControllerConfig<T> controller)
      : vehicle_(scenario, VehicleState<double>{}) {
    controller.position_law = PositionLawKind::kPpcNdicHdo;
    controller.set_decay_rates(FlightControllerConfig<T>::kFeasibleDecayRates);
    EXPECT_EQ(app_->configure(controller, FlightModeConfig<T>{}, ReferenceTrajectory<T>::Params{}),
              FlightApplication<T>::ConfigureResult::kOk);
  }

  FlightMode mode() const { return app_->machine().mode(); }

  // The application holds the controller: large, so off the stack.
  std::unique_ptr<FlightApplication<T>> app_ = std::make_unique<FlightApplication<T>>();
  ::sil::VehicleSimulation vehicle_;
  HealthInputs health_ = healthy();
  FlightModeOutput<T> last_{};
  RotorCommand<double> applied_{};  ///< what the plant's rotors were last commanded
  std::uint64_t tick_ = 0;

 protected:
  std::uint64_t now_us() const { return tick_ * kTickUs; }

  /// One tick of the application on `in`, whose vehicle fields (has_state, state,
  /// state_time_us, position_dead_reckoned_us) the caller set, with `command`; then one step of
  /// the plant.
  FlightModeOutput<T> tick_application(FlightModeInputs<T> in, const FlightCommand<T>& command) {
    in.now_us = now_us();
    in.has_link = true;
    in.link_time_us = in.now_us;
    in.health = health_;
    in.command = command;
    const auto r = app_->tick(in);
    last_ = r.mode;
    for (std::size_t i = 0; i < 4; ++i) applied_.rotor_speed_rad_s[i] = r.command.rotor_speed_rad_s[i];
    vehicle_.step(applied_);
    ++tick_;
    return last_;
  }
};

}  // namespace fc::app::mode_test
