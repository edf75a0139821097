// fc_node --flight commanded (the default): the flight application (mode machine + flight
// controller, firmware/app/flight_application.hpp) flies what the ground station commands
// in ppcfc.FlightCommand frames; nothing arms or flies by itself.
//
// Per 1 kHz tick: at most one command from the queue is judged (heartbeats before it only
// refresh the link); a kill clears the queue and goes first, so it is judged on the first
// tick after its frame arrived. The link's time is the tick's clock when the message is
// taken (lockstep: the plant's sample clock, like the state's). Every judged command and
// every mode change is recorded (fc_node.json); the answer goes out at once in a NodeStatus
// (flight_status_code.hpp) and the node repeats it at 1 Hz.
//
// Health inputs on Linux: no fault record, no crystal, no watchdog exist here, so those
// checks pass by construction (stated in fc_node.json "health_assumed"), unless --boot-faults
// stands in for a board whose earlier run faulted (set_boot_faults): then the arm is refused
// until an acknowledge-faults is accepted, through RestartNode too (on the board a reset is
// not an acknowledge, firmware/app/stm32f405/board_health.hpp); the ESCs: from their
// uavcan.equipment.esc.Status (offer_esc_status, esc_health_monitor.hpp), judged on the tick's
// clock at every tick: arming is refused while one is not reporting or its error count rose.
// In flight, a loss of ESC status is counted (fc_node.json "esc_status"), not a failsafe
// (esc_health_monitor.hpp says why).
// restart(): uavcan.protocol.RestartNode accepted (disarmed only): the flight application,
// the command link, the ESC knowledge (per-ESC freshness and error counts) and the uptime
// start again as at boot; the records of the whole process (answers, transitions, the mode
// machine's counters summed over the restarts, the frame counters) stay in fc_node.json.
#pragma once

#include <array>
#include <cstdint>
#include <cstdio>
#include <memory>

#include "firmware/app/controller_log_record.hpp"
#include "firmware/app/esc_status_link.hpp"
#include "firmware/app/flight_application.hpp"
#include "firmware/app/flight_command_link.hpp"
#include "firmware/app/flight_status_code.hpp"
#include "firmware/app/linux/mode_log_record.hpp"
#include "firmware/app/linux/node_scalar.hpp"
#include "firmware/app/linux/state_input.hpp"
#include "firmware/app/spsc_ring.hpp"
#include "firmware/protocol/flight_command.hpp"
#include "firmware/protocol/node_status.hpp"

namespace fc::app::linux_node {

template <typename T, std::size_t LogCapacity, std::size_t ModeLogCapacity>
class CommandedProgram {
 public:
  using LogRing = SpscRing<ControllerLogRecord<T>, LogCapacity>;
  using ModeLogRing = SpscRing<ModeLogRecord, ModeLogCapacity>;

  bool configure(const FlightControllerConfig<T>& config) { return configure(config, FlightModeConfig<T>{}, true); }
  /// From the parameters (fc_node_parameters.hpp): `parameters_valid` false (a cross-parameter
  /// rule broken) or a configuration the application rejects: the pre-arm check refuses
  /// every arm (parameters-invalid). Only while disarmed (the caller's rule).
  bool configure(const FlightControllerConfig<T>& config, const FlightModeConfig<T>& modes, bool parameters_valid) {
    position_divider_ = static_cast<std::uint64_t>(config.position_divider);
    const bool ok = app_.configure(config, modes, typename ReferenceTrajectory<T>::Params{}) ==
                        FlightApplication<T>::ConfigureResult::kOk &&
                    parameters_valid;
    health_.fault_record_unread = boot_fault_record_;
    health_.crystal_running = true;
    health_.watchdog_reset_unacknowledged = boot_watchdog_reset_;
    health_.parameters_valid = ok;
    return ok;
  }

  /// --schedule: a position tick in tick()'s order or the flight image's.
  void set_schedule(LoopSchedule schedule) { schedule_ = schedule; }

