// fc_node: the flight-controller process of the SIL. The same FlightController<T> as the
// in-process experiment and the STM32 image, behind SocketCAN (hal/linux) and the DroneCAN
// protocol layer (firmware/protocol), with the image's arming state machine.
//
//   fc_node [--interface vcan0] [--mode lockstep|realtime] [--duration S]
//           [--precision float|double] [--state-format fd|classic]
//           [--transfer-id-timeout-ms MS] [--out DIR]
//
// Lockstep (the plant is the time master): for each tick, wait (one recvmmsg with
// MSG_WAITFORONE and a receive timeout) until a state sample completes, run the tick,
// send the RawCommand (one send). The command carries the transfer ID of the state it
// answers, so the plant can match command to tick. The controller's clock is the
// plant's sample clock (state_link.hpp), so a loaded or stalled host changes nothing:
//  - a sample the plant sends again (same sample time, new transfer ID, after its command
//    wait timed out) is answered with the command already computed for it, not ticked
//    twice (FD state only: the classic transfer carries no sample time, its clock is
//    accepted transfers x 1 ms);
//  - a sample rejected only for an invalid value (a sensor fault) is still a tick of the
//    plant's clock: the node ticks on the last good sample, which ages, so the failsafe
//    engages after kStateTimeoutUs of plant time, as in real time; a gap in the plant's
//    clock (ticks it ran without us) is judged the same way;
//  - without samples the clock stands still; after kIdleExitUs of wall time without one
//    the node sends the stop command and exits.
// Real time: a 1 kHz timerfd; each tick drains the socket, runs on the newest state, and
// the arming machine runs on the wall clock (failsafe kStateTimeoutUs after the newest
// valid sample was received).
//
// Arming (firmware/app/stm32f405/arming.hpp): disarmed -> armed after 0.5 s of valid
// state; armed -> failsafe when the newest valid state is older than 50 ms; while not
// armed the command is 0 rad/s on every rotor (the image's stop command). Every entry into
// armed starts a new flight: controller reset, flight time and reference restart at 0.
//
// Controller log (docs/flight-log.md): after every tick that ran the position loop, the
// tick pushes one ControllerLogRecord (FlightController::status(), the rotor command and
// the sample time of the state it used) into a fixed-capacity lock-free ring; the run
// loop drains the ring into DIR/controller_log.csv between ticks. A full ring drops the
// record and counts it (controller_log.dropped in fc_node.json); a log that cannot be
// written does not stop the flight (controller_log.open_failed / write_errors).
//
// The tick loops allocate nothing and do no stream I/O: all buffers are sized before.
#include <algorithm>
#include <array>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>
#include <string_view>
#include <sched.h>
#include <sys/stat.h>
#include <vector>

#include "firmware/app/controller_log_record.hpp"
#include "firmware/app/flight_controller.hpp"
#include "firmware/app/spsc_ring.hpp"
#include "firmware/app/stm32f405/arming.hpp"
#include "firmware/guidance/helix_trajectory.hpp"
#include "firmware/protocol/raw_command.hpp"
#include "firmware/protocol/transfer_id.hpp"
#include "firmware/app/linux/controller_log_writer.hpp"
#include "firmware/app/linux/state_input.hpp"
#include "firmware/app/linux/state_link.hpp"
#include "hal/linux/batch_scheduling.hpp"
#include "hal/linux/command_line.hpp"
#include "hal/linux/monotonic_clock.hpp"
#include "hal/linux/socketcan_bus.hpp"
#include "hal/linux/timerfd_tick.hpp"

