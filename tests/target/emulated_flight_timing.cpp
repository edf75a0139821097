// The flight image's per-tick work on the emulated Cortex-M4F (qemu-system-arm -M netduinoplus2
// -icount shift=0), counted per part in instructions (instruction_counter.hpp), over a scripted
// mission through the mode machine. The flight application is not rebuilt here: the image links
// the flight image's own object flight_loops_stm32f405 (flight_loops.cpp at -Os, with the mode
// machine, the references and the controller's loops it instantiates) and vehicle_state_input.cpp
// compiled with the flight image's flags (vehicle_state_input_stm32f405), and calls their
// on_tick() / on_deferred_tick() from thread mode as TIM2 and EXTI0 would, one after the other
// within each 1 ms (tools/target_report.py checks the functions it shares with the flight image
// have the same sizes there). What this file supplies instead
// of the HAL and vehicle_link.cpp (netduinoplus2 has no CAN, and TIM2 is the counter here):
//  - the tick timer's time, its deferred request and busy flag (TickTimer's members), the
//    watchdog kick;
//  - the CAN receive interrupt: each frame pushed into a 16-deep SpscRing (the bxCAN driver's
//    ring type and depth) with its tick stamp, counted as `can_rx_isr` (the FIFO register
//    reads are not emulated: tools/target_report.py counts the driver's handler in the flight
//    image's disassembly instead, `can_rx_isr_static`);
//  - the drain: vehicle_link.cpp's loop (one ArrivalClock, then pop, the stamp's time,
//    feed_vehicle_frame()) over that ring, at its
//    maximum of kMaxFramesDrainedPerTick = 8 frames every tick (vehicle_link.hpp: the 1 Mbit/s
//    bus ends at most 8 full frames in 1 ms): one FlightCommand frame (a heartbeat, or the
//    script's command), one state transfer (3 frames) and the next 4 frames of the four ESCs'
//    esc.Status transfers, one ESC after the other (each ESC at 333 Hz, 33 times its rate);
//  - the rotor command, NodeStatus and ArmingStatus encode with their transfer IDs
//    (vehicle_link.cpp's code without the mailbox write);
//  - the world: a kinematic vehicle that follows the last closed-loop reference exactly
//    (the smoke image's stand-in; the control laws' limits are driven by the randomised sweep
//    of emulated_helix_flight.cpp), four healthy ESCs and a healthy board.
// The hooks stamp the counter where the tick passes through them; on every position tick (and
// every tick that starts a flight) run_rotors() asks deferred_busy() between the mode machine
// and the attitude loop, which splits the tick into: drain | inputs (state, command link) |
// modes (ESC health, the mode machine with its reference sample and any admission) |
// attitude (the attitude loop, the position hand-over) | RawCommand encode | NodeStatus |
// rest (ArmingStatus's schedule and, when due, its encode; watchdog kick, bookkeeping). On
// every tick the trace point trace_modes_decided() splits modes further into the decision
// (ESC and board health, the machine's transitions, any admission) and the output (the
// reference's sample, the answer's bookkeeping, run_rotors() up to deferred_busy()), so
// "loops + reference + CAN work" is measured on every tick: the whole 1 ms less NodeStatus
// and the decision. The mission's commands are sent so that they are judged
// on position ticks, so each admission is split too. FC_TIMING_LEMNISCATE_S: how long the
// lemniscate is flown (the long run: one hour; a periodic reference whose phase grows for the
// whole hour, in a bounded space); FC_TIMING_HELIX_S: the helix (it climbs 0.1 m/s, and the
// classic state message carries positions within +-16 m, so it cannot fly an hour).
#include <cstdint>

#include "firmware/app/flight_command_from_bus.hpp"
#include "firmware/app/spsc_ring.hpp"
#include "firmware/app/stm32f405/flight_loops.hpp"
#include "firmware/app/stm32f405/flight_status.hpp"
#include "firmware/app/stm32f405/smoke/reference_follower.hpp"
#include "firmware/app/stm32f405/vehicle_link.hpp"
#include "firmware/app/stm32f405/vehicle_state_input.hpp"
#include "firmware/model/vehicle_model.hpp"
#include "firmware/protocol/arming_status.hpp"
#include "firmware/protocol/dronecan_id.hpp"
#include "firmware/protocol/esc_status.hpp"
#include "firmware/protocol/flight_command.hpp"
#include "firmware/protocol/raw_command.hpp"
#include "firmware/protocol/transfer_id.hpp"
#include "firmware/protocol/vehicle_state_message.hpp"
#include "hal/interfaces/tick_source.hpp"
#include "hal/stm32f405/can_arrival.hpp"
#include "hal/stm32f405/startup.hpp"
#include "hal/stm32f405/tick_timer.hpp"
#include "hal/stm32f405/watchdog.hpp"
#include "tests/target/instruction_counter.hpp"
#include "tests/target/semihosting.hpp"