  /// --boot-faults: what the board's boot would have found, pending until acknowledged.
  void set_boot_faults(bool fault_record_pending, bool watchdog_reset_unacknowledged) {
    boot_fault_record_ = fault_record_pending;
    boot_watchdog_reset_ = watchdog_reset_unacknowledged;
    health_.fault_record_unread = fault_record_pending;
    health_.watchdog_reset_unacknowledged = watchdog_reset_unacknowledged;
  }

  /// A frame with esc.Status's data type: reassembled (refusals counted per reason); a
  /// complete status updates the ESC monitor at `now_us` (the tick clock). False for a frame
  /// of another type.
  bool offer_esc_status(const protocol::CanFrame& frame, std::uint64_t receive_wall_us, std::uint64_t now_us) {
    return esc_link_.offer_frame(frame, receive_wall_us, now_us);
  }

  /// RestartNode accepted: everything a boot starts fresh (see the header); the caller then
  /// configures the application again, as at boot.
  void restart(std::uint64_t now_us) {
    if (transitions_count_ < transitions_.size()) {
      transitions_[transitions_count_++] =
          Transition{now_us, app_.machine().mode(), FlightMode::kDisarmed, "restart-node", link_.has_link(), link_.link_time_us()};
    }
    counters_before_restarts_ = total_counters();
    flights_before_restarts_ += app_.flights_started();
    // Rebuilt in place as at boot: it holds atomics (latest_value.hpp), so it has no assignment.
    std::destroy_at(&app_);
    std::construct_at(&app_);
    // The command link starts again (its receiver's frame counts with it, as before the link
    // was shared); the heartbeat and queue-overflow counts are kept for fc_node.json.
    heartbeats_before_restarts_ += link_.heartbeats();
    overflows_before_restarts_ += link_.queue_overflows();
    link_ = FlightCommandLink<T>{};
    status_ = FlightStatusCode{};
    closed_loop_tick_ = 0;
    esc_link_.restart_monitor();
    esc_reporting_ = false;
    uptime_origin_us_ = now_us;
    uptime_started_ = true;
    ++restarts_;
  }
  /// The uptime counts from the node's first tick on its clock. In lockstep that clock is the
  /// plant's sample time, which for a node started mid-flight (a process restarted after a
  /// crash) is not 0: counting from 0 there made NodeStatus jump from 0 (the statuses sent
  /// before the first sample) to the plant's time. Later calls change nothing.
  void start_uptime_clock(std::uint64_t now_us) {
    if (uptime_started_) return;
    uptime_origin_us_ = now_us;
    uptime_started_ = true;
  }
  std::uint32_t restarts() const { return restarts_; }
  std::uint32_t esc_losses_in_flight() const { return esc_losses_in_flight_; }
  std::uint64_t armed_ticks_without_esc_status() const { return armed_ticks_without_esc_status_; }

  /// A frame with the FlightCommand's data type: decoded (refusals counted per reason) and,
  /// if accepted, queued. Returns false for a frame of another type (not ours to judge).
  bool offer_frame(const protocol::CanFrame& frame, std::uint64_t receive_wall_us) {
    return link_.offer_frame(frame, receive_wall_us);
  }

  static bool is_flight_command_frame(const protocol::CanFrame& frame) {
    return FlightCommandLink<T>::is_flight_command_frame(frame);
  }
  bool has_pending_command() const { return link_.has_pending_command(); }

  struct TickOutput {
    RotorCommand<float> command{};
    bool answered = false;  ///< a command was judged this tick: publish its answer now
  };

