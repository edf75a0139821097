// The vehicle link of the QEMU smoke image. netduinoplus2 has no CAN, so this side plays the
// vehicle, its four ESCs and the ground station through the real protocol code, feeding their
// frames to the same input the flight image uses (vehicle_state_input.cpp):
//  - the ground station (smoke_ground_station.cpp) first, each tick: its ppcfc.FlightCommand
//    frames (encoded by the shared to_flight_command_message + encode_flight_command);
//  - the vehicle: a kinematic stand-in that follows the last closed-loop reference exactly and
//    stands on flat ground at z = 0 (no dynamics: the smoke checks the application's modes and
//    the loops on the target; the control itself is measured by the emulated helix flight).
//    Its state goes out each tick the script wants it (fc::protocol::encode_vehicle_state);
//  - the ESCs: one uavcan.equipment.esc.Status every 25 ms, round robin, so each reports at
//    10 Hz like the SIL's.
// Rotor commands, NodeStatus and ArmingStatus go through their real encoders and are decoded again, as the
// ESCs and the ground station would read them off the bus. The real bxCAN driver is still
// started (it must time out cleanly on the missing peripheral).
#include <array>

#include "firmware/app/arming_status_schedule.hpp"
#include "firmware/app/stm32f405/flight_loops.hpp"
#include "firmware/app/stm32f405/flight_status.hpp"
#include "firmware/app/stm32f405/smoke/reference_follower.hpp"
#include "firmware/app/stm32f405/smoke/smoke_vehicle.hpp"
#include "firmware/app/stm32f405/vehicle_link.hpp"
#include "firmware/app/stm32f405/vehicle_state_input.hpp"
#include "firmware/model/vehicle_model.hpp"
#include "firmware/protocol/arming_status.hpp"
#include "firmware/protocol/dronecan_id.hpp"
#include "firmware/protocol/esc_status.hpp"
#include "firmware/protocol/raw_command.hpp"
#include "firmware/protocol/transfer_id.hpp"
#include "firmware/protocol/vehicle_state_message.hpp"
#include "hal/stm32f405/tick_timer.hpp"

