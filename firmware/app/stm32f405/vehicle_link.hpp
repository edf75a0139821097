// The flight image's link to the vehicle and the ground station: state samples, the ground
// station's ppcfc.FlightCommand and the ESCs' esc.Status in; rotor commands and NodeStatus
// out. Its implementation (vehicle_link.cpp, vehicle_state_input.cpp) is the only code that
// knows the CAN driver; the frames' meaning is the shared protocol and app code
// (firmware/protocol; flight_command_link.hpp and esc_status_link.hpp, which fc_node uses
// too). The QEMU smoke image links the same input with a synthetic vehicle and ground
// station instead of bxCAN (smoke/).
//
// Contexts: prepare_vehicle_link() and start_vehicle_link() from thread mode, in that
// order, prepare before the tick starts; everything else from the 1 kHz interrupt only (the receiver, the transfer ID and the CAN driver's sending side have
// one user).
#pragma once

#include <cstdint>

#include "firmware/app/esc_status_link.hpp"
#include "firmware/app/flight_command_link.hpp"
#include "firmware/app/stm32f405/board_health.hpp"
#include "firmware/interfaces/vehicle_io.hpp"
#include "firmware/protocol/node_status.hpp"
#include "hal/interfaces/can_bus.hpp"
#include "hal/stm32f405/bxcan.hpp"

namespace fc::app {

/// The most frames one 1 kHz tick takes from the receive ring; the rest wait for the next tick.
/// At 1 Mbit/s an extended data frame with 8 data bytes is at least 131 bit times long (128
/// bits before stuffing, plus the 3-bit intermission), so at most floor(1000 / 131) + 1 = 8
/// of them end within any 1 ms window: every transfer the node receives (state, command,
/// esc.Status) is carried in such frames except its last one. Shorter frames (a transfer's
/// tail, or a babbling node) may arrive faster; they stay in the ring (16 deep: 2 ms at the
/// bus's full rate), and a flood that outruns 8 per tick overflows it, counted in
/// `bus_errors.receive_overruns`. The cap bounds the drain's work per tick for any traffic
/// (docs/target.md "The flight application's 1 ms").
inline constexpr int kMaxFramesDrainedPerTick = 8;
static_assert(kMaxFramesDrainedPerTick <= static_cast<int>(fc::hal::stm32f405::Bxcan1::kReceiveCapacity));

struct VehicleLinkCounters {
  std::uint32_t frames_received = 0;     ///< every frame drained (state, command, esc.Status)
  std::uint32_t command_frames = 0;      ///< FlightCommand frames (the link counts each refusal's reason)
  std::uint32_t esc_status_frames = 0;   ///< esc.Status frames (the receiver counts each refusal's reason)
  std::uint32_t states_accepted = 0;       ///< complete valid state transfers
  std::uint32_t frames_not_completing = 0;  ///< frames that completed no transfer (2 of 3 per transfer, plus rejects)
  std::uint32_t receiver_rejections = 0;   ///< the receiver's reject total (its counters() say why)
  std::uint32_t commands_sent = 0;
  std::uint32_t commands_not_sent = 0;     ///< no free mailbox, or CAN not started
  std::uint32_t command_values_adjusted = 0;  ///< NaN or out-of-range rotor speeds the encoder fixed
  std::uint32_t node_status_sent = 0;
  std::uint32_t node_status_not_sent = 0;  ///< no free mailbox, or CAN not started
  std::uint32_t arming_status_sent = 0;
  std::uint32_t arming_status_not_sent = 0;  ///< no free mailbox, or CAN not started
  std::uint32_t bus_off_entries = 0;       ///< transitions into bus-off (recovery is automatic: ABOM)
  std::uint32_t drains_at_limit = 0;       ///< ticks that took kMaxFramesDrainedPerTick frames (more may wait)
  fc::hal::CanBusState bus_state = fc::hal::CanBusState::kActive;
  fc::hal::CanErrorCounters bus_errors{};
};

/// Constructs the state receiver (before the 1 kHz tick may ask it for a state).
void prepare_vehicle_link();

/// Brings up CAN for the node's traffic at 1 Mbit/s (timing from the APB1 clock).
fc::hal::stm32f405::CanStartResult start_vehicle_link(std::uint32_t pclk1_hz);

/// Moves the frames received since the last call, oldest first and at most
/// kMaxFramesDrainedPerTick, into their receivers: the state's, the command link's or the ESC
/// link's.
void drain_vehicle_link();

/// The newest valid state and its receive time [us, tick_timer().now_us()]; false before
/// the first one.
bool latest_vehicle_state(fc::VehicleState<float>& state, std::uint64_t& received_us);

/// Encodes and queues one rotor command; false when it could not be queued (never blocks).
bool send_rotor_command(const fc::RotorCommand<float>& command);

/// Encodes and queues one NodeStatus from the flight controller's node (its own transfer ID).
bool send_node_status(const fc::protocol::NodeStatusMessage& status);

/// Encodes and queues one ArmingStatus (`status`: its DSDL value) from the flight controller's
/// node (its own transfer ID).
bool send_arming_status(std::uint8_t status);

/// The ground station's commands, as drained (1 kHz interrupt only).
FlightCommandLink<float>& flight_command_link();
/// The ESCs' status, as drained.
const EscStatusLink& esc_status_link();

/// What the board says about its health at boot (the flight image: the boot results,
/// flight_status.hpp; the smoke image: the same, with QEMU's missing crystal stood in for
/// after its refusal was shown, smoke/smoke_vehicle_link.cpp).
BoardHealthFacts board_health_facts();
/// An acknowledge-faults command was accepted (1 kHz interrupt): the board clears the fault
/// record and the watchdog latch for the next boot, and board_health_facts() reports them
/// acknowledged from now on.
void acknowledge_boot_faults();

const VehicleLinkCounters& vehicle_link_counters();

/// A trace point of the 1 kHz tick, between the mode machine's decision and its output (the
/// reference's sample). Empty on the board and in the smoke image (one call and return per
/// tick); the timing image stamps its instruction counter here, so that the reference's share
/// of the machine's time is measured, not bracketed (tests/target/emulated_flight_timing.cpp,
/// docs/target.md "Loops, reference and CAN work, exactly").
void trace_modes_decided();

}  // namespace fc::app