  TickOutput tick(std::uint64_t now_us, const StateInput<T>& in, LogRing& log, ModeLogRing& mode_log) {
    FlightModeInputs<T> mi;
    mi.now_us = now_us;
    mi.has_state = in.has_state;
    mi.state_time_us = in.time_us;
    mi.state = in.state;
    mi.position_dead_reckoned_us = in.position_dead_reckoned_us;
    const typename FlightCommandLink<T>::Taken taken = link_.take(now_us);
    mi.command = taken.command;
    const std::uint64_t received_wall_us = taken.received_us;
    mi.has_link = link_.has_link();
    mi.link_time_us = link_.link_time_us();
    const EscHealth esc = esc_link_.evaluate(now_us);
    health_.escs_reporting = esc.reporting;
    health_.esc_errors_steady = esc.errors_steady;
    mi.health = health_;
    const FlightMode before = app_.machine().mode();
    const FlightModeCounters counters_before = app_.machine().counters();
    const typename FlightApplication<T>::TickResult r = app_.tick(mi, schedule_);
    if (r.mode.acknowledge_boot_faults) set_boot_faults(false, false);
    TickOutput out;
    for (std::size_t i = 0; i < 4; ++i) out.command.rotor_speed_rad_s[i] = node_scalar_to_float(r.command.rotor_speed_rad_s[i]);
    if (mi.command.kind != CommandKind::kNone) {
      note_answer(status_, mi.command.kind, r.mode.command_result);
      out.answered = true;
      if (answers_count_ < answers_.size()) {
        answers_[answers_count_++] = Answer{now_us, received_wall_us, mi.command.kind, r.mode.command_result, before,
                                            r.mode.mode};
      }
    }
    if (r.mode.mode != before) {
      note_transition(now_us, before, r.mode.mode, mi.command.kind, r.mode.command_result, counters_before, mi);
    }
    status_.mode = r.mode.mode;
    note_esc_health(esc, r.mode.mode != FlightMode::kDisarmed, now_us);
    if (r.mode.drive == RotorDrive::kClosedLoop) {
      if (r.mode.start_flight) closed_loop_tick_ = 0;
      if (closed_loop_tick_ % position_divider_ == 0) {
        log.push(make_controller_log_record(app_.controller().status(), in.time_us,
                                            static_cast<std::uint32_t>(closed_loop_tick_), r.command));
      }
      ++closed_loop_tick_;
      ++closed_loop_ticks_;
    }
    ModeLogRecord m;
    m.tick_time_us = now_us;
    m.mode = static_cast<std::uint8_t>(r.mode.mode);
    m.drive = static_cast<std::uint8_t>(r.mode.drive);
    const bool closed = r.mode.drive == RotorDrive::kClosedLoop;
    for (int i = 0; i < 3; ++i) {
      m.reference_m[static_cast<std::size_t>(i)] = closed ? node_scalar_to_float(r.mode.reference.position_m[i]) : kNoValue;
      m.envelope_m[static_cast<std::size_t>(i)] = closed ? node_scalar_to_float(app_.controller().status().envelope_m[i]) : kNoValue;
    }
    m.rotor_command_rad_s = out.command.rotor_speed_rad_s;
    if (!mode_log.push(m)) ++mode_log_dropped_;
    ++ticks_;
    return out;
  }

  /// The NodeStatus this node sends at now_us (uptime on the tick's clock).
  protocol::NodeStatusMessage node_status(std::uint64_t now_us) const {
    return flight_node_status(status_, now_us > uptime_origin_us_ ? now_us - uptime_origin_us_ : 0U);
  }

  FlightMode mode() const { return app_.machine().mode(); }
  const FlightControllerConfig<T>& controller_config() const { return app_.controller().config(); }
  const FlightModeConfig<T>& mode_config() const { return app_.machine().config(); }
  std::uint64_t ticks() const { return ticks_; }
  std::uint32_t mode_log_dropped() const { return mode_log_dropped_; }

