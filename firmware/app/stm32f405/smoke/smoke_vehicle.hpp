// The smoke image's synthetic world (smoke_vehicle_link.cpp: the vehicle and its ESCs;
// smoke_ground_station.cpp: the ground station's script), seen by smoke_idle.cpp's checks.
// Everything here runs in the 1 kHz interrupt (from the drain and the send calls), except the
// reports, which thread mode reads after the script has ended.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "firmware/app/flight_mode.hpp"
#include "firmware/app/flight_status_code.hpp"
#include "firmware/interfaces/vehicle_io.hpp"
#include "firmware/protocol/node_status.hpp"

namespace fc::app {

struct SmokeVehicleReport {
  fc::RotorCommand<float> last_command{};
  bool last_decoded_ok = true;  ///< every RawCommand frame decoded again
  std::uint32_t commands_out_of_range = 0;  ///< rotor speeds outside [0, max] (or NaN)
  std::uint32_t node_status_frames = 0;
  std::uint32_t node_status_undecodable = 0;  ///< not a NodeStatus of this node, or a status code outside its enums
  std::uint32_t esc_status_sent = 0;
  std::uint32_t arming_status_frames = 0;
  std::uint32_t arming_status_undecodable = 0;  ///< refused by decode_arming_status
  std::uint32_t arming_status_not_the_modes = 0;  ///< a value other than arming_status_of(the tick's mode)
  std::uint32_t arming_status_changes = 0;      ///< frames whose value differs from the previous one's
  std::uint8_t last_arming_status = 0;          ///< DISARMED before the first
};

/// What the ground station's script asks of the synthetic world this tick.
struct SmokeWorldControl {
  bool state_on = false;        ///< the vehicle sends its state
  bool crystal_stand_in = false;  ///< the smoke board reports the crystal running (QEMU has no RCC)
};

/// One answer the ground station read from NodeStatus (a new answer count).
struct SmokeAnswer {
  CommandKind kind = CommandKind::kNone;
  CommandResult result = CommandResult::kNoCommand;
  FlightMode mode = FlightMode::kDisarmed;  ///< the mode in the same status
  std::uint64_t tick = 0;
};

enum class SmokeStep : std::uint8_t {
  kArmBeforeState,  ///< arm before any state: refused, state-stale
  kStateNoCommand,  ///< seconds of valid state, no command: still disarmed
  kArmOnHsi,        ///< arm on QEMU's HSI fallback: refused, crystal-not-running
  kArm1, kTakeoff1, kHover1,
  kAcknowledgeInAir,  ///< acknowledge-faults in hover: refused, wrong-mode
  kLand1, kTouchdown1,
  kQuietAfterLanding,  ///< disarmed, valid state, no command: stays disarmed
  kAcknowledgeOnGround,  ///< acknowledge-faults disarmed: accepted (the board acknowledges)
  kArm2, kTakeoff2, kHover2, kKilled,
  kArm3, kTakeoff3, kHover3, kOutage, kRecoveredLand, kTouchdown3,
  kQuietAtEnd,
  kDone,
};
inline constexpr std::size_t kSmokeStepCount = static_cast<std::size_t>(SmokeStep::kDone) + 1;

struct SmokeGroundStationReport {
  SmokeStep step = SmokeStep::kArmBeforeState;  ///< where the script is (kDone: it ended)
  SmokeStep failed_step = SmokeStep::kDone;     ///< the step that timed out or saw the wrong thing (kDone: none)
  std::array<SmokeAnswer, 24> answers{};
  std::size_t answer_count = 0;
  std::uint32_t statuses = 0;          ///< NodeStatus transfers read
  std::uint32_t statuses_in_error = 0;  ///< with health ERROR (failsafe-descent)
  std::uint32_t status_modes_seen = 0;  ///< bit per FlightMode seen in a NodeStatus
  std::uint32_t non_disarmed_statuses_while_quiet = 0;  ///< in the quiet steps: must stay 0
  std::uint64_t kill_tick = 0;           ///< the tick whose drain carried the kill
  std::uint64_t first_stop_after_kill_tick = 0;  ///< the first tick after it with every rotor at 0
  std::uint64_t kill_to_stop_ticks = ~std::uint64_t{0};
  float rotors_before_kill_rad_s = 0.0F;  ///< mean rotor speed on the tick before the kill
  std::uint32_t outage_open_loop_commands = 0;  ///< RawCommands of the open-loop descent seen (all 4 equal, > 0)
  std::uint32_t outage_unequal_commands = 0;     ///< descent-mode commands whose four speeds differ
  float outage_min_rad_s = 1e9F, outage_max_rad_s = 0.0F;
  std::uint64_t outage_start_tick = 0, descent_status_tick = 0;
  std::uint32_t ticks = 0;
};

/// The ground station, per tick (from the smoke drain, before the vehicle's frames): its
/// commands go in through feed_vehicle_frame(), as off the bus.
SmokeWorldControl smoke_ground_station_tick(std::uint64_t tick, std::uint64_t now_us);
/// A NodeStatus of the flight controller, as read off the bus.
void smoke_ground_station_on_status(const protocol::NodeStatusMessage& status, std::uint64_t tick);
/// A rotor command as the ESCs decoded it.
void smoke_ground_station_on_rotors(const fc::RotorCommand<float>& command, std::uint64_t tick);
const SmokeGroundStationReport& smoke_ground_station_report();

const SmokeVehicleReport& smoke_vehicle_report();

}  // namespace fc::app