namespace {

using fc::app::ArmingState;
using fc::app::ArmingStateMachine;
using fc::hal::linux_host::LinuxMonotonicClock;
using fc::hal::linux_host::SocketCanBus;
using fc::app::linux_node::StateFormat;
using fc::app::linux_node::StateInput;
using fc::app::linux_node::StateSource;
using fc::protocol::CanAnyFrame;
using fc::protocol::CanFrame;

constexpr std::uint32_t kLockstepSliceUs = 5'000;      // idle check while waiting for a sample
constexpr std::uint64_t kIdleExitUs = 3'000'000;       // no state this long after having had one: exit
constexpr std::uint64_t kStartupExitUs = 30'000'000;   // never any state: give up
constexpr std::uint32_t kPeriodUs = 1000;
// 1024 records = 5.1 s of the 200 Hz position loop: the run loop drains every tick, so
// the ring fills only when the writer stalls that long.
constexpr std::size_t kControllerLogCapacity = 1024;
constexpr const char* kControllerLogName = "controller_log.csv";

struct Options : fc::hal::linux_host::SilNodeOptions {
  bool use_double = false;
  bool flight_config = false;  ///< --config flight: FlightControllerConfig::flight()
  StateFormat state_format = StateFormat::kFd;
  std::uint32_t transfer_id_timeout_us = 16'000;
  StateSource state_source = StateSource::kTruth;  ///< estimator: estimator_state_source.hpp
  double estimator_latency_ms = 5.0;
};

void usage() {
  std::puts("usage: fc_node [--interface vcan0] [--mode lockstep|realtime] [--duration S]\n"
            "               [--precision float|double] [--state-format fd|classic]\n"
            "               [--transfer-id-timeout-ms MS] [--config paper|flight] [--out DIR]\n"
            "               [--state-source truth|estimator] [--estimator-latency-ms MS]");
}

bool parse(int argc, char** argv, Options& o) {
  using fc::hal::linux_host::to_long;
  long ms = 0;
  const bool ok = fc::hal::linux_host::parse_sil_node_command_line(argc, argv, usage, o, [&](std::string_view name,
                                                                                              std::string_view v) {
    if (name == "--precision") {
      if (v != "float" && v != "double") return false;
      o.use_double = v == "double";
    } else if (name == "--state-format") {
      if (v != "fd" && v != "classic") return false;
      o.state_format = v == "fd" ? StateFormat::kFd : StateFormat::kClassic;
    } else if (name == "--config") {
      if (v != "paper" && v != "flight") return false;
      o.flight_config = v == "flight";
    } else if (name == "--state-source") {
      if (v != "truth" && v != "estimator") return false;
      o.state_source = v == "truth" ? StateSource::kTruth : StateSource::kEstimator;
    } else if (name == "--estimator-latency-ms") {
      if (!to_long(v, 0, 32, ms)) return false;
      o.estimator_latency_ms = static_cast<double>(ms);
    } else if (name == "--transfer-id-timeout-ms") {
      if (!to_long(v, 1, 3'600'000, ms)) return false;
      o.transfer_id_timeout_us = static_cast<std::uint32_t>(ms) * 1000U;
    } else {
      return false;
    }
    return true;
  });
  return ok && o.duration_s > 0.0;
}

template <typename T>
bool all_finite(const fc::VehicleState<T>& s) {
  for (std::size_t i = 0; i < 3; ++i) {
    if (!std::isfinite(s.position_m[i]) || !std::isfinite(s.velocity_m_s[i]) || !std::isfinite(s.euler_rad[i]) ||
        !std::isfinite(s.body_rate_rad_s[i])) {
      return false;
    }
  }
  return true;
}

struct Percentiles {
  double p50 = 0, p99 = 0, max = 0;
};
Percentiles percentiles(std::vector<std::uint32_t>& v, std::size_t n) {
  Percentiles p;
  if (n == 0) return p;
  std::sort(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(n));
  p.p50 = v[n / 2];
  p.p99 = v[std::min(n - 1, (n * 99) / 100)];
  p.max = v[n - 1];
  return p;
}

template <typename T>
class FcNode {
 public:
  // Lockstep: the bus has no timing of its own (the plant is the time master, and in
  // user-mode Linux a sender can be descheduled between the frames of one sendmmsg), so
  // a classic transfer may stay open up to the arming state timeout; real time keeps the
  // protocol's 1 ms.
  explicit FcNode(const Options& o)
      : options_(o),
        link_(o.state_source, o.state_format,
              o.lockstep ? static_cast<std::uint32_t>(ArmingStateMachine::kStateTimeoutUs)
                         : fc::protocol::VehicleStateReceiverConfig{}.transfer_timeout_us,
              o.transfer_id_timeout_us, o.estimator_latency_ms) {}