#ifndef FC_TIMING_HELIX_S
#define FC_TIMING_HELIX_S 30
#endif
#ifndef FC_TIMING_LEMNISCATE_S
#define FC_TIMING_LEMNISCATE_S 10
#endif

namespace {

using fc::target::InstructionCounter;
using fc::target::Line;
namespace app = fc::app;
namespace protocol = fc::protocol;

constexpr std::uint64_t kHelixTicks = static_cast<std::uint64_t>(FC_TIMING_HELIX_S) * 1000U;
constexpr std::uint64_t kLemniscateTicks = static_cast<std::uint64_t>(FC_TIMING_LEMNISCATE_S) * 1000U;
constexpr std::size_t kDrainMaxFrames = static_cast<std::size_t>(fc::app::kMaxFramesDrainedPerTick);
constexpr std::size_t kRingDepth = fc::hal::stm32f405::Bxcan1::kReceiveCapacity;
constexpr std::size_t kStateFrames = fc::protocol::kVehicleStateFrameCount;
constexpr std::size_t kEscFramesPerTick = kDrainMaxFrames - 1U - kStateFrames;
static_assert(kEscFramesPerTick == 4);
constexpr std::uint64_t kPositionDivider = 5;

struct Received {
  protocol::CanFrame frame{};
  std::uint32_t arrival_tick = 0;  ///< the bxCAN driver's stamp: the tick count's low word
};
fc::SpscRing<Received, kRingDepth> g_ring;

// The tick's clock and the deferred request (TickTimer's state in this image).
std::uint64_t g_now_us = 0;
std::uint64_t g_tick_count = 0;
bool g_deferred_requested = false;
std::uint32_t g_watchdog_kicks = 0;
std::uint32_t g_unexpected_acknowledges = 0;

/// Counter stamps of one tick, taken in the hooks.
struct Marks {
  std::uint32_t drain_in = 0, drain_out = 0, health = 0, decided = 0, busy = 0, tx_in = 0, tx_out = 0, status_out = 0;
  bool decided_seen = false, busy_seen = false, status_sent = false;
  std::uint32_t after_frame[kDrainMaxFrames] = {};
  std::size_t frames = 0;
};
Marks g_marks;

std::uint8_t g_raw_command_tid = 0;
std::uint8_t g_arming_status_tid = 0;
constexpr protocol::RawCommandScaling kScaling{fc::VehicleModel<float>::paper_nominal().rotor_speed_max_rad_s};

}  // namespace

// --- The HAL as the image's objects call it ---------------------------------------------------
namespace fc::hal::stm32f405 {
std::uint64_t TickTimer::tick_count() const { return g_tick_count; }
void TickTimer::request_deferred() { g_deferred_requested = true; }
bool TickTimer::deferred_busy() const {
  if (!g_marks.busy_seen) {
    g_marks.busy = InstructionCounter::now();
    g_marks.busy_seen = true;
  }
  return g_deferred_requested;
}
std::uint64_t TickTimer::now_us() const { return g_now_us; }
TickTimer& tick_timer() {
  static TickTimer timer;
  return timer;
}
void kick_watchdog() { ++g_watchdog_kicks; }
}  // namespace fc::hal::stm32f405