  /// fc_node.json's fields of this program (each line starts with " " and ends with ",\n").
  void write_json(std::FILE* f) const {
    const FlightModeCounters c = total_counters();  // over every restart of the node
    (void)std::fprintf(f, " \"ticks\": %llu, \"closed_loop_ticks\": %llu, \"flights_started\": %u, \"final_mode\": \"%s\","
                 " \"kills\": %u, \"arms\": %u, \"heartbeats\": %u, \"command_queue_overflows\": %u,"
                 " \"time_reversals\": %u,\n",
                 static_cast<unsigned long long>(ticks_), static_cast<unsigned long long>(closed_loop_ticks_),
                 flights_before_restarts_ + app_.flights_started(), name(app_.machine().mode()), c.kills, c.arms,
                 heartbeats_before_restarts_ + link_.heartbeats(), overflows_before_restarts_ + link_.queue_overflows(),
                 c.time_reversals);
    (void)std::fprintf(f, " \"health_assumed\": {\"fault_record_unread\": %s, \"crystal_running\": true,"
                 " \"watchdog_reset_unacknowledged\": %s, \"boot_fault_acknowledges\": %u,"
                 " \"why\": \"no fault record, crystal or watchdog on Linux; the first two as --boot-faults gave them,"
                 " until acknowledged\"},\n",
                 boot_fault_record_ ? "true" : "false", boot_watchdog_reset_ ? "true" : "false", c.boot_fault_acknowledges);
    write_esc_json(f);
    (void)std::fprintf(f, " \"command_results\": {");
    print_counts(f, c.command_results, [](std::size_t i) { return command_result_name(static_cast<CommandResult>(i)); });
    (void)std::fprintf(f, "},\n \"arm_refusals\": {");
    print_counts(f, c.arm_refusals, [](std::size_t i) { return command_result_name(static_cast<CommandResult>(i)); });
    (void)std::fprintf(f, "},\n \"command_frames\": {");
    static constexpr const char* kFrameStatus[protocol::kFlightCommandDecodeStatusCount] = {
        "accepted", "not_extended", "unknown_id", "unknown_source_node", "wrong_dlc", "not_single_frame",
        "not_for_this_node", "unknown_kind", "unknown_reference", "invalid_position", "retransmission"};
    for (std::size_t i = 0; i < protocol::kFlightCommandDecodeStatusCount; ++i) {
      (void)std::fprintf(f, "%s\"%s\": %u", i ? ", " : "", kFrameStatus[i],
                   link_.receiver().count(static_cast<protocol::FlightCommandDecodeStatus>(i)));
    }
    (void)std::fprintf(f, "},\n \"commands\": [");
    for (std::size_t i = 0; i < answers_count_; ++i) {
      const Answer& a = answers_[i];
      (void)std::fprintf(f, "%s\n  {\"at_s\": %.3f, \"received_wall_us\": %llu, \"kind\": \"%s\", \"result\": \"%s\","
                   " \"mode_before\": \"%s\", \"mode_after\": \"%s\"}",
                   i ? "," : "", static_cast<double>(a.at_us) * 1e-6, static_cast<unsigned long long>(a.received_wall_us),
                   std::string_view(command_kind_name(a.kind)).data(), std::string_view(command_result_name(a.result)).data(),
                   name(a.before), name(a.after));
    }
    (void)std::fprintf(f, "],\n \"mode_transitions\": [");
    for (std::size_t i = 0; i < transitions_count_; ++i) {
      const Transition& t = transitions_[i];
      char link_at[32] = "null";  // absent, not zero, before the first ground-station message
      if (t.had_link) (void)std::snprintf(link_at, sizeof link_at, "%.3f", static_cast<double>(t.link_time_us) * 1e-6);
      (void)std::fprintf(f, "%s\n  {\"at_s\": %.3f, \"from\": \"%s\", \"to\": \"%s\", \"cause\": \"%s\","
                   " \"link_message_at_s\": %s}", i ? "," : "",
                   static_cast<double>(t.at_us) * 1e-6, name(t.from), name(t.to), t.cause, link_at);
    }
    (void)std::fprintf(f, "],\n \"mode_log\": {\"file\": \"mode_log.csv\", \"dropped\": %u},\n", mode_log_dropped_);
  }

