// The smoke image's ground station: a script of ppcfc.FlightCommand frames, each step waiting
// for what a ground tool would see of the flight controller (its NodeStatus: the mode and the
// answer to the last command, flight_status_code.hpp; and the rotor commands on the bus), with
// a timeout after which the step counts as failed. Heartbeats (kind none) every 100 ms keep
// the link alive. The steps (SmokeStep):
//   arm before any state (refused: state-stale); 3 s of valid state without a command (stays
//   disarmed); arm on QEMU's HSI fallback (refused: crystal-not-running); then, with the
//   crystal stood in for: arm, takeoff 1 m, hover, acknowledge-faults (refused in the air:
//   wrong-mode), land, touchdown (disarmed); 1.5 s quiet (no re-arm); acknowledge-faults
//   (accepted on the ground); arm, takeoff, hover, kill (rotors 0 on the kill's tick); arm, takeoff, hover,
//   a 1.2 s state outage (the failsafe descent: open loop, all four rotors at the documented
//   descent speed), the state back (land after state_recovery_s), touchdown; 1.5 s quiet.
#include "firmware/app/flight_command_from_bus.hpp"
#include "firmware/app/stm32f405/smoke/smoke_vehicle.hpp"
#include "firmware/app/stm32f405/vehicle_state_input.hpp"
#include "firmware/protocol/flight_command.hpp"
#include "firmware/protocol/transfer_id.hpp"