// --- vehicle_link.cpp's side -----------------------------------------------------------------
namespace fc::app {

void drain_vehicle_link() {
  g_marks.drain_in = InstructionCounter::now();
  const fc::hal::stm32f405::ArrivalClock arrivals(fc::hal::stm32f405::tick_timer().tick_count(),
                                                  fc::hal::stm32f405::TickTimer::kPeriodUs);
  Received r;
  std::size_t i = 0;
  for (; i < kDrainMaxFrames && g_ring.pop(r); ++i) {
    feed_vehicle_frame(r.frame, arrivals.period_start_us(r.arrival_tick));
    g_marks.after_frame[i] = InstructionCounter::now();  // per kind of frame: world_frames()' order
  }
  if (i == kDrainMaxFrames) ++vehicle_link_counters_for_update().drains_at_limit;
  g_marks.frames = i;
  g_marks.drain_out = InstructionCounter::now();
}

bool send_rotor_command(const fc::RotorCommand<float>& command) {
  g_marks.tx_in = InstructionCounter::now();
  VehicleLinkCounters& counters = vehicle_link_counters_for_update();
  protocol::RawCommandEncodeFlags flags;
  const protocol::CanFrame frame =
      protocol::encode_raw_command(command, kScaling, g_raw_command_tid, protocol::kFlightControllerNodeId, &flags);
  counters.command_values_adjusted += static_cast<std::uint32_t>(flags.nan_count) + flags.clamped_count;
  asm volatile("" : : "r"(&frame) : "memory");  // the frame goes to a mailbox on the board
  g_raw_command_tid = protocol::next_transfer_id(g_raw_command_tid);
  ++counters.commands_sent;
  g_marks.tx_out = InstructionCounter::now();
  return true;
}

bool send_node_status(const protocol::NodeStatusMessage& status) {
  std::uint8_t& transfer_id = node_status_transfer_id();
  const protocol::CanFrame frame = protocol::encode_node_status(status, transfer_id, protocol::kFlightControllerNodeId);
  asm volatile("" : : "r"(&frame) : "memory");
  transfer_id = protocol::next_transfer_id(transfer_id);
  ++vehicle_link_counters_for_update().node_status_sent;
  g_marks.status_out = InstructionCounter::now();
  g_marks.status_sent = true;
  return true;
}

bool send_arming_status(std::uint8_t status) {
  const protocol::CanFrame frame =
      protocol::encode_arming_status(status, g_arming_status_tid, protocol::kFlightControllerNodeId);
  asm volatile("" : : "r"(&frame) : "memory");
  g_arming_status_tid = protocol::next_transfer_id(g_arming_status_tid);
  ++vehicle_link_counters_for_update().arming_status_sent;
  return true;
}

BoardHealthFacts board_health_facts() {
  g_marks.health = InstructionCounter::now();
  BoardHealthFacts f;
  f.fault_record_pending = false;
  f.clock_from_crystal = true;
  f.watchdog_resets_unacknowledged = false;
  f.application_configured = true;
  return f;
}

// The script sends no acknowledge-faults (the board is healthy): reaching this is a failed run.
void acknowledge_boot_faults() { ++g_unexpected_acknowledges; }

void trace_modes_decided() {
  g_marks.decided = InstructionCounter::now();
  g_marks.decided_seen = true;
}

}  // namespace fc::app

namespace {

// --- The world -------------------------------------------------------------------------------
fc::VehicleState<double> g_vehicle{};  ///< at rest on the ground at the origin
std::uint8_t g_state_tid = 0, g_esc_tid = 0, g_command_tid = 0;

/// The ESCs' esc.Status frames in the order they go on the bus: ESC 0's transfer, ESC 1's, ...
struct EscFrameStream {
  protocol::EscStatusFrames frames{};
  std::size_t next = protocol::kEscStatusFrameCount;  ///< the next frame of `frames` to send
  std::uint8_t esc = 0;

