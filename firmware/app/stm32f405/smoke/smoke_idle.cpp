// The smoke image's thread mode: lets the loops run, then reports through semihosting
// and ends QEMU with the verdict. Four boots:
//   1. boots like the flight image (on QEMU: HSE times out -> HSI fallback, CAN init
//      times out) and flies the ground station's script (smoke_ground_station.cpp: refused
//      arms, commanded arms, takeoff, hover, acknowledge-faults refused in the air and
//      accepted on the ground, land, kill, a state outage, no re-arm); once it has ended (or
//      at kLastTick) checks what the ground station saw and the image's counters, then
//      faults on purpose (an undefined instruction) so the fault handler records and resets.
//   2. finds the fault record, checks it names this file's trigger and that the board's
//      health now refuses an arm (fault-record-unread), then resets by software without an
//      acknowledge.
//   3. finds the same record still pending (a reset is not an acknowledge), acknowledges it
//      as an accepted acknowledge-faults command does (acknowledge_boot_faults()), checks the
//      health no longer refuses, and resets again.
//   4. finds no record pending and the fault counter kept, exits.
// Boots 2-4 do not wait for ticks: QEMU 7.2's TIM2 raises no update interrupt after an
// emulated reset (measured), so their checks run from thread mode; on the part they run like
// the first.
// Thread mode only: the real-time path stays free of output.
#include <cstdint>

#include "firmware/app/stm32f405/flight_loops.hpp"
#include "firmware/app/stm32f405/flight_status.hpp"
#include "firmware/app/stm32f405/idle.hpp"
#include "firmware/app/stm32f405/smoke/smoke_vehicle.hpp"
#include "firmware/app/stm32f405/vehicle_link.hpp"
#include "firmware/math/scalar_math.hpp"
#include "firmware/protocol/arming_status.hpp"
#include "hal/stm32f405/reset_cause.hpp"
#include "hal/stm32f405/startup.hpp"
#include "hal/stm32f405/tick_timer.hpp"
#include "tests/target/semihosting.hpp"