 private:
  static constexpr float kNoValue = __builtin_nanf("");
  struct Answer {
    std::uint64_t at_us, received_wall_us;
    CommandKind kind;
    CommandResult result;
    FlightMode before, after;
  };
  struct Transition {
    std::uint64_t at_us;
    FlightMode from, to;
    const char* cause;
    /// The newest ground-station message (command or heartbeat) taken by that tick, on the
    /// tick clock: a link-lost transition is judged against it (fc_node.json).
    bool had_link;
    std::uint64_t link_time_us;
  };

  static const char* name(FlightMode m) { return flight_mode_name(m).data(); }  // the names are literals

  /// The mode machine's counters plus those of the runs before each restart.
  FlightModeCounters total_counters() const {
    FlightModeCounters t = counters_before_restarts_;
    const FlightModeCounters& c = app_.machine().counters();
    const auto add = [](auto& into, const auto& from) {
      for (std::size_t i = 0; i < into.size(); ++i) into[i] += from[i];
    };
    add(t.command_results, c.command_results);
    add(t.arm_refusals, c.arm_refusals);
    add(t.auto_transitions, c.auto_transitions);
    add(t.mode_entries, c.mode_entries);
    t.kills += c.kills;
    t.arms += c.arms;
    t.boot_fault_acknowledges += c.boot_fault_acknowledges;
    t.time_reversals += c.time_reversals;
    return t;
  }

  /// In flight: each loss of the ESCs' reporting (reporting -> not) and the ticks flown without it.
  void note_esc_health(const EscHealth& esc, bool armed, std::uint64_t now_us) {
    if (armed && esc_reporting_ && !esc.reporting) {
      if (esc_losses_in_flight_ == 0) first_esc_loss_in_flight_us_ = now_us;
      ++esc_losses_in_flight_;
    }
    if (armed && !esc.reporting) ++armed_ticks_without_esc_status_;
    esc_reporting_ = esc.reporting;
  }

  void write_esc_json(std::FILE* f) const {
    const protocol::EscStatusReceiverCounters& c = esc_link_.receiver().counters();
    const EscHealthMonitor& esc_monitor = esc_link_.monitor();
    const EscHealthConfig& k = esc_monitor.config();
    char first_loss[32] = "null";  // absent, not zero, when there was none
    if (esc_losses_in_flight_ > 0) {
      (void)std::snprintf(first_loss, sizeof first_loss, "%.3f", static_cast<double>(first_esc_loss_in_flight_us_) * 1e-6);
    }
    (void)std::fprintf(f, " \"esc_status\": {\"timeout_s\": %.3f, \"error_window_s\": %.3f, \"failsafe\": false,"
                 " \"losses_in_flight\": %u, \"first_loss_in_flight_at_s\": %s, \"armed_ticks_without_status\": %llu,"
                 " \"error_rises\": %u,"
                 " \"error_count_resets\": %u, \"restarts\": %u,\n  \"per_esc\": [",
                 static_cast<double>(k.status_timeout_us) * 1e-6, static_cast<double>(k.error_window_us) * 1e-6,
                 esc_losses_in_flight_, first_loss, static_cast<unsigned long long>(armed_ticks_without_esc_status_),
                 esc_monitor.error_rises(), esc_monitor.error_count_resets(), restarts_);
    for (std::size_t i = 0; i < EscHealthMonitor::kEscs; ++i) {
      (void)std::fprintf(f, "%s{\"statuses\": %u, \"error_count\": %u, \"rpm\": %d}", i ? ", " : "",
                   esc_monitor.statuses(i), esc_monitor.error_count(i), esc_monitor.rpm(i));
    }
    (void)std::fprintf(f, "],\n  \"frames\": {\"accepted\": %u, \"not_measured_values\": %u, \"not_extended\": %u,"
                 " \"unknown_id\": %u, \"wrong_source_node\": %u, \"wrong_dlc\": %u, \"missing_start\": %u,"
                 " \"wrong_toggle\": %u, \"missing_frame\": %u, \"malformed_transfer\": %u, \"transfer_timeout\": %u,"
                 " \"bad_crc\": %u, \"duplicate_transfer_id\": %u, \"stale_transfer_id\": %u, \"unknown_esc_index\": %u,"
                 " \"invalid_value\": %u}},\n",
                 c.accepted, c.not_measured_values, c.not_extended, c.unknown_id, c.wrong_source_node, c.wrong_dlc,
                 c.missing_start, c.wrong_toggle, c.missing_frame, c.malformed_transfer, c.transfer_timeout, c.bad_crc,
                 c.duplicate_transfer_id, c.stale_transfer_id, c.unknown_esc_index, c.invalid_value);
  }

