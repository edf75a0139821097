#include "firmware/app/stm32f405/flight_loops.hpp"

#include <atomic>
#include <cstdint>

#include "firmware/app/arming_status_schedule.hpp"
#include "firmware/app/stm32f405/flight_status.hpp"
#include "firmware/app/stm32f405/flight_loops_shared.hpp"
#include "firmware/app/stm32f405/triple_buffer.hpp"
#include "firmware/app/stm32f405/vehicle_link.hpp"
#include "hal/interfaces/tick_source.hpp"
#include "hal/stm32f405/tick_timer.hpp"
#include "hal/stm32f405/watchdog.hpp"

// This file is compiled for speed (-O2, CMakeLists.txt; README.md "Size"): the two interrupts'
// work, with the mode machine, the references and the controller's loops it instantiates here
// (their weak definitions are the ones the image links, before the core's -O3 copies). What
// runs once at boot (the configuration, the constructors) is flight_boot.cpp's, at -Os.

namespace fc::app {
namespace {

namespace hal = fc::hal::stm32f405;

/// What the 1 kHz side hands the position loop (FlightApplication::prepare_position_input).
using PositionRequest = PositionInput<float>;

using loops_detail::g_app;
using loops_detail::g_configured;
using loops_detail::g_position_divider;
// Not in .ccm_bss: its constant initialiser (slot indices 0, 1, 2) must be loaded.
TripleBuffer<PositionRequest> g_position_request;
// The tick's inputs and the machine's output: 1 kHz interrupt only; static, not on its stack.
FlightModeInputs<float> g_inputs;
FlightModeOutput<float> g_mode;

bool g_flying = false;          ///< a closed-loop flight has started and the controller flies it
bool g_start_pending = false;   ///< the machine started a flight; waiting for the position run to finish
std::uint64_t g_flight_tick = 0;  ///< ticks since the flight started (the controller's clock)
/// g_flight_tick mod g_position_divider, kept by counting: a 64-bit `%` is a call to
/// __aeabi_uldivmod on the Cortex-M4 (about 100 instructions every tick).
std::uint32_t g_position_phase = 0;
RotorCommand<float> g_last_command{};  // 0 rad/s on every rotor until the first tick
NodeStatusSchedule g_status_schedule;
ArmingStatusSchedule g_arming_schedule;
/// Flight tick (low 32 bits) of the last completed position run: the position
/// interrupt's only output besides the controller's own hand-off.
std::atomic<std::uint32_t> g_position_done_tick{0};

// The steps of a tick are kept out of line ([[gnu::noinline]]): inlined into on_tick() their
// temporaries (the machine's output, ~130 B) would sit in one frame under the attitude loop's
// and the machine's deepest calls alike; apart, each path carries only its own
// (README.md "Stack").

/// Judges this tick: the inputs, the mode machine, the answer. True when a command was judged.
[[gnu::noinline]] bool update_modes(std::uint64_t now_us, AttitudeLoopStatus& st) {
  FlightModeInputs<float>& in = g_inputs;
  in.now_us = now_us;
  in.has_state = latest_vehicle_state(in.state, in.state_time_us);
  FlightCommandLink<float>& link = flight_command_link();
  in.command = link.take(now_us).command;
  in.has_link = link.has_link();
  in.link_time_us = link.link_time_us();
  BoardHealthFacts facts = board_health_facts();
  facts.application_configured = facts.application_configured && g_configured;
  in.health = board_health(facts, esc_status_link().evaluate(now_us));
  in.position_dead_reckoned_us = 0;  // the state over CAN is measured whole, never dead-reckoned
  FlightApplication<float>& app = g_app.get();
  const CommandResult decided = app.decide_modes(in);
  trace_modes_decided();
  g_mode = app.mode_output(in, decided);
  if (g_mode.acknowledge_boot_faults) acknowledge_boot_faults();
  const bool answered = in.command.kind != CommandKind::kNone;
  if (answered) note_answer(st.status, in.command.kind, g_mode.command_result);
  st.status.mode = g_mode.mode;
  return answered;
}

/// NodeStatus when due: at the first tick, every second, and at once with an answer.
[[gnu::noinline]] void publish_status(std::uint64_t now_us, bool answered, AttitudeLoopStatus& st) {
  if (!g_status_schedule.send_now(now_us, answered)) return;
  ++st.node_status_due;
  (void)send_node_status(flight_node_status(st.status, now_us));  // uptime: since the tick timer started
}

/// ArmingStatus when due, after the machine judged the tick: at the first tick, at 2 Hz, and at
/// once when the armed state changed (arming_status_schedule.hpp).
void publish_arming_status(std::uint64_t now_us) {
  if (!g_arming_schedule.send_now(now_us, g_mode.mode)) return;
  (void)send_arming_status(arming_status_of(g_mode.mode));
}

/// The rotors' command for this tick from the machine's output.
[[gnu::noinline]] RotorCommand<float> run_rotors(const FlightModeOutput<float>& mode, const VehicleState<float>& state,
                               AttitudeLoopStatus& st) {
  auto& timer = hal::tick_timer();
  const bool controller_drives = mode.drive == RotorDrive::kClosedLoop || mode.drive == RotorDrive::kAttitudeHeld;
  if (!controller_drives) {
    g_flying = false;
    g_start_pending = false;
    if (mode.drive == RotorDrive::kOpenLoop) ++st.open_loop_ticks;
    return mode.rotor_command;
  }
  if (mode.start_flight || !g_flying) g_start_pending = true;
  if (g_start_pending) {
    if (timer.deferred_busy()) {  // the last flight's position run: let it finish first
      ++st.flight_start_deferrals;
      return g_last_command;
    }
    g_app.get().start_flight();
    g_flight_tick = 0;
    g_position_phase = 0;
    g_position_done_tick.store(0, std::memory_order_relaxed);
    g_flying = true;
    g_start_pending = false;
  }
  const std::uint64_t k = g_flight_tick;
  if (mode.drive == RotorDrive::kAttitudeHeld && timer.deferred_busy()) {
    // The held setpoint and the position loop's share one single-writer hand-off.
    ++st.attitude_hold_deferrals;
    return g_last_command;
  }
  ++g_flight_tick;
  const bool position_due = g_position_phase == 0U;
  g_position_phase = g_position_phase + 1U == g_position_divider ? 0U : g_position_phase + 1U;
  if (mode.drive == RotorDrive::kClosedLoop) {
    PositionRequest* request = nullptr;
    if (position_due) {
      if (timer.deferred_busy()) ++st.position_overruns;
      request = &g_position_request.back();
    }
    g_app.get().prepare_position_input(k, state, mode, request);  // the velocity mean, and the input when due
    if (request != nullptr) {
      g_position_request.publish_back();
      timer.request_deferred();
    }
  }
  ++st.attitude_runs;
  return g_app.get().attitude_tick(k, state, mode);
}

/// The kick says "the loops are alive": this tick ran to here, and when the closed loop flies
/// the position loop has completed within the last kPositionStallTicks.
bool loops_alive(const FlightModeOutput<float>& mode) {
  if (!g_flying || mode.drive != RotorDrive::kClosedLoop) return true;
  const auto k = static_cast<std::uint32_t>(g_flight_tick);
  return k - g_position_done_tick.load(std::memory_order_acquire) <= kPositionStallTicks;
}

}  // namespace

FlightImageStatus g_flight_status;

const FlightApplication<float>& flight_application() { return g_app.get(); }
const FlightModeOutput<float>& last_mode_output() { return g_mode; }

}  // namespace fc::app