namespace fc::app {
namespace {

namespace hal = fc::hal::stm32f405;
namespace protocol = fc::protocol;

constexpr protocol::RawCommandScaling kScaling{fc::VehicleModel<float>::paper_nominal().rotor_speed_max_rad_s};
constexpr std::uint64_t kEscStatusEveryTicks = 25;

std::uint64_t g_drains = 0;
std::uint8_t g_state_transfer_id = 0;
std::uint8_t g_command_transfer_id = 0;
std::uint8_t g_esc_transfer_id = 0;
SmokeWorldControl g_control;
SmokeVehicleReport g_report;
std::uint8_t g_arming_status_tid = 0;  ///< its own: DroneCAN counts per data type and node
fc::VehicleState<double> g_vehicle{};  ///< at rest on the ground at the origin

void send_esc_status(std::uint64_t tick, std::uint64_t now_us) {
  if (tick % kEscStatusEveryTicks != 0U) return;
  protocol::EscStatusMessage m;
  m.esc_index = static_cast<std::uint8_t>((tick / kEscStatusEveryTicks) % protocol::kEscCount);
  m.voltage_v = 14.8F;
  m.temperature_k = 300.0F;
  protocol::EscStatusFrames frames{};
  const std::size_t n = protocol::encode_esc_status(m, g_esc_transfer_id, protocol::kPlantNodeId, frames);
  g_esc_transfer_id = protocol::next_transfer_id(g_esc_transfer_id);
  for (std::size_t i = 0; i < n; ++i) feed_vehicle_frame(frames[i], now_us);
  ++g_report.esc_status_sent;
}

}  // namespace

void drain_vehicle_link() {
  const std::uint64_t tick = g_drains++;
  const std::uint64_t now_us = hal::tick_timer().now_us();
  g_control = smoke_ground_station_tick(tick, now_us);
  follow_reference(last_mode_output(), g_vehicle);
  send_esc_status(tick, now_us);
  if (!g_control.state_on) return;
  std::array<protocol::CanFrame, protocol::kVehicleStateFrameCount> frames{};
  const std::size_t n =
      protocol::encode_vehicle_state(g_vehicle, g_state_transfer_id, protocol::kPlantNodeId, frames.data(), frames.size());
  g_state_transfer_id = protocol::next_transfer_id(g_state_transfer_id);
  for (std::size_t i = 0; i < n; ++i) feed_vehicle_frame(frames[i], now_us);
}

bool send_rotor_command(const fc::RotorCommand<float>& command) {
  protocol::RawCommandEncodeFlags flags;
  const protocol::CanFrame frame =
      protocol::encode_raw_command(command, kScaling, g_command_transfer_id, protocol::kFlightControllerNodeId, &flags);
  g_command_transfer_id = protocol::next_transfer_id(g_command_transfer_id);
  VehicleLinkCounters& counters = vehicle_link_counters_for_update();
  counters.command_values_adjusted += static_cast<std::uint32_t>(flags.nan_count) + flags.clamped_count;
  ++counters.commands_sent;
  const protocol::RawCommandDecodeResult decoded = protocol::decode_raw_command(frame, kScaling);
  g_report.last_command = command;
  g_report.last_decoded_ok = g_report.last_decoded_ok && decoded.ok();
  fc::RotorCommand<float> seen;
  for (std::size_t i = 0; i < kRotorCount; ++i) {
    const float w = command.rotor_speed_rad_s[i];
    if (!(w >= 0.0F && w <= kScaling.max_rotor_speed_rad_s)) ++g_report.commands_out_of_range;
    seen.rotor_speed_rad_s[i] = static_cast<float>(decoded.command.rotor_speed_rad_s[i]);
  }
  smoke_ground_station_on_rotors(seen, g_drains - 1U);
  return true;
}

bool send_node_status(const protocol::NodeStatusMessage& status) {
  const protocol::CanFrame frame =
      protocol::encode_node_status(status, node_status_transfer_id(), protocol::kFlightControllerNodeId);
  node_status_transfer_id() = protocol::next_transfer_id(node_status_transfer_id());
  ++vehicle_link_counters_for_update().node_status_sent;
  ++g_report.node_status_frames;
  protocol::NodeStatusMessage read;
  FlightStatusCode code;
  if (!protocol::decode_node_status(frame, protocol::kFlightControllerNodeId, read) ||
      !unpack_flight_status(read.vendor_specific_status_code, code)) {
    ++g_report.node_status_undecodable;
    return true;
  }
  smoke_ground_station_on_status(read, g_drains - 1U);
  return true;
}

bool send_arming_status(std::uint8_t status) {
  const protocol::CanFrame frame =
      protocol::encode_arming_status(status, g_arming_status_tid, protocol::kFlightControllerNodeId);
  g_arming_status_tid = protocol::next_transfer_id(g_arming_status_tid);
  ++vehicle_link_counters_for_update().arming_status_sent;
  ++g_report.arming_status_frames;
  protocol::ArmingStatusFrame read;
  if (protocol::decode_arming_status(frame, protocol::kFlightControllerNodeId, read) != protocol::ArmingStatusDecode::kOk) {
    ++g_report.arming_status_undecodable;
    return true;
  }
  if (read.status != arming_status_of(last_mode_output().mode)) ++g_report.arming_status_not_the_modes;
  if (read.status != g_report.last_arming_status) ++g_report.arming_status_changes;
  g_report.last_arming_status = read.status;
  return true;
}

BoardHealthFacts board_health_facts() {
  BoardHealthFacts f = health_facts_of(g_flight_status.boot, g_flight_status.attitude.boot_faults_acknowledged);
  // QEMU's netduinoplus2 has no RCC: the HSE never starts and the real judgement (no crystal)
  // refuses every arm, which the script shows first; then this board stands in for one whose
  // crystal started, so the rest of the flight can be flown.
  if (g_control.crystal_stand_in) f.clock_from_crystal = true;
  return f;
}

void acknowledge_boot_faults() { acknowledge_boot_faults_on_board(g_flight_status.attitude); }

void trace_modes_decided() {}

const SmokeVehicleReport& smoke_vehicle_report() { return g_report; }

}  // namespace fc::app