  int run() {
    const auto filters = link_.filters();
    fc::hal::linux_host::SocketCanOptions so;
    so.interface_name = options_.interface_name.c_str();
    so.filters = filters.data();
    so.filter_count = link_.filter_count();
    so.fd_frames = link_.needs_fd_frames();
    if (!bus_.open(so)) {
      std::fprintf(stderr, "fc_node: %s: %s (%s)\n", options_.interface_name.c_str(), bus_.last_error(),
                   std::strerror(errno));
      return 1;
    }
    controller_ = std::make_unique<fc::FlightController<T>>();
    ::mkdir(options_.out_dir.c_str(), 0755);
    if (!log_writer_.open(options_.out_dir + "/" + kControllerLogName)) {
      std::fprintf(stderr, "fc_node: cannot write %s/%s (%s); flying without the controller log\n",
                   options_.out_dir.c_str(), kControllerLogName, std::strerror(errno));
      log_open_failed_ = true;
    }
    // The same configuration the in-process runner builds for this law and envelope.
    fc::FlightControllerConfig<T> config =
        options_.flight_config ? fc::FlightControllerConfig<T>::flight() : fc::FlightControllerConfig<T>::paper();
    config.position_law = fc::PositionLawKind::kPpcNdicHdo;
    config.set_decay_rates(fc::FlightControllerConfig<T>::kFeasibleDecayRates);
    if (controller_->configure(config) != fc::FlightController<T>::ConfigureResult::kOk || !link_.configured()) {
      std::fprintf(stderr, "fc_node: controller rejected its configuration\n");
      return 1;
    }
    flight_ticks_target_ = static_cast<std::uint64_t>(std::llround(options_.duration_s * 1000.0)) + 1U;
    const std::size_t capacity = static_cast<std::size_t>(flight_ticks_target_) + 600'000U;
    jitter_us_.assign(options_.lockstep ? 0U : capacity, 0U);
    read_proc_can_stats(proc_rx_start_);
    start_us_ = clock_.now_us();
    position_divider_ = static_cast<std::uint64_t>(config.position_divider);
    const int rc = options_.lockstep ? run_lockstep() : run_realtime();
    end_us_ = clock_.now_us();
    drain_log();
    log_writer_.close();
    read_proc_can_stats(proc_rx_end_);
    write_json();
    return rc;
  }

 private:
  // Records when the failsafe engaged, how old the state was then, and how old it was at
  // the check before: the firmware's rule is met when that earlier check still saw a
  // state within the timeout (the failsafe came at the first check past it); the rest of
  // the latency is how late the host woke the process (unbounded inside user-mode Linux).
  void note_arming_update(ArmingState previous, ArmingState now_state, std::uint64_t now_us, std::uint64_t state_us) {
    if (now_state == ArmingState::kFailsafe && previous == ArmingState::kArmed) {
      failsafe_at_us_ = now_us;
      failsafe_latency_us_ = now_us - state_us;
      failsafe_previous_check_age_us_ = last_arming_update_us_ > state_us ? last_arming_update_us_ - state_us : 0U;
    }
    if (now_state != previous) trace_transition(previous, now_state, now_us, state_us);
    last_arming_update_us_ = now_us;
  }

