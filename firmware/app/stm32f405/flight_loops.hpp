// The two flight loops of the image, run by the HAL's tick (hal/interfaces/tick_source.hpp):
//
//   on_tick(), TIM2 at 1 kHz, priority 1:
//     drain CAN into the state receiver -> arming state machine -> when armed: every 5th
//     flight tick hand the state snapshot to the position loop and pend it; attitude loop
//     -> encode and send the rotor command (0 rad/s on every rotor when not armed) ->
//     kick the watchdog if the position loop is alive.
//   on_deferred_tick(), EXTI0 pended by on_tick, priority 2:
//     position loop on the snapshot, against the helix reference at the snapshot's time.
//
// They share the controller (which hands the attitude setpoint over lock-free itself,
// fc::LatestValue) and the snapshot (TripleBuffer, the writer being the preempting side).
// A new flight (controller reset, flight time 0) starts only while no position run is
// pending or executing, so the reset can never race one.
#pragma once

#include "firmware/app/flight_controller.hpp"

namespace fc::app {

/// Sets the flight image's configuration on a default-constructed one (built in place by
/// prepare_flight_loops(), not on the stack): PPC+NDIC+HDO, the paper's gains, the feasible
/// decay rates.
void apply_flight_configuration(FlightControllerConfig<float>& config);

/// Constructs and configures the controller (in .ccm_bss). Thread mode, before the tick.
FlightController<float>::ConfigureResult prepare_flight_loops();

/// 1 kHz loop ticks without a position-loop completion before the watchdog is no longer
/// kicked: four position periods.
inline constexpr std::uint32_t kPositionStallTicks = 20;

}  // namespace fc::app
