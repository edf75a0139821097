// fc_node.json, written once after the run (included by fc_node.hpp). The program's own
// fields come from the program (paper_experiment_program.hpp / commanded_program.hpp).
#pragma once

#include <algorithm>
#include <cstdio>
#include <string>
#include <sys/stat.h>
#include <vector>

#include "firmware/app/linux/stdio_file.hpp"

namespace fc::app::linux_node {

struct Percentiles {
  double p50 = 0, p99 = 0, max = 0;
};

inline Percentiles percentiles(std::vector<std::uint32_t>& v, std::size_t n) {
  Percentiles p;
  if (n == 0) return p;
  std::sort(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(n));
  p.p50 = v[n / 2];
  p.p99 = v[std::min(n - 1, (n * 99) / 100)];
  p.max = v[n - 1];
  return p;
}

template <typename T>
bool FcNode<T>::write_json() {
  using fc::hal::linux_host::LinuxMonotonicClock;
  ::mkdir(options_.out_dir.c_str(), 0755);
  const std::string path = options_.out_dir + "/fc_node.json";
  StdioFile file;
  if (!file.open(path.c_str(), "w")) {
    (void)std::fprintf(stderr, "fc_node: cannot write %s\n", path.c_str());
    return false;
  }
  // The writes are checked once, by close() (the stream's error indicator; stdio_file.hpp).
  std::FILE* const f = file.get();
  const auto& b = bus_.counters();
  const std::uint64_t clock_reads = LinuxMonotonicClock::reads();
  const std::uint64_t syscalls = b.syscalls + clock_reads + timer_syscalls_;
  const double ticks = static_cast<double>(std::max<std::uint64_t>(ticks_, 1));
  (void)std::fprintf(f, "{\"node\": \"fc_node\", \"mode\": \"%s\", \"precision\": \"%s\", \"interface\": \"%s\",\n",
               options_.lockstep ? "lockstep" : "realtime",
               options_.use_fixed ? "fixed" : (options_.use_double ? "double" : "float"),
               options_.interface_name.c_str());
  (void)std::fprintf(f, " \"flight\": \"%s\", \"controller\": \"ppc-ndic-hdo\", \"config\": \"%s\", \"envelope\": \"feasible\","
               " \"schedule\": \"%s\", \"duration_s\": %.3f, \"ended_by\": \"%s\",\n",
               flight_program_name(options_.program),
               !options_.param_store.empty() ? "parameters" : (options_.flight_config ? "flight" : "paper"),
               options_.position_loop_deferred ? "position-deferred" : "position-first", options_.duration_s, ended_by_);
  if (commanded()) {
    commanded_.write_json(f);
    (void)std::fprintf(f, " \"get_node_info\": {\"requests\": %llu, \"responses\": %llu},\n",
                 static_cast<unsigned long long>(info_requests_), static_cast<unsigned long long>(info_responses_));
    const RestartNodeCounters& rc = restart_service_.counters();
    (void)std::fprintf(f, " \"restart_node\": {\"restart\": \"in-process\", \"accepted\": %u, \"refused_armed\": %u,"
                 " \"refused_bad_magic\": %u, \"unknown_source\": %u, \"malformed\": %u, \"responses_not_sent\": %llu,"
                 " \"restarts\": %u},\n",
                 rc.accepted, rc.refused_armed, rc.refused_bad_magic, rc.unknown_source, rc.malformed,
                 static_cast<unsigned long long>(restart_responses_not_sent_), commanded_.restarts());
    if (params_.enabled()) {
      params_.write_json(f, options_.param_store, commanded_.controller_config(), commanded_.mode_config());
    }
    (void)std::fprintf(f, " \"node_status\": {\"sent\": %llu, \"not_sent\": %llu, \"period_s\": 1.0},"
                 " \"lockstep_invalid_sample_ticks\": %llu,\n",
                 static_cast<unsigned long long>(node_status_sent_), static_cast<unsigned long long>(node_status_not_sent_),
                 static_cast<unsigned long long>(invalid_sample_ticks_));
    (void)std::fprintf(f, " \"arming_status\": {\"sent\": %llu, \"not_sent\": %llu, \"periodic\": %u, \"on_change\": %u,"
                 " \"period_s\": %.1f},\n",
                 static_cast<unsigned long long>(arming_status_sent_), static_cast<unsigned long long>(arming_status_not_sent_),
                 static_cast<unsigned>(arming_schedule_.periodic_sends()), static_cast<unsigned>(arming_schedule_.change_sends()),
                 static_cast<double>(kArmingStatusPeriodUs) * 1e-6);
  } else {
    paper_.write_json(f, ticks_, invalid_sample_ticks_, start_us_);
  }
  (void)std::fprintf(f, " \"state_format\": \"%s\", \"frames_tx\": %llu, \"frames_rx\": %llu, \"frames_rejected\": %u,"
               " \"state_transfers_accepted\": %u, \"repeated_samples\": %u, \"repeated_samples_answered\": %llu,"
               " \"lockstep_gap_ticks_without_sample\": %llu, \"sample_clock_new_sources\": %u,\n ",
               state_format_name(link_.format()), static_cast<unsigned long long>(b.frames_tx),
               static_cast<unsigned long long>(b.frames_rx), link_.rejected(), link_.accepted(), link_.repeated_samples(),
               static_cast<unsigned long long>(repeated_answers_), static_cast<unsigned long long>(gap_ticks_without_sample_),
               sample_clock_.new_sources());
  link_.write_rejected_json(f);
  (void)std::fprintf(f, ",\n");
  (void)std::fprintf(f, " \"bus\": {\"syscalls\": %llu, \"error_frames\": %llu, \"tx_would_block\": %llu, \"tx_errors\": %llu,"
               " \"tx_network_down\": %llu, \"network_down_reports\": %llu, \"rx_errors\": %llu, \"rx_kernel_drops\": %llu, \"rx_fd_dropped\": %llu, \"tx_invalid\": %llu,"
               " \"rtr_frames\": %llu, \"wait_timeouts\": %llu,"
               " \"state\": %u, \"commands_not_sent\": %llu, \"encode_nan\": %llu, \"encode_clamped\": %llu,"
               " \"can_core_rx_frames\": %lld, \"kernel_filtered_frames_estimate\": %lld},\n",
               static_cast<unsigned long long>(b.syscalls), static_cast<unsigned long long>(b.error_frames),
               static_cast<unsigned long long>(b.tx_would_block), static_cast<unsigned long long>(b.tx_errors),
               static_cast<unsigned long long>(b.tx_network_down), static_cast<unsigned long long>(b.network_down_reports),
               static_cast<unsigned long long>(b.rx_errors), static_cast<unsigned long long>(b.rx_kernel_drops),
               static_cast<unsigned long long>(b.rx_fd_dropped), static_cast<unsigned long long>(b.tx_invalid),
               static_cast<unsigned long long>(b.rtr_frames), static_cast<unsigned long long>(b.wait_timeouts),
               static_cast<unsigned>(bus_.state()), static_cast<unsigned long long>(commands_not_sent_),
               static_cast<unsigned long long>(encode_nan_), static_cast<unsigned long long>(encode_clamped_),
               proc_rx_end_ >= 0 && proc_rx_start_ >= 0 ? proc_rx_end_ - proc_rx_start_ : -1LL,
               proc_rx_end_ >= 0 && proc_rx_start_ >= 0
                   ? proc_rx_end_ - proc_rx_start_ - static_cast<long long>(b.frames_rx) - static_cast<long long>(b.frames_tx)
                   : -1LL);
  (void)std::fprintf(f, " \"syscalls\": %llu, \"clock_reads\": %llu, \"syscalls_per_tick\": %.3f, \"wait_slices_without_state\": %llu,\n",
               static_cast<unsigned long long>(syscalls), static_cast<unsigned long long>(clock_reads),
               static_cast<double>(syscalls) / ticks, static_cast<unsigned long long>(wait_slices_without_state_));
  // A sample queued before the node read its start time counts as 0 s.
  (void)std::fprintf(f, " \"first_state_after_start_s\": %.3f, \"transfer_id_timeout_us\": %u,\n",
               first_state_us_ != 0 ? static_cast<double>(first_state_us_ > start_us_ ? first_state_us_ - start_us_ : 0U) * 1e-6
                                    : -1.0,
               options_.transfer_id_timeout_us);
  (void)std::fprintf(f, " \"controller_log\": {\"file\": %s%s%s, \"open_failed\": %s, \"records\": %llu, \"dropped\": %u,"
               " \"write_errors\": %llu, \"ring_capacity\": %zu, \"every_ticks\": %llu},\n",
               log_open_failed_ ? "" : "\"", log_open_failed_ ? "null" : kControllerLogName, log_open_failed_ ? "" : "\"",
               log_open_failed_ ? "true" : "false", static_cast<unsigned long long>(log_writer_.records_written()),
               log_ring_.dropped(), static_cast<unsigned long long>(log_writer_.write_errors()), log_ring_.capacity(),
               static_cast<unsigned long long>(position_divider_));
  // Every saturation of the Q31.32 scalar in this process (the controller and the boundary's
  // conversions of the received state); absent for float and double, which have none.
  if constexpr (fc::math::kIsFixed<T>) {
    (void)std::fprintf(f, " \"fixed_overflow_count\": %u,\n", fc::math::fixed_overflow_count());
  }
  (void)std::fprintf(f, " \"wall_s\": %.3f", static_cast<double>(end_us_ - start_us_) * 1e-6);
  if (!options_.lockstep) {
    const Percentiles p = percentiles(jitter_us_, jitter_count_);
    (void)std::fprintf(f, ",\n \"jitter_us\": {\"p50\": %.0f, \"p99\": %.0f, \"max\": %.0f, \"samples\": %zu},"
                 " \"missed_expirations\": %llu, \"deadline_misses\": %llu",
                 p.p50, p.p99, p.max, jitter_count_, static_cast<unsigned long long>(missed_expirations_),
                 static_cast<unsigned long long>(deadline_misses_));
  }
  (void)std::fprintf(f, "}\n");
  if (!file.close()) {
    (void)std::fprintf(stderr, "fc_node: writing %s failed\n", path.c_str());
    return false;
  }
  return true;
}

}  // namespace fc::app::linux_node