  // One flight-controller tick at time now_us (wall clock in real time, the sample clock in
  // lockstep) on the newest sample, whose time on the same clock is state_us.
  void tick(std::uint64_t now_us, std::uint64_t state_us, std::uint8_t command_transfer_id) {
    const fc::VehicleState<T>& s = link_.latest_state();
    const bool has_state = link_.has_state() && all_finite(s);
    const ArmingState previous = arming_.state();
    const ArmingState a = arming_.update(fc::app::ArmingInput{
        now_us, has_state, state_us,
        ArmingStateMachine::is_level(static_cast<float>(s.euler_rad[0]), static_cast<float>(s.euler_rad[1]))});
    note_arming_update(previous, a, now_us, state_us);
    fc::RotorCommand<float> command{};  // stop: 0 rad/s on every rotor
    if (a == ArmingState::kArmed) {
      if (!flying_) {
        controller_->reset();
        link_.on_flight_start();
        flight_tick_ = 0;
        flying_ = true;
        ++flights_started_;
        if (first_arm_us_ == 0) first_arm_us_ = clock_.now_us();
      }
      const T t = static_cast<T>(static_cast<double>(flight_tick_) * 0.001);
      const fc::RotorCommand<T> c = controller_->tick(s, helix_.sample(t));
      for (std::size_t i = 0; i < 4; ++i) command.rotor_speed_rad_s[i] = static_cast<float>(c.rotor_speed_rad_s[i]);
      if (flight_tick_ % position_divider_ == 0) {
        // The state this tick used is the link's newest valid sample (in lockstep also
        // when this tick answers an invalid one).
        log_ring_.push(fc::make_controller_log_record(controller_->status(), link_.latest_sample_time_us(),
                                                      static_cast<std::uint32_t>(flight_tick_), c));
      }
      ++flight_tick_;
      ++armed_ticks_;
    } else {
      flying_ = false;
      ++stop_commands_;
    }
    last_command_ = command;
    send_command(command, command_transfer_id);
    ++ticks_;
  }

  // The ring's consumer: between ticks, never inside one.
  void drain_log() { fc::app::linux_node::drain_controller_log(log_ring_, log_writer_, log_scratch_); }

  void send_command(const fc::RotorCommand<float>& command, std::uint8_t transfer_id) {
    fc::protocol::RawCommandEncodeFlags flags;
    const CanFrame frame =
        fc::protocol::encode_raw_command(command, scaling_, transfer_id, fc::protocol::kFlightControllerNodeId, &flags);
    encode_nan_ += flags.nan_count;
    encode_clamped_ += flags.clamped_count;
    if (!bus_.try_send(frame)) ++commands_not_sent_;
  }

  static const char* arming_name(ArmingState a) {
    return a == ArmingState::kArmed ? "armed" : a == ArmingState::kFailsafe ? "failsafe" : "disarmed";
  }
  // Arming transitions (rare): recorded for the JSON, printed to stderr with FC_NODE_TRACE=1.
  void trace_transition(ArmingState from, ArmingState to, std::uint64_t now_us, std::uint64_t state_us) {
    const std::uint64_t wall_us = clock_.now_us();
    if (transitions_count_ < transitions_.size()) transitions_[transitions_count_++] = Transition{from, to, wall_us};
    if (trace_) {
      std::fprintf(stderr, "fc_node: %s -> %s at %.3f s (state age %.3f ms, tick %llu)\n", arming_name(from),
                   arming_name(to), static_cast<double>(wall_us - start_us_) * 1e-6,
                   static_cast<double>(static_cast<std::int64_t>(now_us - state_us)) * 1e-3,
                   static_cast<unsigned long long>(ticks_));
    }
  }

  // Feeds n frames; true when a valid sample completed. A sample rejected only for an
  // invalid value is remembered in invalid_sample_* (lockstep still ticks on it).
  bool feed(std::size_t n) {
    bool completed = false;
    for (std::size_t i = 0; i < n; ++i) {
      if (link_.accept(frames_[i], timestamps_[i])) {
        completed = true;
        have_invalid_sample_ = false;
      } else if (link_.latest_invalid_sample(invalid_sample_us_, invalid_sample_transfer_id_)) {
        have_invalid_sample_ = true;
      }
    }
    return completed;
  }

  // Lockstep, before ticking on a valid sample: if the plant's clock moved on by more than
  // a tick since the last one (it ran ticks without us), judge that gap by the firmware's
  // rule, as a real-time controller would have judged it tick by tick.
  void check_sample_gap(std::uint64_t sample_us) {
    const fc::VehicleState<T>& s = link_.latest_state();
    const ArmingState previous = arming_.state();
    const ArmingState a = arming_.update(fc::app::ArmingInput{
        sample_us, true, last_valid_sample_us_,
        ArmingStateMachine::is_level(static_cast<float>(s.euler_rad[0]), static_cast<float>(s.euler_rad[1]))});
    note_arming_update(previous, a, sample_us, last_valid_sample_us_);
    if (a != ArmingState::kArmed) flying_ = false;
  }