void fc::hal::on_tick(std::uint64_t tick_index) {
  using namespace fc::app;
  AttitudeLoopStatus& st = g_flight_status.attitude;
  st.ticks = tick_index + 1U;

  drain_vehicle_link();
  // Now after the drain: every drained frame was stamped before it.
  const std::uint64_t now_us = fc::hal::stm32f405::tick_timer().now_us();
  const bool answered = update_modes(now_us, st);
  const RotorCommand<float> command = run_rotors(g_mode, g_inputs.state, st);
  g_last_command = command;
  if (g_mode.drive == RotorDrive::kStopped) ++st.stop_commands;
  if (!send_rotor_command(command)) ++st.commands_not_sent;
  publish_status(now_us, answered, st);
  publish_arming_status(now_us);

  if (loops_alive(g_mode)) {
    fc::hal::stm32f405::kick_watchdog();
  } else {
    ++st.watchdog_withheld;
  }
}

void fc::hal::on_deferred_tick() {
  using namespace fc::app;
  const PositionRequest* request = g_position_request.read_fresh();
  if (request == nullptr) {
    ++g_flight_status.position.empty_requests;
    return;
  }
  g_app.get().position_tick(request->flight_tick, request->state, request->reference);
  g_position_done_tick.store(static_cast<std::uint32_t>(request->flight_tick), std::memory_order_release);
  ++g_flight_status.position.position_runs;
}
