#include "firmware/app/stm32f405/flight_loops.hpp"

#include <atomic>
#include <cstdint>

#include "firmware/app/stm32f405/arming.hpp"
#include "firmware/app/stm32f405/flight_status.hpp"
#include "firmware/app/stm32f405/static_object.hpp"
#include "firmware/app/stm32f405/triple_buffer.hpp"
#include "firmware/app/stm32f405/vehicle_link.hpp"
#include "firmware/guidance/helix_trajectory.hpp"
#include "firmware/math/scalar_math.hpp"
#include "hal/interfaces/tick_source.hpp"
#include "hal/stm32f405/tick_timer.hpp"
#include "hal/stm32f405/watchdog.hpp"

namespace fc::app {
namespace {

namespace hal = fc::hal::stm32f405;

struct StateSnapshot {
  std::uint64_t flight_tick = 0;
  VehicleState<float> state{};
};

__attribute__((section(".ccm_bss"))) StaticObject<FlightController<float>> g_controller;
__attribute__((section(".ccm_bss"))) StaticObject<FlightControllerConfig<float>> g_config;
// Not in .ccm_bss: its constant initialiser (slot indices 0, 1, 2) must be loaded.
TripleBuffer<StateSnapshot> g_snapshot;
constexpr HelixTrajectory<float> kHelix{};
constexpr RotorCommand<float> kStopCommand{};  // 0 rad/s on every rotor

bool g_configured = false;  // written before the tick starts
ArmingStateMachine g_arming;
bool g_flying = false;  // a flight has started since the last arming
std::uint64_t g_flight_start_tick = 0;
std::uint64_t g_position_divider = 5;
float g_period_s = 0.001F;
/// Flight tick (low 32 bits) of the last completed position run: the position
/// interrupt's only output besides the controller's own hand-off.
std::atomic<std::uint32_t> g_position_done_tick{0};

bool all_finite(const VehicleState<float>& s) {
  for (std::size_t i = 0; i < 3; ++i) {
    if (!math::is_finite(s.position_m[i]) || !math::is_finite(s.velocity_m_s[i]) || !math::is_finite(s.euler_rad[i]) ||
        !math::is_finite(s.body_rate_rad_s[i])) {
      return false;
    }
  }
  return true;
}

float flight_time_s(std::uint64_t flight_tick) { return static_cast<float>(flight_tick) * g_period_s; }

/// Armed: run this tick of the flight (starting it if needed). Returns the command.
RotorCommand<float> fly(std::uint64_t tick_index, const VehicleState<float>& state, AttitudeLoopStatus& st) {
  auto& timer = hal::tick_timer();
  if (!g_flying) {
    if (timer.deferred_busy()) {  // the last flight's position run: let it finish first
      ++st.flight_start_deferrals;
      return kStopCommand;
    }
    g_controller.get().reset();
    g_flight_start_tick = tick_index;
    g_position_done_tick.store(0, std::memory_order_relaxed);
    g_flying = true;
    ++st.flights_started;
  }
  const std::uint64_t k = tick_index - g_flight_start_tick;
  if (k % g_position_divider == 0U) {
    if (timer.deferred_busy()) ++st.position_overruns;
    g_snapshot.publish(StateSnapshot{k, state});
    timer.request_deferred();
  }
  ++st.attitude_runs;
  return g_controller.get().attitude_tick(k, state, kHelix.sample(flight_time_s(k)).yaw_rad);
}

/// The kick says "the loops are alive": this tick ran to here, and when flying the
/// position loop has completed within the last kPositionStallTicks.
bool loops_alive(std::uint64_t tick_index) {
  if (!g_flying) return true;
  const auto k = static_cast<std::uint32_t>(tick_index - g_flight_start_tick);
  return k - g_position_done_tick.load(std::memory_order_acquire) <= kPositionStallTicks;
}

}  // namespace

FlightImageStatus g_flight_status;

void apply_flight_configuration(FlightControllerConfig<float>& config) {
  config.position_law = PositionLawKind::kPpcNdicHdo;
  config.set_decay_rates(FlightControllerConfig<float>::kFeasibleDecayRates);
}

FlightController<float>::ConfigureResult prepare_flight_loops() {
  FlightController<float>& controller = g_controller.construct();
  // The configuration (several hundred bytes) is built in static storage, not on the
  // start-up stack: the static stack bound stacks every interrupt level on top of it.
  FlightControllerConfig<float>& config = g_config.construct();
  apply_flight_configuration(config);
  const auto result = controller.configure(config);
  g_position_divider = static_cast<std::uint64_t>(config.position_divider);
  g_period_s = config.attitude_period_s;
  g_configured = result == FlightController<float>::ConfigureResult::kOk;
  return result;
}

}  // namespace fc::app

void fc::hal::on_tick(std::uint64_t tick_index) {
  using namespace fc::app;
  AttitudeLoopStatus& st = g_flight_status.attitude;
  st.ticks = tick_index + 1U;

  drain_vehicle_link();
  // Now after the drain: every drained frame was stamped before it.
  const std::uint64_t now_us = fc::hal::stm32f405::tick_timer().now_us();
  VehicleState<float> state{};
  std::uint64_t received_us = 0;
  const bool has_state = g_configured && latest_vehicle_state(state, received_us) && all_finite(state);
  const ArmingState arming = g_arming.update(ArmingInput{
      now_us, has_state, received_us, ArmingStateMachine::is_level(state.euler_rad[0], state.euler_rad[1])});
  st.arming = arming;
  st.arming_counters = g_arming.counters();

  RotorCommand<float> command = kStopCommand;
  if (arming == ArmingState::kArmed) {
    command = fly(tick_index, state, st);
  } else {
    g_flying = false;
  }
  if (!g_flying) ++st.stop_commands;
  if (!send_rotor_command(command)) ++st.commands_not_sent;

  if (loops_alive(tick_index)) {
    fc::hal::stm32f405::kick_watchdog();
  } else {
    ++st.watchdog_withheld;
  }
}

void fc::hal::on_deferred_tick() {
  using namespace fc::app;
  StateSnapshot snapshot;
  if (!g_snapshot.read_fresh(snapshot)) {
    ++g_flight_status.position.empty_requests;
    return;
  }
  g_controller.get().position_tick(snapshot.flight_tick, snapshot.state, kHelix.sample(flight_time_s(snapshot.flight_tick)));
  g_position_done_tick.store(static_cast<std::uint32_t>(snapshot.flight_tick), std::memory_order_release);
  ++g_flight_status.position.position_runs;
}