  int run_lockstep() {
    std::uint64_t last_state_wall_us = 0;
    bool ticked_any = false;
    std::uint64_t ticked_sample_us = 0;  // the plant's sample time of our last tick
    while (flight_tick_ < flight_ticks_target_) {
      drain_log();
      have_invalid_sample_ = false;
      const std::size_t n = bus_.receive_batch_wait(frames_.data(), timestamps_.data(), frames_.size(), kLockstepSliceUs);
      const bool valid = n > 0 && feed(n);
      if (valid || have_invalid_sample_) {
        const std::uint64_t sample_us = valid ? link_.latest_sample_time_us() : invalid_sample_us_;
        const std::uint8_t transfer_id = valid ? link_.latest_transfer_id() : invalid_sample_transfer_id_;
        last_state_wall_us = timestamps_[n - 1];
        if (first_state_us_ == 0) first_state_us_ = last_state_wall_us;
        if (ticked_any && sample_us == ticked_sample_us) {
          // The plant sent this sample again (its wait for our command timed out): answer
          // the new transfer ID with the command already computed for it.
          send_command(last_command_, transfer_id);
          ++repeated_answers_;
          continue;
        }
        if (valid) {
          if (ticked_any && sample_us - ticked_sample_us > kPeriodUs) check_sample_gap(sample_us);
          last_valid_sample_us_ = sample_us;
        } else {
          ++invalid_sample_ticks_;  // a sensor fault: tick on the last good sample, which ages
        }
        tick(sample_us, last_valid_sample_us_, transfer_id);
        ticked_any = true;
        ticked_sample_us = sample_us;
        ++lockstep_ticks_;
        continue;
      }
      // No sample: frames that completed nothing, or a wait slice without frames.
      ++wait_slices_without_state_;
      const std::uint64_t now = n > 0 ? timestamps_[n - 1] : clock_.now_us();
      if (last_state_wall_us != 0 && now - last_state_wall_us > kIdleExitUs) {
        std::fprintf(stderr, "fc_node: no state for %.1f s, stopping\n", static_cast<double>(now - last_state_wall_us) * 1e-6);
        send_command(fc::RotorCommand<float>{}, own_transfer_id_);
        ended_by_ = "state-timeout";
        return flight_tick_ > 0 ? 0 : 1;
      }
      if (last_state_wall_us == 0 && now - start_us_ > kStartupExitUs) {
        ended_by_ = "no-state-at-start";
        return 1;
      }
    }
    ended_by_ = "duration";
    return 0;
  }

  int run_realtime() {
    fc::hal::linux_host::TimerfdTick timer;
    if (!timer.start(kPeriodUs)) {
      std::fprintf(stderr, "fc_node: timerfd failed\n");
      return 1;
    }
    const std::uint64_t t0 = clock_.now_us();
    std::uint64_t last_state_us = 0;
    while (flight_tick_ < flight_ticks_target_) {
      if (timer.wait() == 0) return 1;
      const std::uint64_t now = clock_.now_us();
      const std::uint64_t expected = t0 + timer.tick_count() * kPeriodUs;
      const std::uint64_t late = now > expected ? now - expected : 0U;
      if (jitter_count_ < jitter_us_.size()) jitter_us_[jitter_count_++] = static_cast<std::uint32_t>(std::min<std::uint64_t>(late, 0xFFFFFFFFU));
      for (;;) {
        const std::size_t n = bus_.receive_batch(frames_.data(), timestamps_.data(), frames_.size());
        if (n > 0) feed(n);
        if (n < frames_.size()) break;
      }
      if (link_.has_state()) last_state_us = link_.latest_receive_time_us();
      if (first_state_us_ == 0 && last_state_us != 0) first_state_us_ = last_state_us;
      tick(now, link_.latest_receive_time_us(), own_transfer_id_);
      own_transfer_id_ = fc::protocol::next_transfer_id(own_transfer_id_);
      const std::uint64_t done = clock_.now_us();
      if (done > expected + kPeriodUs) ++deadline_misses_;
      drain_log();  // after the deadline check: the log's I/O is not the tick's work
      if (last_state_us != 0 && now > last_state_us + kIdleExitUs) {
        ended_by_ = "state-timeout";
        missed_expirations_ = timer.missed();
        timer_syscalls_ = timer.syscalls();
        return flight_tick_ > 0 ? 0 : 1;
      }
      if (last_state_us == 0 && now - t0 > kStartupExitUs) {
        ended_by_ = "no-state-at-start";
        return 1;
      }
    }
    missed_expirations_ = timer.missed();
    timer_syscalls_ = timer.syscalls();
    ended_by_ = "duration";
    return 0;
  }

