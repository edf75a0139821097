// The flight application of one 1 kHz tick: the mode machine decides, the flight controller
// flies what it decides. The glue a node or an image needs between its HAL and the rotors,
// in one platform-free place (issue 9: one flight application for the image and fc_node).
//
//   tick(inputs, schedule): mode machine update -> if closed loop: reset the controller when a
//   flight starts, then FlightController::tick(state, reference) (kPositionFirst) or
//   tick_position_deferred() (kPositionDeferred, the image's order); otherwise the machine's
//   rotor command (stopped, idle, or the open-loop descent). fc_node's single-thread schedule.
//
//   The split schedule (the STM32F405 image: attitude side in a 1 kHz interrupt, position loop
//   deferred to a lower-priority one, firmware/app/stm32f405/flight_loops.cpp):
//     1 kHz: decide_modes(inputs), then mode_output(inputs, decided) -> start_flight() when
//            the output says start_flight (the caller first lets a running position_tick()
//            finish) -> on every closed-loop tick prepare_position_input(), which on every
//            position_divider-th one fills the PositionInput to hand to the position side ->
//            attitude_tick(flight tick, state, output);
//     deferred: position_tick(input.flight_tick, input.state, input.reference).
//   On one thread, with position_tick() run before attitude_tick() on a position tick, the
//   pieces give tick(kPositionFirst)'s rotor commands bit for bit; run after it, as the image's
//   interrupts run them, tick(kPositionDeferred)'s; the velocity mean over the position
//   period included (FlightControllerConfig::flight()). Both tested in
//   flight_application_split_test.cpp.
//
// The authority numbers of the mode machine (tilt, lift limits, vehicle model) are copied
// from the controller's configuration, so the admission check judges the limits the
// controller really applies. Large (it owns the controller): allocate it statically or once.
#pragma once

#include "firmware/app/flight_controller.hpp"
#include "firmware/app/flight_mode_machine.hpp"

namespace fc::app {

/// What the 1 kHz side hands the position loop on a position tick: the flight tick, the state
/// the loop flies on (the period's velocity mean in flight()) and the reference.
template <typename T>
struct PositionInput {
  std::uint64_t flight_tick = 0;
  VehicleState<T> state{};
  PositionReference<T> reference{};
};

template <typename T>
class FlightApplication {
 public:
  enum class ConfigureResult : std::uint8_t { kOk, kBadController, kBadModes };

  /// `modes`' authority fields are overwritten with the controller's. On failure the
  /// machine stays unconfigured and refuses to arm (kParametersInvalid).
  ConfigureResult configure(const FlightControllerConfig<T>& controller, FlightModeConfig<T> modes,
                            const typename ReferenceTrajectory<T>::Params& reference_shapes) {
    if (controller_.configure(controller) != FlightController<T>::ConfigureResult::kOk) {
      return ConfigureResult::kBadController;
    }
    modes.vehicle = controller.vehicle;
    modes.tilt_max_rad = controller.tilt_max_rad;
    modes.lift_min_over_weight = controller.lift_min_over_weight;
    modes.lift_max_over_weight = controller.lift_max_over_weight;
    if (!machine_.configure(modes, reference_shapes)) return ConfigureResult::kBadModes;
    return ConfigureResult::kOk;
  }

  struct TickResult {
    RotorCommand<T> command{};
    FlightModeOutput<T> mode{};
  };

  TickResult tick(const FlightModeInputs<T>& in, LoopSchedule schedule = LoopSchedule::kPositionFirst) {
    TickResult r;
    r.mode = machine_.update(in);
    if (r.mode.drive == RotorDrive::kAttitudeHeld) {
      r.command = controller_.attitude_hold_tick(in.state, r.mode.attitude_setpoint, r.mode.yaw_reference_rad);
      return r;
    }
    if (r.mode.drive != RotorDrive::kClosedLoop) {
      r.command = r.mode.rotor_command;
      return r;
    }
    if (r.mode.start_flight) {
      controller_.reset();
      ++flights_started_;
    }
    r.command = schedule == LoopSchedule::kPositionDeferred ? controller_.tick_position_deferred(in.state, r.mode.reference)
                                                            : controller_.tick(in.state, r.mode.reference);
    return r;
  }

  // --- The split schedule (see the header).
  /// The mode machine's tick alone, in its two steps (FlightModeMachine::decide and
  /// output_after): every tick calls both, in this order, on the same inputs.
  CommandResult decide_modes(const FlightModeInputs<T>& in) { return machine_.decide(in); }
  FlightModeOutput<T> mode_output(const FlightModeInputs<T>& in, CommandResult decided) {
    return machine_.output_after(in, decided);
  }
  /// A closed-loop flight starts: the controller starts fresh. No position_tick() may run meanwhile.
  void start_flight() {
    controller_.reset();
    ++flights_started_;
  }
  /// The 1 kHz side of one tick: the attitude loop on the position loop's newest setpoint
  /// (closed loop), on the machine's setpoint (attitude held: no position_tick() may run
  /// meanwhile), or the machine's rotor command. `flight_tick`: ticks since start_flight().
  RotorCommand<T> attitude_tick(std::uint64_t flight_tick, const VehicleState<T>& state, const FlightModeOutput<T>& mode) {
    switch (mode.drive) {
      case RotorDrive::kClosedLoop:
        return controller_.attitude_tick(flight_tick, state, mode.reference.yaw_rad);
      case RotorDrive::kAttitudeHeld:
        return controller_.attitude_hold_tick(flight_tick, state, mode.attitude_setpoint, mode.yaw_reference_rad);
      default:
        return mode.rotor_command;
    }
  }
  /// The 1 kHz side's share of the position loop, on every closed-loop tick before
  /// attitude_tick(): the velocity mean (FlightController::prepare_position_state) and, on a
  /// position tick (`input` not null), the loop's whole input written into *input.
  void prepare_position_input(std::uint64_t flight_tick, const VehicleState<T>& state, const FlightModeOutput<T>& mode,
                              PositionInput<T>* input) {
    if (input == nullptr) {
      controller_.prepare_position_state(state, nullptr);
      return;
    }
    input->flight_tick = flight_tick;
    input->state = state;
    controller_.prepare_position_state(state, &input->state);
    input->reference = mode.reference;
  }
  /// The deferred side: the position loop for flight tick `flight_tick` (a multiple of the
  /// position divider) on that tick's state and reference.
  void position_tick(std::uint64_t flight_tick, const VehicleState<T>& state, const PositionReference<T>& reference) {
    controller_.position_tick(flight_tick, state, reference);
  }

  const FlightModeMachine<T>& machine() const { return machine_; }
  const FlightController<T>& controller() const { return controller_; }
  std::uint32_t flights_started() const { return flights_started_; }

 private:
  FlightController<T> controller_{};
  FlightModeMachine<T> machine_{};
  std::uint32_t flights_started_ = 0;
};

}  // namespace fc::app
