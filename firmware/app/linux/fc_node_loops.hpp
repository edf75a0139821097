// FcNode's start and its two run loops (included by fc_node.hpp).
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
//    engages after the state timeout of plant time, as in real time; a gap in the plant's
//    clock (ticks it ran without us) is judged the same way;
//  - without samples the clock stands still; after kIdleExitUs of wall time without one
//    the node sends the stop command and exits.
// Real time: a 1 kHz timerfd; each tick drains the socket and runs on the newest state on
// the wall clock (the failsafe engages the state timeout after the newest valid sample).
#pragma once

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <string>
#include <sys/stat.h>

#include "firmware/app/linux/proc_can_stats.hpp"
#include "firmware/app/linux/stdio_file.hpp"
#include "firmware/protocol/flight_command.hpp"
#include "hal/linux/timerfd_tick.hpp"

namespace fc::app::linux_node {

template <typename T>
int FcNode<T>::run() {
  // The state source's filters (the state, or the IMU and the pose), then the commanded
  // program's: FlightCommand, GetNodeInfo and RestartNode requests, the ESCs' esc.Status.
  std::array<fc::protocol::AcceptanceFilter,
             StateSourceSelector<WireScalar<T>>::kMaxFilters + 4 + NodeParameters<T>::kFilterCount>
      filters{};
  const auto state_filters = link_.filters();
  std::size_t filter_count = 0;
  for (std::size_t i = 0; i < link_.filter_count(); ++i) filters[filter_count++] = state_filters[i];
  if (commanded()) {  // the paper's experiment hears only the state
    filters[filter_count++] = fc::protocol::kFlightControllerCommandRxFilter;
    filters[filter_count++] =
        fc::protocol::service_filter(fc::protocol::kGetNodeInfoServiceId, true, fc::protocol::kFlightControllerNodeId);
    filters[filter_count++] =
        fc::protocol::service_filter(fc::protocol::kRestartNodeServiceId, true, fc::protocol::kFlightControllerNodeId);
    filters[filter_count++] = fc::protocol::kFlightControllerEscStatusRxFilter;
    if (params_.enabled()) {
      for (const auto& pf : NodeParameters<T>::filters()) filters[filter_count++] = pf;
    }
  }
  fc::hal::linux_host::SocketCanOptions so;
  so.interface_name = options_.interface_name.c_str();
  so.filters = filters.data();
  so.filter_count = filter_count;
  init_node_info();
  so.fd_frames = link_.needs_fd_frames();
  if (!bus_.open(so)) {
    (void)std::fprintf(stderr, "fc_node: %s: %s (%s)\n", options_.interface_name.c_str(), bus_.last_error(),
                 std::strerror(errno));
    return 1;
  }
  ::mkdir(options_.out_dir.c_str(), 0755);
  if (!log_writer_.open(options_.out_dir + "/" + kControllerLogName)) {
    (void)std::fprintf(stderr, "fc_node: cannot write %s/%s (%s); flying without the controller log\n",
                 options_.out_dir.c_str(), kControllerLogName, std::strerror(errno));
    log_open_failed_ = true;
  }
  if (commanded()) {
    if (mode_log_.open((options_.out_dir + "/" + kModeLogName).c_str(), "w") &&
        std::fputs(kModeLogHeader, mode_log_.get()) < 0) {
      ++mode_log_write_errors_;
    }
  }
  // The same configuration the in-process runner builds for this law and envelope.
  fc::FlightControllerConfig<T> config =
      options_.flight_config ? fc::FlightControllerConfig<T>::flight() : fc::FlightControllerConfig<T>::paper();
  config.position_law = fc::PositionLawKind::kPpcNdicHdo;
  config.set_decay_rates(fc::FlightControllerConfig<T>::kFeasibleDecayRates);
  // --param-store: the parameters' configuration (defaults: the flight configuration); an
  // invalid one is flown by nobody: the node runs and refuses to arm (parameters-invalid).
  bool configured = true;
  if (commanded()) commanded_.set_boot_faults(options_.boot_fault_record, options_.boot_watchdog_reset);
  const LoopSchedule schedule = options_.position_loop_deferred ? LoopSchedule::kPositionDeferred : LoopSchedule::kPositionFirst;
  commanded_.set_schedule(schedule);
  paper_.set_schedule(schedule);
  if (commanded() && params_.enabled()) {
    if (!NodeParameters<T>::kSupported) {
      (void)std::fprintf(stderr, "fc_node: --param-store needs a float or double controller\n");
      return 2;
    }
    params_.load();
    config = apply_parameters(ParameterApplyCause::kBoot);
  } else {
    configured = commanded() ? commanded_.configure(config) : paper_.configure(config);
  }
  boot_config_ = config;
  configured = configured && link_.configured();
  if (!configured) {
    (void)std::fprintf(stderr, "fc_node: the flight %s rejected its configuration\n", commanded() ? "application" : "controller");
    return 1;
  }
  flight_ticks_target_ = static_cast<std::uint64_t>(std::llround(options_.duration_s * 1000.0)) + (commanded() ? 0U : 1U);
  const std::size_t capacity = static_cast<std::size_t>(flight_ticks_target_) + 600'000U;
  jitter_us_.assign(options_.lockstep ? 0U : capacity, 0U);
  proc_rx_start_ = read_proc_can_received_frames();
  start_us_ = clock_.now_us();
  position_divider_ = static_cast<std::uint64_t>(config.position_divider);
  const int rc = options_.lockstep ? run_lockstep() : run_realtime();
  end_us_ = clock_.now_us();
  drain_logs();
  log_writer_.close();
  if (mode_log_.is_open() && !mode_log_.close()) ++mode_log_write_errors_;
  proc_rx_end_ = read_proc_can_received_frames();
  if (!write_json()) return 1;  // a run whose report is missing or cut short has not been measured
  return rc;
}

// GetNodeInfo's fields: the name, the software version and the commit it was configured
// from (FC_VCS_COMMIT, CMake), and as the unique ID the host's /etc/machine-id (128 bits).
template <typename T>
void FcNode<T>::init_node_info() {
  static constexpr char kName[] = "org.ppcfc.fc_node";
  for (std::size_t i = 0; i + 1 < sizeof kName; ++i) node_info_.name[i] = kName[i];
  node_info_.name_length = sizeof kName - 1;
  node_info_.software_major = 0;
  node_info_.software_minor = 1;
#ifdef FC_VCS_COMMIT
  node_info_.has_vcs_commit = true;
  node_info_.vcs_commit = static_cast<std::uint32_t>(FC_VCS_COMMIT);
#endif
  // machine-id(5): 32 lowercase hexadecimal digits and a newline.
  StdioFile f;
  char id[40] = {};
  if (!f.open("/etc/machine-id", "r") || std::fgets(id, sizeof id, f.get()) == nullptr) return;
  const auto hex = [](char c) {
    return c >= '0' && c <= '9' ? c - '0' : c >= 'a' && c <= 'f' ? c - 'a' + 10 : c >= 'A' && c <= 'F' ? c - 'A' + 10 : -1;
  };
  for (std::size_t i = 0; i < 16; ++i) {
    const int high = hex(id[2 * i]), low = hex(id[2 * i + 1]);
    if (high < 0 || low < 0) break;
    node_info_.unique_id[i] = static_cast<std::uint8_t>(high * 16 + low);
  }
}

template <typename T>
int FcNode<T>::run_lockstep() {
  std::uint64_t last_state_wall_us = 0;
  while (!duration_reached()) {
    drain_logs();
    have_invalid_sample_ = false;
    const std::size_t n = bus_.receive_batch_wait(frames_.data(), timestamps_.data(), frames_.size(), kLockstepSliceUs);
    const bool valid = n > 0 && feed(n);
    if (valid || have_invalid_sample_) {
      // The sample's time on the tick clock: the plant's sample time, or, after a sample
      // time behind our last tick (a restarted plant), placed after it (a new source).
      const bool ticked_any = sample_clock_.ticked_any();
      const std::uint64_t ticked_sample_us = sample_clock_.last_tick_us();
      const LockstepSampleClock::Placed placed =
          sample_clock_.place(valid ? link_.latest_sample_time_us() : invalid_sample_us_);
      const std::uint64_t sample_us = placed.tick_us;
      const std::uint8_t transfer_id = valid ? link_.latest_transfer_id() : invalid_sample_transfer_id_;
      last_state_wall_us = timestamps_[n - 1];
      if (first_state_us_ == 0) first_state_us_ = last_state_wall_us;
      if (placed.new_source) {
        // The old source's state is lost on this tick (each program's state-loss rule:
        // paper-experiment fails safe, the commanded program leaves a flying mode for the
        // failsafe descent); the new source's state counts from its first valid sample on.
        // Its sample sits one period after the last tick: no gap to tick through.
        source_state_lost_ = true;
      } else if (ticked_any && sample_us == ticked_sample_us) {
        // The plant sent this sample again (its wait for our command timed out): answer
        // the new transfer ID with the command already computed for it.
        send_command(last_command_, transfer_id);
        ++repeated_answers_;
        continue;
      } else if (ticked_any && sample_us > ticked_sample_us + kPeriodUs) {
        // A gap before this sample (valid or not: an invalid one ticks too) is ticked through
        // first, on the state held so far, so the state-age rule sees every millisecond.
        tick_through_sample_gap(ticked_sample_us, sample_us);
      }
      if (valid) {
        last_valid_sample_us_ = sample_us;
      } else {
        ++invalid_sample_ticks_;  // a sensor fault: tick on the last good sample, which ages
      }
      tick(sample_us, last_valid_sample_us_, transfer_id);
      answer_node_info(sample_us);
      if (valid) source_state_lost_ = false;
      sample_clock_.ticked(sample_us);
      ++lockstep_ticks_;
      continue;
    }
    // No sample: frames that completed nothing (or commands), or a wait slice without frames.
    answer_without_state();
    answer_node_info(last_tick_us_);
    ++wait_slices_without_state_;
    const std::uint64_t now = n > 0 ? timestamps_[n - 1] : clock_.now_us();
    if (last_state_wall_us != 0 && now - last_state_wall_us > kIdleExitUs) {
      (void)std::fprintf(stderr, "fc_node: no state for %.1f s, stopping\n", static_cast<double>(now - last_state_wall_us) * 1e-6);
      send_command(fc::RotorCommand<float>{}, own_transfer_id_);
      ended_by_ = "state-timeout";
      return ticks_flown() > 0 ? 0 : 1;
    }
    if (last_state_wall_us == 0 && now - start_us_ > kStartupExitUs) {
      ended_by_ = "no-state-at-start";
      return 1;
    }
  }
  ended_by_ = "duration";
  return 0;
}

template <typename T>
int FcNode<T>::run_realtime() {
  fc::hal::linux_host::TimerfdTick timer;
  if (!timer.start(kPeriodUs)) {
    (void)std::fprintf(stderr, "fc_node: timerfd failed\n");
    return 1;
  }
  const std::uint64_t t0 = clock_.now_us();
  std::uint64_t last_state_us = 0;
  while (!duration_reached()) {
    if (timer.wait() == 0) return 1;
    const std::uint64_t now = clock_.now_us();
    const std::uint64_t expected = t0 + timer.tick_count() * kPeriodUs;
    const std::uint64_t late = now > expected ? now - expected : 0U;
    if (jitter_count_ < jitter_us_.size()) {
      jitter_us_[jitter_count_++] = static_cast<std::uint32_t>(std::min<std::uint64_t>(late, 0xFFFFFFFFU));
    }
    for (;;) {
      const std::size_t n = bus_.receive_batch(frames_.data(), timestamps_.data(), frames_.size());
      if (n > 0) feed(n);
      if (n < frames_.size()) break;
    }
    if (link_.has_state()) last_state_us = link_.latest_receive_time_us();
    if (first_state_us_ == 0 && last_state_us != 0) first_state_us_ = last_state_us;
    tick(now, link_.latest_receive_time_us(), own_transfer_id_);
    answer_node_info(now);
    own_transfer_id_ = fc::protocol::next_transfer_id(own_transfer_id_);
    const std::uint64_t done = clock_.now_us();
    if (done > expected + kPeriodUs) ++deadline_misses_;
    drain_logs();  // after the deadline check: the log's I/O is not the tick's work
    if (last_state_us != 0 && now > last_state_us + kIdleExitUs) {
      ended_by_ = "state-timeout";
      missed_expirations_ = timer.missed();
      timer_syscalls_ = timer.syscalls();
      return ticks_flown() > 0 ? 0 : 1;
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

}  // namespace fc::app::linux_node
