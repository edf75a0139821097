// The two flight loops of the image, run by the HAL's tick (hal/interfaces/tick_source.hpp),
// flying the shared flight application (firmware/app/flight_application.hpp) on its split
// schedule:
//
//   on_tick(), TIM2 at 1 kHz, priority 1:
//     drain CAN (state, the ground station's FlightCommand, the ESCs' esc.Status) -> at most
//     one command from the command link -> the mode machine (pre-arm health from the board,
//     board_health.hpp) -> the rotors: the machine's own command (stopped, idle, the open-loop
//     descent), or closed loop: start a flight when the machine says so, every 5th flight
//     tick hand (flight tick, state, reference) to the position loop and pend it, attitude
//     loop -> encode and send the rotor command -> NodeStatus when due (1 Hz, and at once with
//     an answer) -> ArmingStatus when due (2 Hz, and at once on an armed-state change) -> kick
//     the watchdog if the position loop is alive.
//   on_deferred_tick(), EXTI0 pended by on_tick, priority 2:
//     position loop on the handed-over state and reference.
//
// They share the controller (which hands the attitude setpoint over lock-free itself,
// fc::LatestValue) and the hand-over (TripleBuffer, the writer being the preempting side).
// A flight starts (controller reset, flight tick 0) only while no position run is pending or
// executing, so the reset can never race one; until then the previous command is repeated.
#pragma once

#include "firmware/app/flight_application.hpp"

namespace fc::app {

/// The flight image's controller configuration: PPC+NDIC+HDO in the flight configuration
/// (FlightControllerConfig::flight(), docs/derivation.md section 21: the barrier-gain law,
/// the HDO's constant mode, the measured rates, the jump gates, the velocity mean over the
/// position period, the feasible decay rates). Returned by value so that
/// prepare_flight_loops() builds it in place in static storage, not on the start-up stack.
FlightControllerConfig<float> flight_image_configuration();

/// Constructs and configures the flight application (in .ccm_bss): the controller with
/// flight_image_configuration(), the mode machine with FlightModeConfig's defaults
/// (docs/flight-modes.md) and the guidance's reference shapes. Thread mode, before the tick.
FlightApplication<float>::ConfigureResult prepare_flight_loops();

/// The application, for reports (thread mode reads it only while the loops cannot change
/// what it reads, or accepts a torn counter).
const FlightApplication<float>& flight_application();

/// The mode machine's output of the last tick (1 kHz interrupt only: the smoke image's
/// synthetic vehicle follows its reference).
const FlightModeOutput<float>& last_mode_output();

/// 1 kHz loop ticks without a position-loop completion before the watchdog is no longer
/// kicked: four position periods.
inline constexpr std::uint32_t kPositionStallTicks = 20;

}  // namespace fc::app