namespace fc::app {
namespace {

namespace protocol = fc::protocol;
using S = SmokeStep;

constexpr std::uint64_t kHeartbeatEveryTicks = 100;
constexpr std::uint64_t kFirstArmAtTick = 100;
constexpr std::uint64_t kStateNoCommandTicks = 3000;
constexpr std::uint64_t kQuietTicks = 1500;
constexpr std::uint64_t kOutageTicks = 1200;
constexpr std::uint64_t kAnswerTimeoutTicks = 2000;
constexpr std::uint64_t kModeTimeoutTicks = 15000;
constexpr float kTakeoffHeightM = 1.0F;

SmokeGroundStationReport g_r;
std::uint8_t g_transfer_id = 0;
std::uint64_t g_tick = 0, g_now_us = 0;
std::uint64_t g_step_since = 0;
bool g_sent = false;
bool g_has_status = false;
FlightStatusCode g_seen{};
bool g_new_answer = false;
SmokeAnswer g_answer{};
bool g_crystal_stand_in = false;
fc::RotorCommand<float> g_last_rotors{};

void send(CommandKind kind, float height_m = 0.0F) {
  FlightCommand<float> c;
  c.kind = kind;
  c.height_m = height_m;
  const protocol::CanFrame f = protocol::encode_flight_command(
      to_flight_command_message(c, protocol::kFlightControllerNodeId), g_transfer_id, protocol::kGroundStationNodeId);
  g_transfer_id = protocol::next_transfer_id(g_transfer_id);
  feed_vehicle_frame(f, g_now_us);
}

void advance(S next) {
  g_r.step = next;
  g_step_since = g_tick;
  g_sent = false;
  g_new_answer = false;
}
void fail() {
  g_r.failed_step = g_r.step;
  g_r.step = S::kDone;
}
std::uint64_t in_step() { return g_tick - g_step_since; }

/// Sends `kind` once, then waits for its answer: `expected` -> next; another answer or none in
/// time: the step fails.
void command_step(CommandKind kind, CommandResult expected, S next, float height_m = 0.0F) {
  if (!g_sent) {
    if (kind == CommandKind::kKill) {
      g_r.kill_tick = g_tick;
      float sum = 0.0F;
      for (float w : g_last_rotors.rotor_speed_rad_s) sum += w;
      g_r.rotors_before_kill_rad_s = sum / 4.0F;
    }
    send(kind, height_m);
    g_sent = true;
    return;
  }
  if (g_new_answer) {
    g_new_answer = false;
    if (g_answer.kind == kind && g_answer.result == expected) return advance(next);
    return fail();
  }
  if (in_step() > kAnswerTimeoutTicks) fail();
}

void wait_mode(FlightMode mode, S next) {
  if (g_has_status && g_seen.mode == mode) return advance(next);
  if (in_step() > kModeTimeoutTicks) fail();
}

void quiet(S next) {
  if (in_step() >= kQuietTicks) advance(next);
}

bool state_on() {
  switch (g_r.step) {
    case S::kArmBeforeState: return false;
    case S::kOutage: return in_step() >= kOutageTicks;  // the tick it returns, the step ends
    default: return true;
  }
}

}  // namespace

SmokeWorldControl smoke_ground_station_tick(std::uint64_t tick, std::uint64_t now_us) {
  g_tick = tick;
  g_now_us = now_us;
  g_r.ticks = static_cast<std::uint32_t>(tick);
  if (g_r.step != S::kDone && tick % kHeartbeatEveryTicks == 0U) send(CommandKind::kNone);
  switch (g_r.step) {
    case S::kArmBeforeState:
      if (tick >= kFirstArmAtTick) command_step(CommandKind::kArm, CommandResult::kStateStale, S::kStateNoCommand);
      break;
    case S::kStateNoCommand:
      if (in_step() >= kStateNoCommandTicks) advance(S::kArmOnHsi);
      break;
    case S::kArmOnHsi:
      command_step(CommandKind::kArm, CommandResult::kCrystalNotRunning, S::kArm1);
      if (g_r.step == S::kArm1) g_crystal_stand_in = true;
      break;
    case S::kArm1: command_step(CommandKind::kArm, CommandResult::kAccepted, S::kTakeoff1); break;
    case S::kTakeoff1: command_step(CommandKind::kTakeoff, CommandResult::kAccepted, S::kHover1, kTakeoffHeightM); break;
    case S::kHover1: wait_mode(FlightMode::kHover, S::kAcknowledgeInAir); break;
    case S::kAcknowledgeInAir:
      command_step(CommandKind::kAcknowledgeBootFaults, CommandResult::kWrongMode, S::kLand1);
      break;
    case S::kLand1: command_step(CommandKind::kLand, CommandResult::kAccepted, S::kTouchdown1); break;
    case S::kTouchdown1: wait_mode(FlightMode::kDisarmed, S::kQuietAfterLanding); break;
    case S::kQuietAfterLanding: quiet(S::kAcknowledgeOnGround); break;
    case S::kAcknowledgeOnGround:
      command_step(CommandKind::kAcknowledgeBootFaults, CommandResult::kAccepted, S::kArm2);
      break;
    case S::kArm2: command_step(CommandKind::kArm, CommandResult::kAccepted, S::kTakeoff2); break;
    case S::kTakeoff2: command_step(CommandKind::kTakeoff, CommandResult::kAccepted, S::kHover2, kTakeoffHeightM); break;
    case S::kHover2: wait_mode(FlightMode::kHover, S::kKilled); break;
    case S::kKilled: command_step(CommandKind::kKill, CommandResult::kAccepted, S::kArm3); break;
    case S::kArm3: command_step(CommandKind::kArm, CommandResult::kAccepted, S::kTakeoff3); break;
    case S::kTakeoff3: command_step(CommandKind::kTakeoff, CommandResult::kAccepted, S::kHover3, kTakeoffHeightM); break;
    case S::kHover3:
      wait_mode(FlightMode::kHover, S::kOutage);
      if (g_r.step == S::kOutage) g_r.outage_start_tick = tick;
      break;
    case S::kOutage:
      if (in_step() >= kOutageTicks) advance(S::kRecoveredLand);
      break;
    case S::kRecoveredLand: wait_mode(FlightMode::kLand, S::kTouchdown3); break;
    case S::kTouchdown3: wait_mode(FlightMode::kDisarmed, S::kQuietAtEnd); break;
    case S::kQuietAtEnd: quiet(S::kDone); break;
    case S::kDone: break;
  }
  return SmokeWorldControl{state_on(), g_crystal_stand_in};
}

void smoke_ground_station_on_status(const protocol::NodeStatusMessage& status, std::uint64_t tick) {
  FlightStatusCode code;
  if (!unpack_flight_status(status.vendor_specific_status_code, code)) return;
  ++g_r.statuses;
  if (status.health == protocol::NodeHealth::kError) ++g_r.statuses_in_error;
  g_r.status_modes_seen |= 1U << static_cast<unsigned>(code.mode);
  if (code.mode == FlightMode::kFailsafeDescent && g_r.descent_status_tick == 0) g_r.descent_status_tick = tick;
  const bool quiet_step = g_r.step == S::kStateNoCommand || g_r.step == S::kQuietAfterLanding || g_r.step == S::kQuietAtEnd;
  if (quiet_step && code.mode != FlightMode::kDisarmed) ++g_r.non_disarmed_statuses_while_quiet;
  if (g_has_status && code.answer_count != g_seen.answer_count) {
    g_new_answer = true;
    g_answer = SmokeAnswer{code.last_command, code.last_result, code.mode, tick};
    if (g_r.answer_count < g_r.answers.size()) g_r.answers[g_r.answer_count++] = g_answer;
  }
  g_seen = code;
  g_has_status = true;
}

void smoke_ground_station_on_rotors(const fc::RotorCommand<float>& command, std::uint64_t tick) {
  g_last_rotors = command;
  bool all_zero = true;
  for (float w : command.rotor_speed_rad_s) all_zero = all_zero && w == 0.0F;
  if (g_r.kill_tick != 0 && g_r.first_stop_after_kill_tick == 0 && tick >= g_r.kill_tick && all_zero) {
    g_r.first_stop_after_kill_tick = tick;
    g_r.kill_to_stop_ticks = tick - g_r.kill_tick;
  }
  // The outage's descent: from one state timeout (plus a tick) after the last sample to its end.
  if (g_r.step == S::kOutage && tick > g_r.outage_start_tick + 51U && tick < g_r.outage_start_tick + kOutageTicks) {
    const float w0 = command.rotor_speed_rad_s[0];
    bool equal = true;
    for (float w : command.rotor_speed_rad_s) equal = equal && w == w0;
    if (!equal) ++g_r.outage_unequal_commands;
    if (equal && w0 > 0.0F) ++g_r.outage_open_loop_commands;
    g_r.outage_min_rad_s = w0 < g_r.outage_min_rad_s ? w0 : g_r.outage_min_rad_s;
    g_r.outage_max_rad_s = w0 > g_r.outage_max_rad_s ? w0 : g_r.outage_max_rad_s;
  }
}

const SmokeGroundStationReport& smoke_ground_station_report() { return g_r; }

}  // namespace fc::app
