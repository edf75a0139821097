// DroneCAN glue of the flight image: bxCAN1 frames -> the vehicle input
// (vehicle_state_input.cpp), rotor commands -> uavcan.equipment.esc.RawCommand and the node's
// uavcan.protocol.NodeStatus and uavcan.equipment.safety.ArmingStatus -> bxCAN1, from the flight controller's node ID; the board's
// health facts from the boot results.
#include "firmware/app/stm32f405/vehicle_link.hpp"

#include "firmware/app/stm32f405/flight_status.hpp"
#include "firmware/app/stm32f405/vehicle_state_input.hpp"
#include "firmware/model/vehicle_model.hpp"
#include "firmware/protocol/arming_status.hpp"
#include "firmware/protocol/dronecan_id.hpp"
#include "firmware/protocol/raw_command.hpp"
#include "firmware/protocol/transfer_id.hpp"
#include "hal/stm32f405/can_arrival.hpp"
#include "hal/stm32f405/tick_timer.hpp"

namespace fc::app {
namespace {

namespace hal = fc::hal::stm32f405;
namespace protocol = fc::protocol;

/// 8191 is the rotor's top speed, the mixer's ceiling (firmware/model/vehicle_model.hpp).
constexpr protocol::RawCommandScaling kScaling{fc::VehicleModel<float>::paper_nominal().rotor_speed_max_rad_s};
std::uint8_t g_transfer_id = 0;
std::uint8_t g_arming_status_transfer_id = 0;  ///< its own: DroneCAN counts per data type and node

/// Queues one encoded status frame into a bxCAN1 mailbox (never blocks). DroneCAN: the
/// transfer ID advances once per transfer that went out, so only a queued frame advances it.
bool queue_counted(const protocol::CanFrame& frame, std::uint8_t& transfer_id, std::uint32_t& sent,
                   std::uint32_t& not_sent) {
  if (!hal::can1().try_send(frame)) {
    ++not_sent;
    return false;
  }
  transfer_id = protocol::next_transfer_id(transfer_id);
  ++sent;
  return true;
}

}  // namespace

void drain_vehicle_link() {
  auto& can = hal::can1();
  const hal::ArrivalClock arrivals(hal::tick_timer().tick_count(), hal::TickTimer::kPeriodUs);
  protocol::CanFrame frame;
  std::uint32_t arrival_tick = 0;
  int drained = 0;
  for (; drained < kMaxFramesDrainedPerTick && can.try_receive_stamped(frame, arrival_tick); ++drained) {
    feed_vehicle_frame(frame, arrivals.period_start_us(arrival_tick));
  }
  VehicleLinkCounters& counters = vehicle_link_counters_for_update();
  if (drained == kMaxFramesDrainedPerTick) ++counters.drains_at_limit;
  const fc::hal::CanBusState state = can.state();
  if (state == fc::hal::CanBusState::kBusOff && counters.bus_state != fc::hal::CanBusState::kBusOff) {
    ++counters.bus_off_entries;
  }
  counters.bus_state = state;
  counters.bus_errors = can.error_counters();
}

bool send_rotor_command(const fc::RotorCommand<float>& command) {
  VehicleLinkCounters& counters = vehicle_link_counters_for_update();
  protocol::RawCommandEncodeFlags flags;
  const protocol::CanFrame frame =
      protocol::encode_raw_command(command, kScaling, g_transfer_id, protocol::kFlightControllerNodeId, &flags);
  counters.command_values_adjusted += static_cast<std::uint32_t>(flags.nan_count) + flags.clamped_count;
  if (!hal::can1().try_send(frame)) {
    ++counters.commands_not_sent;
    return false;
  }
  // DroneCAN: the transfer ID advances once per transfer that went out.
  g_transfer_id = protocol::next_transfer_id(g_transfer_id);
  ++counters.commands_sent;
  return true;
}

bool send_node_status(const protocol::NodeStatusMessage& status) {
  VehicleLinkCounters& counters = vehicle_link_counters_for_update();
  std::uint8_t& transfer_id = node_status_transfer_id();
  return queue_counted(protocol::encode_node_status(status, transfer_id, protocol::kFlightControllerNodeId), transfer_id,
                       counters.node_status_sent, counters.node_status_not_sent);
}

bool send_arming_status(std::uint8_t status) {
  VehicleLinkCounters& counters = vehicle_link_counters_for_update();
  return queue_counted(
      protocol::encode_arming_status(status, g_arming_status_transfer_id, protocol::kFlightControllerNodeId),
      g_arming_status_transfer_id, counters.arming_status_sent, counters.arming_status_not_sent);
}

BoardHealthFacts board_health_facts() {
  return health_facts_of(g_flight_status.boot, g_flight_status.attitude.boot_faults_acknowledged);
}

void acknowledge_boot_faults() { acknowledge_boot_faults_on_board(g_flight_status.attitude); }

void trace_modes_decided() {}

}  // namespace fc::app