  static void read_proc_can_stats(long long& rx) {
    rx = -1;
    std::FILE* f = std::fopen("/proc/net/can/stats", "r");
    if (f == nullptr) return;
    char line[256];
    while (std::fgets(line, sizeof line, f) != nullptr) {
      long long v = 0;
      if (std::sscanf(line, " %lld received frames", &v) == 1 && std::strstr(line, "received frames (") != nullptr) {
        rx = v;
        break;
      }
    }
    std::fclose(f);
  }

  void write_json() {
    ::mkdir(options_.out_dir.c_str(), 0755);
    const std::string path = options_.out_dir + "/fc_node.json";
    std::FILE* f = std::fopen(path.c_str(), "w");
    if (f == nullptr) {
      std::fprintf(stderr, "fc_node: cannot write %s\n", path.c_str());
      return;
    }
    const auto& b = bus_.counters();
    const auto& ac = arming_.counters();
    const std::uint64_t clock_reads = LinuxMonotonicClock::reads();
    const std::uint64_t syscalls = b.syscalls + clock_reads + timer_syscalls_;
    const double ticks = static_cast<double>(std::max<std::uint64_t>(ticks_, 1));
    std::fprintf(f, "{\"node\": \"fc_node\", \"mode\": \"%s\", \"precision\": \"%s\", \"interface\": \"%s\",\n",
                 options_.lockstep ? "lockstep" : "realtime", options_.use_double ? "double" : "float",
                 options_.interface_name.c_str());
    std::fprintf(f, " \"controller\": \"ppc-ndic-hdo\", \"config\": \"%s\", \"envelope\": \"feasible\", \"duration_s\": %.3f, \"ended_by\": \"%s\",\n",
                 options_.flight_config ? "flight" : "paper",
                 options_.duration_s, ended_by_);
    std::fprintf(f, " \"ticks\": %llu, \"armed_ticks\": %llu, \"flight_ticks\": %llu, \"stop_commands\": %llu,"
                 " \"lockstep_invalid_sample_ticks\": %llu, \"flights_started\": %u,\n",
                 static_cast<unsigned long long>(ticks_), static_cast<unsigned long long>(armed_ticks_),
                 static_cast<unsigned long long>(flight_tick_), static_cast<unsigned long long>(stop_commands_),
                 static_cast<unsigned long long>(invalid_sample_ticks_), flights_started_);
    const char* final_state = arming_name(arming_.state());
    std::fprintf(f, " \"arming\": {\"final_state\": \"%s\", \"arms\": %u, \"failsafes\": %u, \"rearms\": %u, \"invalid_updates\": %u,"
                 " \"arm_after_s\": %.3f, \"state_timeout_s\": %.3f, \"failsafe_command\": [0, 0, 0, 0],"
                 " \"failsafe_latency_ms\": %s%.3f%s, \"failsafe_previous_check_age_ms\": %.3f,"
                 " \"first_arm_after_start_s\": %.3f},\n",
                 final_state, ac.arms, ac.failsafes, ac.rearms, ac.invalid_updates,
                 static_cast<double>(ArmingStateMachine::kArmAfterUs) * 1e-6,
                 static_cast<double>(ArmingStateMachine::kStateTimeoutUs) * 1e-6, "",
                 failsafe_at_us_ != 0 ? static_cast<double>(failsafe_latency_us_) * 1e-3 : -1.0, "",
                 failsafe_at_us_ != 0 ? static_cast<double>(failsafe_previous_check_age_us_) * 1e-3 : -1.0,
                 first_arm_us_ != 0 ? static_cast<double>(first_arm_us_ - start_us_) * 1e-6 : -1.0);
    std::fprintf(f, " \"state_format\": \"%s\", \"frames_tx\": %llu, \"frames_rx\": %llu, \"frames_rejected\": %u,"
                 " \"state_transfers_accepted\": %u, \"repeated_samples\": %u, \"repeated_samples_answered\": %llu,\n ",
                 fc::app::linux_node::state_format_name(link_.format()), static_cast<unsigned long long>(b.frames_tx),
                 static_cast<unsigned long long>(b.frames_rx), link_.rejected(), link_.accepted(),
                 link_.repeated_samples(), static_cast<unsigned long long>(repeated_answers_));
    link_.write_rejected_json(f);
    std::fprintf(f, ",\n");
    std::fprintf(f, " \"bus\": {\"syscalls\": %llu, \"error_frames\": %llu, \"tx_would_block\": %llu, \"tx_errors\": %llu,"
                 " \"rx_errors\": %llu, \"rx_kernel_drops\": %llu, \"rx_fd_dropped\": %llu, \"tx_invalid\": %llu,"
                 " \"rtr_frames\": %llu, \"wait_timeouts\": %llu,"
                 " \"state\": %u, \"commands_not_sent\": %llu, \"encode_nan\": %llu, \"encode_clamped\": %llu,"
                 " \"can_core_rx_frames\": %lld, \"kernel_filtered_frames_estimate\": %lld},\n",
                 static_cast<unsigned long long>(b.syscalls), static_cast<unsigned long long>(b.error_frames),
                 static_cast<unsigned long long>(b.tx_would_block), static_cast<unsigned long long>(b.tx_errors),
                 static_cast<unsigned long long>(b.rx_errors), static_cast<unsigned long long>(b.rx_kernel_drops),
                 static_cast<unsigned long long>(b.rx_fd_dropped), static_cast<unsigned long long>(b.tx_invalid),
                 static_cast<unsigned long long>(b.rtr_frames), static_cast<unsigned long long>(b.wait_timeouts),
                 static_cast<unsigned>(bus_.state()), static_cast<unsigned long long>(commands_not_sent_),
                 static_cast<unsigned long long>(encode_nan_), static_cast<unsigned long long>(encode_clamped_),
                 proc_rx_end_ >= 0 && proc_rx_start_ >= 0 ? proc_rx_end_ - proc_rx_start_ : -1LL,
                 proc_rx_end_ >= 0 && proc_rx_start_ >= 0
                     ? proc_rx_end_ - proc_rx_start_ - static_cast<long long>(b.frames_rx) - static_cast<long long>(b.frames_tx)
                     : -1LL);
    std::fprintf(f, " \"syscalls\": %llu, \"clock_reads\": %llu, \"syscalls_per_tick\": %.3f, \"wait_slices_without_state\": %llu,\n",
                 static_cast<unsigned long long>(syscalls), static_cast<unsigned long long>(clock_reads),
                 static_cast<double>(syscalls) / ticks, static_cast<unsigned long long>(wait_slices_without_state_));
    std::fprintf(f, " \"arming_transitions\": [");
    for (std::size_t i = 0; i < transitions_count_; ++i) {
      std::fprintf(f, "%s{\"from\": \"%s\", \"to\": \"%s\", \"at_s\": %.4f}", i ? ", " : "", arming_name(transitions_[i].from),
                   arming_name(transitions_[i].to), static_cast<double>(transitions_[i].at_us - start_us_) * 1e-6);
    }
    // A sample queued before the node read its start time counts as 0 s.
    std::fprintf(f, "],\n \"first_state_after_start_s\": %.3f, \"transfer_id_timeout_us\": %u,\n",
                 first_state_us_ != 0 ? static_cast<double>(first_state_us_ > start_us_ ? first_state_us_ - start_us_ : 0U) * 1e-6
                                      : -1.0,
                 options_.transfer_id_timeout_us);
    std::fprintf(f, " \"controller_log\": {\"file\": %s%s%s, \"open_failed\": %s, \"records\": %llu, \"dropped\": %u,"
                 " \"write_errors\": %llu, \"ring_capacity\": %zu, \"every_ticks\": %llu},\n",
                 log_open_failed_ ? "" : "\"", log_open_failed_ ? "null" : kControllerLogName, log_open_failed_ ? "" : "\"",
                 log_open_failed_ ? "true" : "false", static_cast<unsigned long long>(log_writer_.records_written()),
                 log_ring_.dropped(), static_cast<unsigned long long>(log_writer_.write_errors()),
                 log_ring_.capacity(), static_cast<unsigned long long>(position_divider_));
    std::fprintf(f, " \"wall_s\": %.3f", static_cast<double>(end_us_ - start_us_) * 1e-6);
    if (!options_.lockstep) {
      const Percentiles p = percentiles(jitter_us_, jitter_count_);
      std::fprintf(f, ",\n \"jitter_us\": {\"p50\": %.0f, \"p99\": %.0f, \"max\": %.0f, \"samples\": %zu},"
                   " \"missed_expirations\": %llu, \"deadline_misses\": %llu",
                   p.p50, p.p99, p.max, jitter_count_, static_cast<unsigned long long>(missed_expirations_),
                   static_cast<unsigned long long>(deadline_misses_));
    }
    std::fprintf(f, "}\n");
    std::fclose(f);
  }