  protocol::CanFrame take() {
    if (next == protocol::kEscStatusFrameCount) {
      protocol::EscStatusMessage m;
      m.esc_index = esc;
      m.voltage_v = 14.8F;
      m.temperature_k = 300.0F;
      (void)protocol::encode_esc_status(m, g_esc_tid, protocol::kPlantNodeId, frames);
      g_esc_tid = protocol::next_transfer_id(g_esc_tid);
      esc = static_cast<std::uint8_t>((esc + 1U) % protocol::kEscCount);
      next = 0;
    }
    return frames[next++];
  }
};
EscFrameStream g_esc_stream;

/// This tick's 8 frames, in arrival order (encoded here, outside the counted work: the other
/// nodes' side).
std::size_t world_frames(const app::FlightCommand<float>& command, std::uint32_t arrival_tick,
                         Received (&out)[kDrainMaxFrames]) {
  std::size_t n = 0;
  out[n++] = Received{protocol::encode_flight_command(
                          app::to_flight_command_message(command, protocol::kFlightControllerNodeId), g_command_tid,
                          protocol::kGroundStationNodeId),
                      arrival_tick};
  g_command_tid = protocol::next_transfer_id(g_command_tid);
  protocol::CanFrame state[kStateFrames]{};
  const std::size_t ns = protocol::encode_vehicle_state(g_vehicle, g_state_tid, protocol::kPlantNodeId, state, kStateFrames);
  g_state_tid = protocol::next_transfer_id(g_state_tid);
  for (std::size_t i = 0; i < ns; ++i) out[n++] = Received{state[i], arrival_tick};
  while (n < kDrainMaxFrames) out[n++] = Received{g_esc_stream.take(), arrival_tick};
  return n;
}

// --- The mission -----------------------------------------------------------------------------
enum class Step : std::uint8_t { kArm, kTakeoff, kGoTo, kLemniscate, kLemniscateHold, kWaypoints, kWaypointsHold,
                                 kHelix, kHelixHold, kLand, kDone };
constexpr const char* kStepNames[] = {"arm", "takeoff", "goto", "lemniscate", "lemniscate-hold", "waypoints",
                                      "waypoints-hold", "helix", "helix-hold", "land", "done"};
constexpr std::uint64_t kStepTimeoutTicks = 60'000;
constexpr std::uint64_t kWaypointTicks = 10'000;  ///< the waypoints: flown this long, or to the path's end

struct Mission {
  Step step = Step::kArm;
  std::uint64_t since = 0;     ///< tick the step began
  bool sent = false;           ///< the step's command went out, waiting for its effect
  bool accepted = false;
  std::uint64_t accepted_tick = 0;
  bool failed = false;
  Step failed_step = Step::kDone;
  std::uint32_t refusals = 0;  ///< not-settled and the like, retried
  std::uint64_t helix_ticks = 0, lemniscate_ticks = 0;
};
Mission g_mission;

void advance(std::uint64_t tick) {
  g_mission.step = static_cast<Step>(static_cast<std::uint8_t>(g_mission.step) + 1U);
  g_mission.since = tick;
  g_mission.sent = false;
  g_mission.accepted = false;
}

app::FlightCommand<float> command_of(Step step) {
  app::FlightCommand<float> c;
  switch (step) {
    case Step::kArm: c.kind = app::CommandKind::kArm; break;
    case Step::kTakeoff: c.kind = app::CommandKind::kTakeoff; c.height_m = 1.0F; break;
    case Step::kGoTo: {
      c.kind = app::CommandKind::kGoTo;
      const fc::Vec3<float>& hover = app::flight_application().machine().hover_point_m();
      c.position_m = hover + fc::Vec3<float>(1.5F, -1.0F, -0.5F);
      break;
    }
    case Step::kLemniscate: c.kind = app::CommandKind::kStartReference; c.reference = fc::ReferenceKind::kLemniscate; break;
    case Step::kWaypoints: c.kind = app::CommandKind::kStartReference; c.reference = fc::ReferenceKind::kWaypoints; break;
    case Step::kHelix: c.kind = app::CommandKind::kStartReference; c.reference = fc::ReferenceKind::kHelix; break;
    case Step::kLemniscateHold:
    case Step::kWaypointsHold:
    case Step::kHelixHold: c.kind = app::CommandKind::kHold; break;
    case Step::kLand: c.kind = app::CommandKind::kLand; break;
    case Step::kDone: break;
  }
  return c;
}

/// The command this tick's frame carries (kind none: a heartbeat). Commands go out on ticks
/// whose drain precedes a position run, so the mode machine's work on them is split from the
/// attitude loop's. `position_phase`: the tick is a position tick of the running flight.
app::FlightCommand<float> mission_command(std::uint64_t tick, bool position_phase) {
  Mission& m = g_mission;
  app::FlightCommand<float> none;
  if (m.step == Step::kDone) return none;
  const std::uint64_t flown = m.step == Step::kHelix ? kHelixTicks : m.step == Step::kLemniscate ? kLemniscateTicks : 0U;
  if (tick - m.since > kStepTimeoutTicks + flown) {
    m.failed = true;
    m.failed_step = m.step;
    m.step = Step::kDone;
    return none;
  }
  const app::FlightMode mode = app::flight_application().machine().mode();
  const bool flying = mode != app::FlightMode::kDisarmed && mode != app::FlightMode::kArmed;
  if (m.accepted) {  // waiting for the step's effect
    switch (m.step) {
      case Step::kArm: if (mode == app::FlightMode::kArmed) advance(tick); break;
      case Step::kTakeoff:
      case Step::kGoTo:
      case Step::kLemniscateHold:
      case Step::kWaypointsHold:
      case Step::kHelixHold:
        if (mode == app::FlightMode::kHover && tick - m.accepted_tick > 3000U) advance(tick);
        break;
      case Step::kLemniscate:
        if (tick - m.accepted_tick >= kLemniscateTicks) {
          m.lemniscate_ticks = tick - m.accepted_tick;
          advance(tick);
        }
        break;
      case Step::kWaypoints:
        if (tick - m.accepted_tick >= kWaypointTicks || mode == app::FlightMode::kHover) advance(tick);
        if (m.step == Step::kWaypointsHold && mode == app::FlightMode::kHover) advance(tick);  // the path ended by itself
        break;
      case Step::kHelix:
        if (tick - m.accepted_tick >= kHelixTicks) {
          m.helix_ticks = tick - m.accepted_tick;
          advance(tick);
        }
        break;
      case Step::kLand: if (mode == app::FlightMode::kDisarmed) advance(tick); break;
      case Step::kDone: break;
    }
    return none;
  }
  if (m.sent) return none;  // its answer comes with this tick's mode output
  // A flying vehicle's commands wait for a position tick.
  if (flying && !position_phase) return none;
  if (tick % 100U != 0U && !flying) return none;
  m.sent = true;
  return command_of(m.step);
}

void record_answer(std::uint64_t tick, const app::FlightModeOutput<float>& out) {
  Mission& m = g_mission;
  if (!m.sent || m.accepted) return;
  if (out.command_result == app::CommandResult::kAccepted) {
    m.accepted = true;
    m.accepted_tick = tick;
  } else {
    ++m.refusals;
    m.sent = false;  // retried (not settled yet, and the like)
  }
}

// --- The counts ------------------------------------------------------------------------------
using fc::target::InstructionMaximum;

/// One 1 ms: the receive interrupt's pushes, the TIM2 tick split into its parts, EXTI0's position run.
struct Millisecond {
  std::uint32_t can_rx_isr = 0, drain = 0, inputs = 0, modes = 0, attitude = 0, raw_command = 0, node_status = 0,
                rest = 0, tim2 = 0, position = 0;
  std::uint32_t decision = 0;     ///< of modes: health, transitions, admission (every tick)
  std::uint32_t mode_output = 0;  ///< of modes: the reference's sample and the answer's bookkeeping (split ticks)
  bool split = false;  ///< modes and attitude measured apart
  std::uint32_t total() const { return can_rx_isr + tim2 + position; }
  /// The "loops + reference + CAN work": everything but NodeStatus and the decision.
  std::uint32_t loops_reference_can() const { return total() - node_status - decision; }
};

struct Worst {
  InstructionMaximum can_rx_isr, drain, inputs, modes, attitude, modes_and_attitude, raw_command, node_status, rest, tim2, position,
      total, total_without_node_status, total_without_command, total_without_modes;
  InstructionMaximum modes_without_command, drain_command_frame, drain_state_transfer, drain_esc_status_frames;
  InstructionMaximum decision, decision_without_command, mode_output, loops_reference_can;
  InstructionMaximum modes_by_command[app::kCommandKindCount];
  Millisecond worst_ms{}, worst_without_command_ms{}, worst_loops_reference_can_ms{};
  std::uint64_t worst_ms_tick = 0, worst_without_command_tick = 0, worst_loops_reference_can_tick = 0;
  std::uint64_t ticks_without_decision = 0;  ///< ticks the trace point did not split (must stay 0)
  std::uint64_t ticks = 0, position_runs = 0, split_ticks = 0, unsplit_controller_ticks = 0;
};
Worst g_worst;
std::uint64_t g_instructions_total = 0;

std::uint32_t since(std::uint32_t from, std::uint32_t to, std::uint32_t overhead) {
  const std::uint32_t d = to - from;
  return d > overhead ? d - overhead : 0U;
}

void print_millisecond(const char* key, std::uint64_t tick, const Millisecond& ms) {
  Line().text(key).text(" tick ").u64(tick).text(" can_rx_isr ").u64(ms.can_rx_isr).text(" drain ").u64(ms.drain)
      .text(" inputs ").u64(ms.inputs).text(" modes ").u64(ms.modes).text(" attitude ").u64(ms.attitude)
      .text(" raw_command ").u64(ms.raw_command).text(" node_status ").u64(ms.node_status).text(" rest ").u64(ms.rest)
      .text(" position ").u64(ms.position).text(" decision ").u64(ms.decision).text(" mode_output ")
      .u64(ms.mode_output).text(" split ").u64(ms.split ? 1U : 0U).emit();
}

void print(const char* key, const InstructionMaximum& m) {
  Line().text("ft_part ").text(key).text(" ").u64(m.value).text(" ").u64(m.tick).emit();
}

bool fly(std::uint32_t overhead) {
  Received frames[kDrainMaxFrames];
  std::uint64_t last_position_tick = 0;
  bool any_position = false;
  const std::uint64_t limit = kHelixTicks + kLemniscateTicks + 200'000U;
  std::uint32_t previous = InstructionCounter::now();
  for (std::uint64_t k = 0; k < limit && g_mission.step != Step::kDone; ++k) {
    const std::uint32_t top = InstructionCounter::now();
    g_instructions_total += top - previous;  // every instruction of the run, the world's included
    previous = top;
    const app::FlightModeOutput<float>& before = app::last_mode_output();
    app::follow_reference(before, g_vehicle);
    const bool closed_loop = before.drive == app::RotorDrive::kClosedLoop;
    const bool position_phase = closed_loop && any_position && (k - last_position_tick) % kPositionDivider == 0U;
    const app::FlightCommand<float> command = mission_command(k, position_phase);
    const std::uint64_t stamp_us = k * 1000U;
    const std::size_t n = world_frames(command, static_cast<std::uint32_t>(k), frames);

    Millisecond ms;
    // The receive interrupt's side: each frame into the ring.
    std::uint32_t t = InstructionCounter::now();
    for (std::size_t i = 0; i < n; ++i) (void)g_ring.push(frames[i]);
    ms.can_rx_isr = since(t, InstructionCounter::now(), overhead);

    g_now_us = stamp_us + 20U;
    g_marks = Marks{};
    g_tick_count = k;
    t = InstructionCounter::now();
    fc::hal::on_tick(k);
    const std::uint32_t end = InstructionCounter::now();
    ++g_tick_count;
    ms.tim2 = since(t, end, overhead);
    const Marks& mk = g_marks;
    ms.drain = since(mk.drain_in, mk.drain_out, overhead);
    ms.inputs = since(mk.drain_out, mk.health, overhead);
    const app::FlightModeOutput<float>& out = app::last_mode_output();
    const bool controller_ran = out.drive == app::RotorDrive::kClosedLoop || out.drive == app::RotorDrive::kAttitudeHeld;
    std::uint32_t modes_and_attitude = since(mk.health, mk.tx_in, overhead);
    if (mk.decided_seen) ms.decision = since(mk.health, mk.decided, overhead);
    if (mk.busy_seen) {
      ms.split = true;
      ms.modes = since(mk.health, mk.busy, overhead);
      ms.mode_output = since(mk.decided, mk.busy, overhead);
      ms.attitude = since(mk.busy, mk.tx_in, overhead);
    } else if (!controller_ran) {
      ms.split = true;
      ms.modes = modes_and_attitude;
    }
    ms.raw_command = since(mk.tx_in, mk.tx_out, overhead);
    ms.node_status = mk.status_sent ? since(mk.tx_out, mk.status_out, overhead) : 0U;
    const std::uint32_t parts = ms.drain + ms.inputs + modes_and_attitude + ms.raw_command + ms.node_status;
    ms.rest = ms.tim2 > parts ? ms.tim2 - parts : 0U;

    if (g_deferred_requested) {
      last_position_tick = k;
      any_position = true;
      t = InstructionCounter::now();
      fc::hal::on_deferred_tick();
      ms.position = since(t, InstructionCounter::now(), overhead);
      g_deferred_requested = false;
      ++g_worst.position_runs;
    }
    record_answer(k, out);

    Worst& w = g_worst;
    ++w.ticks;
    w.can_rx_isr.add(ms.can_rx_isr, k);
    w.drain.add(ms.drain, k);
    if (mk.frames == kDrainMaxFrames) {  // 1 command frame, 3 state frames, 4 esc.Status frames
      w.drain_command_frame.add(since(mk.drain_in, mk.after_frame[0], overhead), k);
      w.drain_state_transfer.add(since(mk.after_frame[0], mk.after_frame[kStateFrames], overhead), k);
      w.drain_esc_status_frames.add(since(mk.after_frame[kStateFrames], mk.after_frame[kDrainMaxFrames - 1U], overhead), k);
    }
    w.inputs.add(ms.inputs, k);
    w.modes_and_attitude.add(modes_and_attitude, k);
    if (mk.decided_seen) {
      w.decision.add(ms.decision, k);
      if (command.kind == app::CommandKind::kNone) w.decision_without_command.add(ms.decision, k);
      if (ms.loops_reference_can() > w.loops_reference_can.value) {
        w.worst_loops_reference_can_ms = ms, w.worst_loops_reference_can_tick = k;
      }
      w.loops_reference_can.add(ms.loops_reference_can(), k);
    } else {
      ++w.ticks_without_decision;
    }
    if (mk.busy_seen) w.mode_output.add(ms.mode_output, k);
    if (ms.split) {
      ++w.split_ticks;
      w.modes.add(ms.modes, k);
      w.attitude.add(ms.attitude, k);
      if (command.kind != app::CommandKind::kNone) {
        w.modes_by_command[static_cast<std::size_t>(command.kind)].add(ms.modes, k);
      } else {
        w.modes_without_command.add(ms.modes, k);
      }
    } else {
      ++w.unsplit_controller_ticks;
    }
    w.raw_command.add(ms.raw_command, k);
    if (mk.status_sent) w.node_status.add(ms.node_status, k);
    w.rest.add(ms.rest, k);
    w.tim2.add(ms.tim2, k);
    if (ms.position > 0U) w.position.add(ms.position, k);
    // The bracket the trace point replaced (kept: report.json keeps its fields). The whole 1 ms
    // less NodeStatus; on ticks that judge no command that bounds "loops + reference + CAN work"
    // from above (the machine's decision in); less the whole machine (its reference sample
    // with it), on split ticks, from below.
    w.total_without_node_status.add(ms.total() - ms.node_status, k);
    if (ms.split) w.total_without_modes.add(ms.total() - ms.node_status - ms.modes, k);
    if (command.kind == app::CommandKind::kNone) {
      if (ms.total() - ms.node_status > w.total_without_command.value) w.worst_without_command_ms = ms, w.worst_without_command_tick = k;
      w.total_without_command.add(ms.total() - ms.node_status, k);
    }
    if (ms.total() > w.total.value) w.worst_ms = ms, w.worst_ms_tick = k;
    w.total.add(ms.total(), k);
  }
  return !g_mission.failed && g_mission.step == Step::kDone;
}

}  // namespace

