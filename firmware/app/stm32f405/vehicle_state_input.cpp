#include "firmware/app/stm32f405/vehicle_state_input.hpp"

#include <array>

#include "firmware/app/stm32f405/static_object.hpp"
#include "firmware/protocol/dronecan_id.hpp"
#include "firmware/protocol/esc_status.hpp"
#include "firmware/protocol/flight_command.hpp"
#include "firmware/protocol/vehicle_state_receiver.hpp"

namespace fc::app {
namespace {

namespace hal = fc::hal::stm32f405;
namespace protocol = fc::protocol;

__attribute__((section(".ccm_bss"))) StaticObject<protocol::VehicleStateReceiver> g_receiver;
__attribute__((section(".ccm_bss"))) StaticObject<FlightCommandLink<float>> g_command_link;
__attribute__((section(".ccm_bss"))) StaticObject<EscStatusLink> g_esc_link;
VehicleLinkCounters g_counters;
std::uint8_t g_node_status_transfer_id = 0;

}  // namespace

void prepare_vehicle_link() {
  g_receiver.construct();  // default config: the plant's node ID, 1 ms transfer timeout
  g_command_link.construct();  // from the ground station's node ID to the flight controller's
  g_esc_link.construct();      // from the plant's ESCs
}

hal::CanStartResult start_vehicle_link(std::uint32_t pclk1_hz) {
  const hal::CanBitTiming* timing = hal::can_timing_1mbit(pclk1_hz);
  if (timing == nullptr) return hal::CanStartResult::kBadTiming;
  static constexpr std::array<hal::CanAcceptanceFilter, 3> kFilters{
      hal::CanAcceptanceFilter{protocol::kFlightControllerRxFilter.id, protocol::kFlightControllerRxFilter.mask},
      hal::CanAcceptanceFilter{protocol::kFlightControllerCommandRxFilter.id, protocol::kFlightControllerCommandRxFilter.mask},
      hal::CanAcceptanceFilter{protocol::kFlightControllerEscStatusRxFilter.id,
                               protocol::kFlightControllerEscStatusRxFilter.mask}};
  return hal::can1().start(hal::CanConfig{*timing, kFilters});
}

void feed_vehicle_frame(const protocol::CanFrame& frame, std::uint64_t received_us) {
  ++g_counters.frames_received;
  if (g_command_link.get().offer_frame(frame, received_us)) {
    ++g_counters.command_frames;
    return;
  }
  // The ESC monitor judges ages on the tick's clock, which is the receive stamps' clock here.
  if (g_esc_link.get().offer_frame(frame, received_us, received_us)) {
    ++g_counters.esc_status_frames;
    return;
  }
  if (g_receiver.get().accept(frame, received_us)) {
    ++g_counters.states_accepted;
  } else {
    ++g_counters.frames_not_completing;
  }
  g_counters.receiver_rejections = g_receiver.get().counters().rejected();
}

bool latest_vehicle_state(fc::VehicleState<float>& state, std::uint64_t& received_us) {
  const protocol::VehicleStateReceiver& receiver = g_receiver.get();
  if (!receiver.has_state()) return false;
  state = receiver.latest_state();
  received_us = receiver.latest_timestamp_us();
  return true;
}

VehicleLinkCounters& vehicle_link_counters_for_update() { return g_counters; }
std::uint8_t& node_status_transfer_id() { return g_node_status_transfer_id; }
FlightCommandLink<float>& flight_command_link() { return g_command_link.get(); }
const EscStatusLink& esc_status_link() { return g_esc_link.get(); }
const VehicleLinkCounters& vehicle_link_counters() { return g_counters; }

}  // namespace fc::app