  template <typename Counts, typename Name>
  static void print_counts(std::FILE* f, const Counts& counts, Name name_of) {
    bool first = true;
    for (std::size_t i = 0; i < counts.size(); ++i) {
      if (counts[i] == 0) continue;
      (void)std::fprintf(f, "%s\"%s\": %u", first ? "" : ", ", std::string_view(name_of(i)).data(), counts[i]);
      first = false;
    }
  }

  static const char* auto_cause_name(std::size_t i) {
    static constexpr const char* kNames[kAutoTransitionCount] = {
        "idle-timeout", "takeoff-complete", "path-complete", "touchdown", "state-lost",
        "link-lost", "link-regained", "hold-timeout", "state-recovered", "descent-complete", "pose-lost"};
    return kNames[i];
  }

  void note_transition(std::uint64_t now_us, FlightMode from, FlightMode to, CommandKind kind, CommandResult result,
                       const FlightModeCounters& before, const FlightModeInputs<T>& in) {
    const char* cause = "command";
    const FlightModeCounters& after = app_.machine().counters();
    for (std::size_t i = 0; i < kAutoTransitionCount; ++i) {
      if (after.auto_transitions[i] != before.auto_transitions[i]) cause = auto_cause_name(i);
    }
    if (kind != CommandKind::kNone && result == CommandResult::kAccepted) cause = command_kind_name(kind).data();
    if (transitions_count_ < transitions_.size()) {
      transitions_[transitions_count_++] = Transition{now_us, from, to, cause, in.has_link, in.link_time_us};
    }
  }

  FlightApplication<T> app_{};
  FlightCommandLink<T> link_{};
  HealthInputs health_{};
  bool boot_fault_record_ = false;   ///< --boot-faults fault-record|both, until acknowledged
  bool boot_watchdog_reset_ = false;  ///< --boot-faults watchdog-reset|both, until acknowledged
  EscStatusLink esc_link_{};
  bool esc_reporting_ = false;
  std::uint32_t esc_losses_in_flight_ = 0, restarts_ = 0;
  std::uint64_t armed_ticks_without_esc_status_ = 0, first_esc_loss_in_flight_us_ = 0;
  std::uint64_t uptime_origin_us_ = 0;
  bool uptime_started_ = false;
  FlightModeCounters counters_before_restarts_{};
  std::uint32_t flights_before_restarts_ = 0;
  std::uint32_t overflows_before_restarts_ = 0, heartbeats_before_restarts_ = 0;
  FlightStatusCode status_{};
  std::uint64_t position_divider_ = 5;
  LoopSchedule schedule_ = LoopSchedule::kPositionFirst;
  std::uint64_t closed_loop_tick_ = 0, closed_loop_ticks_ = 0, ticks_ = 0;
  std::uint32_t mode_log_dropped_ = 0;
  std::array<Answer, 128> answers_{};
  std::size_t answers_count_ = 0;
  std::array<Transition, 128> transitions_{};
  std::size_t transitions_count_ = 0;
};

}  // namespace fc::app::linux_node