namespace fc::app {
namespace {

namespace hal = fc::hal::stm32f405;
using fc::target::Line;

/// The script needs about 40 s of ticks; beyond this it has hung (a step's timeouts sum to less).
constexpr std::uint64_t kLastTick = 120'000;
constexpr std::uint32_t kCfsrUndefinedInstruction = 1U << 16;  // PM0214 4.4.10, UFSR.UNDEFINSTR

/// Which boot this is survives the reset next to the fault record.
struct SmokeBoots {
  std::uint32_t magic;
  std::uint32_t count;
};
constexpr std::uint32_t kBootsMagic = 0x53AB0075U;
__attribute__((section(".noinit"))) SmokeBoots g_boots;
bool g_boot_counted = false;

void put(const char* key, std::uint64_t value) { Line{}.text(key).text(" ").u64(value).emit(); }
void put_signed(const char* key, std::int64_t value) { Line{}.text(key).text(" ").i64(value).emit(); }

bool check(const char* what, bool ok) {
  Line{}.text("check ").text(what).text(ok ? " ok" : " FAIL").emit();
  return ok;
}

[[noreturn, gnu::noinline]] void trigger_fault() { __builtin_trap(); }  // udf: UsageFault, UNDEFINSTR

std::uint32_t count_of(const std::array<std::uint32_t, kCommandResultCount>& a, CommandResult r) {
  return a[static_cast<std::size_t>(r)];
}
std::uint32_t auto_count(const FlightModeCounters& c, AutoTransition t) { return c.auto_transitions[static_cast<std::size_t>(t)]; }
std::size_t answers_of(const SmokeGroundStationReport& g, CommandKind kind, CommandResult result) {
  std::size_t n = 0;
  for (std::size_t i = 0; i < g.answer_count; ++i) n += g.answers[i].kind == kind && g.answers[i].result == result ? 1U : 0U;
  return n;
}
bool answer_is(const SmokeGroundStationReport& g, std::size_t i, CommandKind kind, CommandResult result) {
  return i < g.answer_count && g.answers[i].kind == kind && g.answers[i].result == result;
}

/// The open-loop descent's rotor speed [rad/s] at a lift of `over_weight` times the weight (failsafe_descent.hpp).
float descent_speed_rad_s(const FlightModeConfig<float>& c, float over_weight) {
  return math::sqrt(over_weight * c.weight_N() / 4.0F / c.vehicle.lift_coeff_N_s2);
}

bool report_first_boot() {
  const FlightImageStatus& s = g_flight_status;
  const AttitudeLoopStatus& a = s.attitude;
  const VehicleLinkCounters& link = vehicle_link_counters();
  const SmokeVehicleReport& vehicle = smoke_vehicle_report();
  const SmokeGroundStationReport& g = smoke_ground_station_report();
  const FlightApplication<float>& app = flight_application();
  const FlightModeCounters& mc = app.machine().counters();
  const FlightModeConfig<float>& modes = app.machine().config();
  put("boot.clock_source", static_cast<std::uint64_t>(s.boot.clock.source));
  put("boot.clock_failure", static_cast<std::uint64_t>(s.boot.clock.failure));
  put("boot.sysclk_hz", s.boot.clock.tree.sysclk_hz);
  put("boot.hse_startup_polls", s.boot.clock.hse_startup_polls);
  put("boot.can", static_cast<std::uint64_t>(s.boot.can));
  put("boot.watchdog", static_cast<std::uint64_t>(s.boot.watchdog));
  put("ticks", a.ticks);
  put("script_step", static_cast<std::uint64_t>(g.step));
  put("script_failed_step", static_cast<std::uint64_t>(g.failed_step));
  for (std::size_t i = 0; i < g.answer_count; ++i) {
    Line{}.text("answer ").u64(i).text(" tick ").u64(g.answers[i].tick).text(" ")
        .text(command_kind_name(g.answers[i].kind).data()).text(" ")
        .text(command_result_name(g.answers[i].result).data()).text(" mode ")
        .text(flight_mode_name(g.answers[i].mode).data()).emit();
  }
  put("mode", static_cast<std::uint64_t>(a.status.mode));
  put("arms", mc.arms);
  put("kills", mc.kills);
  put("arm_refusals_state_stale", count_of(mc.arm_refusals, CommandResult::kStateStale));
  put("arm_refusals_crystal", count_of(mc.arm_refusals, CommandResult::kCrystalNotRunning));
  put("takeoffs_complete", auto_count(mc, AutoTransition::kTakeoffComplete));
  put("touchdowns", auto_count(mc, AutoTransition::kTouchdown));
  put("state_lost", auto_count(mc, AutoTransition::kStateLost));
  put("state_recovered", auto_count(mc, AutoTransition::kStateRecovered));
  put("flights_started", app.flights_started());
  put("flight_start_deferrals", a.flight_start_deferrals);
  put("attitude_runs", a.attitude_runs);
  put("position_runs", s.position.position_runs);
  put("open_loop_ticks", a.open_loop_ticks);
  put("stop_commands", a.stop_commands);
  put("position_overruns", a.position_overruns);
  put("position_empty_requests", s.position.empty_requests);
  put("watchdog_withheld", a.watchdog_withheld);
  put("kill_tick", g.kill_tick);
  put("kill_to_stop_ticks", g.kill_to_stop_ticks);
  put_signed("rotors_before_kill_mrad_s", static_cast<std::int64_t>(g.rotors_before_kill_rad_s * 1000.0F));
  put("outage_start_tick", g.outage_start_tick);
  put("descent_status_tick", g.descent_status_tick);
  put("outage_open_loop_commands", g.outage_open_loop_commands);
  put("outage_unequal_commands", g.outage_unequal_commands);
  put_signed("outage_min_mrad_s", static_cast<std::int64_t>(g.outage_min_rad_s * 1000.0F));
  put_signed("outage_max_mrad_s", static_cast<std::int64_t>(g.outage_max_rad_s * 1000.0F));
  put("node_status_frames", vehicle.node_status_frames);
  put("arming_status_frames", vehicle.arming_status_frames);
  put("arming_status_changes", vehicle.arming_status_changes);
  put("node_status_read", g.statuses);
  put("node_status_in_error", g.statuses_in_error);
  put("node_status_modes_seen", g.status_modes_seen);
  put("non_disarmed_statuses_while_quiet", g.non_disarmed_statuses_while_quiet);
  put("states_accepted", link.states_accepted);
  put("receiver_rejections", link.receiver_rejections);
  put("command_frames", link.command_frames);
  put("command_frames_accepted", flight_command_link().receiver().count(protocol::FlightCommandDecodeStatus::kOk));
  put("heartbeats", flight_command_link().heartbeats());
  put("esc_status_sent", vehicle.esc_status_sent);
  put("esc_status_accepted", esc_status_link().receiver().counters().accepted);
  put("commands_out_of_range", vehicle.commands_out_of_range);
  put("timer_spurious_interrupts", hal::tick_timer().spurious_interrupts());
  put("stack_high_water_bytes", fc::hal::stack_high_water_bytes());
  put("stack_size_bytes", fc::hal::stack_size_bytes());

  bool ok = true;
  // What QEMU's netduinoplus2 must give: no RCC (HSE never ready), no bxCAN.
  ok &= check("clock fell back to HSI on HSE timeout", s.boot.clock.source == hal::ClockSource::kHsi &&
                                                         s.boot.clock.failure == hal::ClockFailure::kHseStartup);
  ok &= check("can init timed out (no bxCAN in QEMU)", s.boot.can == hal::CanStartResult::kEnterInitTimeout);
  ok &= check("flight application configured", s.boot.application == FlightApplication<float>::ConfigureResult::kOk);
  ok &= check("tick timer started", s.boot.tick_timer == hal::TickTimerResult::kOk);
  ok &= check("ground station script ran to its end", g.step == SmokeStep::kDone && g.failed_step == SmokeStep::kDone);
  ok &= check("arm before any state: refused, state-stale", answer_is(g, 0, CommandKind::kArm, CommandResult::kStateStale));
  ok &= check("3 s of valid state without a command: still disarmed (no self-arm)",
              answer_is(g, 1, CommandKind::kArm, CommandResult::kCrystalNotRunning) && g.answers[1].mode == FlightMode::kDisarmed &&
                  g.answers[1].tick >= 3000 && g.non_disarmed_statuses_while_quiet == 0);
  ok &= check("arm on the HSI fallback: refused, crystal-not-running (the board's health)",
              count_of(mc.arm_refusals, CommandResult::kCrystalNotRunning) == 1 &&
                  count_of(mc.arm_refusals, CommandResult::kStateStale) == 1);
  ok &= check("three arms, each on an arm command", mc.arms == 3 && count_of(mc.command_results, CommandResult::kAccepted) >= 3 &&
                                                      answer_is(g, 2, CommandKind::kArm, CommandResult::kAccepted));
  ok &= check("takeoff -> hover three times, land -> touchdown -> disarmed twice",
              auto_count(mc, AutoTransition::kTakeoffComplete) == 3 && auto_count(mc, AutoTransition::kTouchdown) == 2);
  ok &= check("kill in hover: rotors at 0 on the kill's own tick, from flying speed",
              mc.kills == 1 && g.kill_to_stop_ticks <= 1 && g.rotors_before_kill_rad_s > 200.0F);
  ok &= check("state outage in hover: failsafe descent (NodeStatus ERROR), then land on the state's return",
              auto_count(mc, AutoTransition::kStateLost) == 1 && auto_count(mc, AutoTransition::kStateRecovered) == 1 &&
                  g.statuses_in_error > 0 && g.descent_status_tick > g.outage_start_tick);
  ok &= check("descent: all four rotors equal, within the documented open-loop speeds",
              g.outage_unequal_commands == 0 && g.outage_open_loop_commands > 1000 &&
                  g.outage_min_rad_s >= descent_speed_rad_s(modes, modes.descent_lift_end_over_weight) - 1.0F &&
                  g.outage_max_rad_s <= descent_speed_rad_s(modes, modes.descent_lift_start_over_weight) + 1.0F);
  ok &= check("no re-arm without a command (quiet periods disarmed, disarmed at the end)",
              g.non_disarmed_statuses_while_quiet == 0 && a.status.mode == FlightMode::kDisarmed && mc.arms == 3);
  ok &= check("NodeStatus at 1 Hz and with each answer, every one decodable",
              vehicle.node_status_undecodable == 0 && g.statuses >= a.ticks / 1000U &&
                  g.statuses <= a.ticks / 1000U + 1U + g.answer_count);
  // Three arms, each back to disarmed (two touchdowns, the kill): six changes of the armed state.
  ok &= check("ArmingStatus at 2 Hz and at once on each of the 6 armed-state changes, each the tick's mode's",
              vehicle.arming_status_undecodable == 0 && vehicle.arming_status_not_the_modes == 0 &&
                  vehicle.arming_status_changes == 2U * mc.arms && vehicle.arming_status_frames >= a.ticks / 500U &&
                  vehicle.arming_status_frames <= a.ticks / 500U + 1U + vehicle.arming_status_changes &&
                  vehicle.last_arming_status == protocol::kArmingStatusDisarmed);
  ok &= check("four flights started (three takeoffs, the recovered land)", app.flights_started() == 4);
  ok &= check("position runs = closed-loop attitude runs / 5",
              s.position.position_runs + 8 >= a.attitude_runs / 5 && s.position.position_runs <= a.attitude_runs / 5 + 8);
  ok &= check("no position overrun or stall", a.position_overruns == 0 && a.watchdog_withheld == 0 &&
                                                  s.position.empty_requests == 0);
  ok &= check("receivers rejected nothing (state, commands, esc.Status)",
              link.receiver_rejections == 0 &&
                  flight_command_link().receiver().count(protocol::FlightCommandDecodeStatus::kOk) == link.command_frames &&
                  esc_status_link().receiver().counters().accepted == vehicle.esc_status_sent);
  ok &= check("commands within [0, max] and decodable", vehicle.commands_out_of_range == 0 && vehicle.last_decoded_ok);
  ok &= check("no spurious timer interrupt", hal::tick_timer().spurious_interrupts() == 0);
  ok &= check("stack within its region", fc::hal::stack_high_water_bytes() < fc::hal::stack_size_bytes());
  ok &= check("no fault record on the first boot", !s.boot.fault_record_pending);
  ok &= check("acknowledge-faults: refused in hover (wrong-mode), accepted disarmed, the board acknowledged",
              answers_of(g, CommandKind::kAcknowledgeBootFaults, CommandResult::kWrongMode) == 1 &&
                  answers_of(g, CommandKind::kAcknowledgeBootFaults, CommandResult::kAccepted) == 1 &&
                  mc.boot_fault_acknowledges == 1 && a.boot_faults_acknowledged);
  return ok;
}

/// The fault record boot 1's trigger left: what boots 2 and 3 must both read.
bool record_names_the_trigger(const BootStatus& boot) {
  const hal::FaultRecord& r = boot.fault_record;
  const auto trigger = reinterpret_cast<std::uintptr_t>(&trigger_fault) & ~std::uintptr_t{1};
  put("fault.kind", static_cast<std::uint64_t>(r.kind));
  put("fault.frame_valid", r.frame_valid);
  put("fault.pc", r.pc);
  put("fault.lr", r.lr);
  put("fault.xpsr", r.xpsr);
  put("fault.cfsr", r.cfsr);
  put("fault.hfsr", r.hfsr);
  put("fault.resets", boot.fault_resets);
  put("trigger_fault_address", trigger);
  bool ok = true;
  ok &= check("fault record pending", boot.fault_record_pending);
  ok &= check("usage fault, undefined instruction",
              r.kind == hal::FaultKind::kUsageFault && (r.cfsr & kCfsrUndefinedInstruction) != 0U);
  ok &= check("stacked pc is the trigger", r.frame_valid == 1U && r.pc >= trigger && r.pc < trigger + 8U);
  ok &= check("one fault reset counted", boot.fault_resets == 1);
  return ok;
}

bool fault_record_refuses_arm() {
  return board_health(board_health_facts(), EscHealth{true, true, 0, 0}).fault_record_unread;
}

bool report_second_boot() {
  const FlightImageStatus& s = g_flight_status;
  bool ok = record_names_the_trigger(s.boot);
  ok &= check("boot application, timer and watchdog set up again",
              s.boot.application == FlightApplication<float>::ConfigureResult::kOk && s.boot.tick_timer == hal::TickTimerResult::kOk);
  ok &= check("the board's health after the fault: fault record unread (an arm is refused)", fault_record_refuses_arm());
  return ok;
}

bool report_third_boot() {
  bool ok = record_names_the_trigger(g_flight_status.boot);
  ok &= check("after a reset without an acknowledge: the record still refuses an arm", fault_record_refuses_arm());
  // No ticks run in this boot on QEMU (above): thread mode is the only writer here.
  acknowledge_boot_faults();
  ok &= check("acknowledged: the fault record no longer refuses an arm", !fault_record_refuses_arm());
  return ok;
}

bool report_fourth_boot() {
  const BootStatus& boot = g_flight_status.boot;
  put("fault.resets", boot.fault_resets);
  bool ok = true;
  ok &= check("after the acknowledge and a reset: no fault record pending", !boot.fault_record_pending);
  ok &= check("the fault counter kept (1) through the acknowledge and two software resets", boot.fault_resets == 1);
  ok &= check("the board's health does not refuse on the fault record", !fault_record_refuses_arm());
  return ok;
}

}  // namespace

void idle() {
  if (!g_boot_counted) {
    g_boot_counted = true;
    if (g_boots.magic != kBootsMagic) g_boots = SmokeBoots{kBootsMagic, 0};
    ++g_boots.count;
    Line{}.text("boot ").u64(g_boots.count).text(" reached idle at tick ").u64(hal::tick_timer().tick_count()).emit();
  }
  const std::uint32_t boot = g_boots.count;
  if (boot == 1U && smoke_ground_station_report().step != SmokeStep::kDone && hal::tick_timer().tick_count() < kLastTick) {
    asm volatile("wfi" ::: "memory");
    return;
  }
  put("boot", boot);
  switch (boot) {
    case 1U:
      if (!report_first_boot()) fc::target::semihosting_exit(false);
      Line{}.text("first boot passed; faulting on purpose").emit();
      trigger_fault();
    case 2U:
      if (!report_second_boot()) fc::target::semihosting_exit(false);
      Line{}.text("second boot passed; resetting without an acknowledge").emit();
      hal::system_reset();
    case 3U:
      if (!report_third_boot()) fc::target::semihosting_exit(false);
      Line{}.text("third boot passed; resetting after the acknowledge").emit();
      hal::system_reset();
    default:
      fc::target::semihosting_exit(boot == 4U && report_fourth_boot());
  }
}

}  // namespace fc::app
