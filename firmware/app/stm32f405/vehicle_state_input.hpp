// The receiving side of the vehicle link that the flight image and the QEMU smoke image
// share (vehicle_link.hpp): the one VehicleStateReceiver, the command and ESC links, their
// accounting in VehicleLinkCounters, the CAN start-up and the newest state. Each image's own link file
// only decides where frames come from (bxCAN, or the smoke image's synthetic vehicle) and
// where commands go. Same contexts as vehicle_link.hpp.
#pragma once

#include <cstdint>

#include "firmware/app/stm32f405/vehicle_link.hpp"
#include "firmware/protocol/can_frame.hpp"

namespace fc::app {

/// One received frame into its receiver (a command, an esc.Status, else the state's), counted
/// (1 kHz interrupt only). `received_us` is on tick_timer().now_us(), the tick's clock.
void feed_vehicle_frame(const fc::protocol::CanFrame& frame, std::uint64_t received_us);

/// The next NodeStatus transfer ID (advanced per transfer sent, as DroneCAN counts them per
/// data type and node).
std::uint8_t& node_status_transfer_id();

/// The counters, for the image's own link file to add its side (1 kHz interrupt only).
VehicleLinkCounters& vehicle_link_counters_for_update();

}  // namespace fc::app