[[noreturn]] void fc::hal::image_main() {
  InstructionCounter::start();
  const std::uint32_t overhead = InstructionCounter::overhead();
  Line().text("counter_overhead ").u64(overhead).emit();
  app::g_flight_status.boot.application = app::prepare_flight_loops();
  app::prepare_vehicle_link();
  const bool configured = app::g_flight_status.boot.application == app::FlightApplication<float>::ConfigureResult::kOk;
  const bool ok = configured && fly(overhead) && g_unexpected_acknowledges == 0U;

  const Worst& w = g_worst;
  Line().text("ft_helix_s ").u64(FC_TIMING_HELIX_S).text(" helix_ticks ").u64(g_mission.helix_ticks)
      .text(" lemniscate_s ").u64(FC_TIMING_LEMNISCATE_S).text(" lemniscate_ticks ").u64(g_mission.lemniscate_ticks).emit();
  Line().text("ft_instructions_total ").u64(g_instructions_total).emit();
  Line().text("ft_ticks ").u64(w.ticks).text(" position_runs ").u64(w.position_runs).text(" split_ticks ")
      .u64(w.split_ticks).text(" unsplit_controller_ticks ").u64(w.unsplit_controller_ticks).emit();
  Line().text("ft_mission done ").u64(g_mission.step == Step::kDone && !g_mission.failed ? 1U : 0U).text(" failed_step ")
      .text(g_mission.failed ? kStepNames[static_cast<std::size_t>(g_mission.failed_step)] : "none").text(" retried ")
      .u64(g_mission.refusals).emit();
  print("can_rx_isr", w.can_rx_isr);
  print("drain", w.drain);
  print("drain_command_frame", w.drain_command_frame);
  print("drain_state_transfer", w.drain_state_transfer);
  print("drain_esc_status_frames", w.drain_esc_status_frames);
  print("inputs", w.inputs);
  print("modes", w.modes);
  print("modes_without_command", w.modes_without_command);
  print("attitude", w.attitude);
  print("modes_and_attitude", w.modes_and_attitude);
  print("raw_command", w.raw_command);
  print("node_status", w.node_status);
  print("rest", w.rest);
  print("tim2", w.tim2);
  print("position", w.position);
  print("total_without_node_status", w.total_without_node_status);
  print("total_without_command", w.total_without_command);
  print("total_without_modes", w.total_without_modes);
  print("decision", w.decision);
  print("decision_without_command", w.decision_without_command);
  print("mode_output", w.mode_output);
  print("loops_reference_can", w.loops_reference_can);
  print("total", w.total);
  for (std::size_t i = 0; i < app::kCommandKindCount; ++i) {
    const InstructionMaximum& m = w.modes_by_command[i];
    if (m.value == 0U) continue;
    Line().text("ft_modes_command ").text(app::command_kind_name(static_cast<app::CommandKind>(i)).data()).text(" ")
        .u64(m.value).text(" ").u64(m.tick).emit();
  }
  print_millisecond("ft_worst_without_command_ms", w.worst_without_command_tick, w.worst_without_command_ms);
  print_millisecond("ft_worst_loops_reference_can_ms", w.worst_loops_reference_can_tick, w.worst_loops_reference_can_ms);
  Line().text("ft_ticks_without_decision ").u64(w.ticks_without_decision).emit();
  const Millisecond& ms = w.worst_ms;
  Line().text("ft_worst_ms tick ").u64(w.worst_ms_tick).text(" split ").u64(ms.split ? 1U : 0U).text(" can_rx_isr ")
      .u64(ms.can_rx_isr).text(" drain ").u64(ms.drain).text(" inputs ").u64(ms.inputs).text(" modes ").u64(ms.modes)
      .text(" attitude ").u64(ms.attitude).emit();
  Line().text("ft_worst_ms_tail raw_command ").u64(ms.raw_command).text(" node_status ").u64(ms.node_status)
      .text(" rest ").u64(ms.rest).text(" tim2 ").u64(ms.tim2).text(" position ").u64(ms.position).text(" total ")
      .u64(ms.total()).emit();
  const app::FlightModeCounters& c = app::flight_application().machine().counters();
  Line line;
  line.text("ft_mode_entries");
  for (std::uint32_t e : c.mode_entries) line.text(" ").u64(e);
  line.emit();
  const app::AttitudeLoopStatus& st = app::g_flight_status.attitude;
  Line().text("ft_status position_overruns ").u64(st.position_overruns).text(" node_status_due ").u64(st.node_status_due)
      .text(" watchdog_kicks ").u64(g_watchdog_kicks).text(" watchdog_withheld ").u64(st.watchdog_withheld).emit();
  const app::VehicleLinkCounters& lc = app::vehicle_link_counters();
  Line().text("ft_link frames ").u64(lc.frames_received).text(" command_frames ").u64(lc.command_frames)
      .text(" esc_status_frames ").u64(lc.esc_status_frames).text(" states ").u64(lc.states_accepted)
      .text(" receiver_rejections ").u64(lc.receiver_rejections).text(" drains_at_limit ").u64(lc.drains_at_limit)
      .text(" ring_dropped ").u64(g_ring.dropped()).emit();
  Line().text("stack_high_water_bytes ").u64(fc::hal::stack_high_water_bytes()).emit();
  Line().text("done ").u64(ok ? 1U : 0U).emit();
  fc::target::semihosting_exit(ok);
}