  Options options_;
  SocketCanBus bus_;
  LinuxMonotonicClock clock_;
  std::unique_ptr<fc::FlightController<T>> controller_;
  std::uint64_t position_divider_ = 5;
  fc::SpscRing<fc::ControllerLogRecord<T>, kControllerLogCapacity> log_ring_{};
  fc::ControllerLogRecord<T> log_scratch_{};
  fc::app::linux_node::ControllerLogWriter log_writer_;
  bool log_open_failed_ = false;
  StateInput<T> link_;
  fc::RotorCommand<float> last_command_{};
  ArmingStateMachine arming_{};
  const fc::HelixTrajectory<T> helix_{};
  const fc::protocol::RawCommandScaling scaling_{};
  std::array<CanAnyFrame, SocketCanBus::kMaxBatch> frames_{};
  std::array<std::uint64_t, SocketCanBus::kMaxBatch> timestamps_{};
  std::vector<std::uint32_t> jitter_us_;
  std::size_t jitter_count_ = 0;

  std::uint64_t flight_ticks_target_ = 0;
  std::uint64_t flight_tick_ = 0;
  bool flying_ = false;
  std::uint32_t flights_started_ = 0;
  std::uint8_t own_transfer_id_ = 0;
  std::uint64_t ticks_ = 0, armed_ticks_ = 0, stop_commands_ = 0;
  std::uint64_t lockstep_ticks_ = 0, wait_slices_without_state_ = 0, repeated_answers_ = 0, invalid_sample_ticks_ = 0;
  std::uint64_t last_valid_sample_us_ = 0;
  bool have_invalid_sample_ = false;
  std::uint64_t invalid_sample_us_ = 0;
  std::uint8_t invalid_sample_transfer_id_ = 0;
  std::uint64_t commands_not_sent_ = 0, encode_nan_ = 0, encode_clamped_ = 0;
  std::uint64_t start_us_ = 0, end_us_ = 0, first_arm_us_ = 0, first_state_us_ = 0;
  std::uint64_t failsafe_at_us_ = 0, failsafe_latency_us_ = 0;
  std::uint64_t failsafe_previous_check_age_us_ = 0, last_arming_update_us_ = 0;
  std::uint64_t missed_expirations_ = 0, deadline_misses_ = 0, timer_syscalls_ = 0;
  long long proc_rx_start_ = -1, proc_rx_end_ = -1;
  const char* ended_by_ = "running";
  struct Transition {
    ArmingState from, to;
    std::uint64_t at_us;
  };
  std::array<Transition, 16> transitions_{};
  std::size_t transitions_count_ = 0;
  const bool trace_ = std::getenv("FC_NODE_TRACE") != nullptr;
};


}  // namespace

int main(int argc, char** argv) {
  Options o;
  if (!parse(argc, argv, o)) {
    usage();
    return 2;
  }
  if (o.lockstep && !fc::hal::linux_host::use_batch_scheduling()) std::perror("fc_node: SCHED_BATCH");
  if (o.use_double) return std::make_unique<FcNode<double>>(o)->run();
  return std::make_unique<FcNode<float>>(o)->run();
}
