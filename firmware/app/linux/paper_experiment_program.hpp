// fc_node --flight paper-experiment: the paper's experiment exactly as fc_node flew it before
// the mode machine was wired in, so ./tools/sim reproduces the recorded table bit for bit.
//
// Arming (firmware/app/stm32f405/arming.hpp): disarmed -> armed after 0.5 s of valid state;
// armed -> failsafe when the newest valid state is older than 50 ms; while not armed the
// command is 0 rad/s on every rotor (the image's stop command). Every entry into armed starts
// a new flight: controller reset, flight time and the paper's helix restart at 0.
// Not a vehicle to fly: it arms itself. The commanded program (commanded_program.hpp) is.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>

#include "firmware/app/controller_log_record.hpp"
#include "firmware/app/flight_controller.hpp"
#include "firmware/app/linux/node_scalar.hpp"
#include "firmware/app/linux/state_input.hpp"
#include "firmware/app/spsc_ring.hpp"
#include "firmware/app/stm32f405/arming.hpp"
#include "firmware/guidance/helix_trajectory.hpp"
#include "hal/linux/monotonic_clock.hpp"

namespace fc::app::linux_node {

template <typename T>
bool all_finite(const VehicleState<T>& s) {
  for (std::size_t i = 0; i < 3; ++i) {
    if (!fc::math::is_finite(s.position_m[i]) || !fc::math::is_finite(s.velocity_m_s[i]) ||
        !fc::math::is_finite(s.euler_rad[i]) || !fc::math::is_finite(s.body_rate_rad_s[i])) {
      return false;
    }
  }
  return true;
}

template <typename T, std::size_t LogCapacity>
class PaperExperimentProgram {
 public:
  using LogRing = SpscRing<ControllerLogRecord<T>, LogCapacity>;

  bool configure(const FlightControllerConfig<T>& config) {
    position_divider_ = static_cast<std::uint64_t>(config.position_divider);
    return controller_.configure(config) == FlightController<T>::ConfigureResult::kOk;
  }
  /// --schedule: a position tick in tick()'s order or the flight image's.
  void set_schedule(LoopSchedule schedule) { schedule_ = schedule; }

  /// One 1 kHz tick at now_us on `in` (the newest valid sample and its time on the same clock).
  /// on_flight_start(VehicleState<T>&) is called when a flight starts on this tick, after
  /// arming judged `in` and before the controller runs: a state source that restarts with
  /// the flight (the estimator, state_source_selector.hpp) writes its restarted state there.
  template <typename OnFlightStart>
  RotorCommand<float> tick(std::uint64_t now_us, const StateInput<T>& in, LogRing& log, OnFlightStart&& on_flight_start) {
    VehicleState<T> s = in.state;
    const bool has_state = in.has_state && all_finite(s);
    const ArmingState previous = arming_.state();
    const ArmingState a = arming_.update(ArmingInput{
        now_us, has_state, in.time_us,
        ArmingStateMachine::is_level(node_scalar_to_float(s.euler_rad[0]), node_scalar_to_float(s.euler_rad[1])),
        ArmingStateMachine::is_still(node_scalar_to_float(s.velocity_m_s[0]), node_scalar_to_float(s.velocity_m_s[1]),
                                     node_scalar_to_float(s.velocity_m_s[2]))});
    note_arming_update(previous, a, now_us, in.time_us);
    RotorCommand<float> command{};  // stop: 0 rad/s on every rotor
    if (a == ArmingState::kArmed) {
      if (!flying_) {
        controller_.reset();
        on_flight_start(s);
        flight_tick_ = 0;
        flying_ = true;
        ++flights_started_;
        if (first_arm_wall_us_ == 0) first_arm_wall_us_ = clock_.now_us();
      }
      const T t = node_scalar_from_double<T>(static_cast<double>(flight_tick_) * 0.001);
      const RotorCommand<T> c = schedule_ == LoopSchedule::kPositionDeferred
                                    ? controller_.tick_position_deferred(s, helix_.sample(t))
                                    : controller_.tick(s, helix_.sample(t));
      for (std::size_t i = 0; i < 4; ++i) command.rotor_speed_rad_s[i] = node_scalar_to_float(c.rotor_speed_rad_s[i]);
      if (flight_tick_ % position_divider_ == 0) {
        // The state this tick used is the newest valid sample (in lockstep also when this
        // tick answers an invalid one).
        log.push(make_controller_log_record(controller_.status(), sample_time_us_,
                                            static_cast<std::uint32_t>(flight_tick_), c));
      }
      ++flight_tick_;
      ++armed_ticks_;
    } else {
      flying_ = false;
      ++stop_commands_;
    }
    return command;
  }

  /// The sample time of the state the next tick uses (for the controller log).
  void set_sample_time_us(std::uint64_t t) { sample_time_us_ = t; }

  /// Ticks flown in the current flight (the duration counts these).
  std::uint64_t flight_ticks() const { return flight_tick_; }
  std::uint64_t position_divider() const { return position_divider_; }

  /// fc_node.json's fields of this program (each line starts with " " and ends with ",\n").
  void write_json(std::FILE* f, std::uint64_t ticks, std::uint64_t invalid_sample_ticks, std::uint64_t start_wall_us) const {
    (void)std::fprintf(f, " \"ticks\": %llu, \"armed_ticks\": %llu, \"flight_ticks\": %llu, \"stop_commands\": %llu,"
                 " \"lockstep_invalid_sample_ticks\": %llu, \"flights_started\": %u,\n",
                 static_cast<unsigned long long>(ticks), static_cast<unsigned long long>(armed_ticks_),
                 static_cast<unsigned long long>(flight_tick_), static_cast<unsigned long long>(stop_commands_),
                 static_cast<unsigned long long>(invalid_sample_ticks), flights_started_);
    const ArmingCounters& ac = arming_.counters();
    (void)std::fprintf(f, " \"arming\": {\"final_state\": \"%s\", \"arms\": %u, \"failsafes\": %u, \"rearms\": %u, \"invalid_updates\": %u,"
                 " \"arm_after_s\": %.3f, \"state_timeout_s\": %.3f, \"failsafe_command\": [0, 0, 0, 0],"
                 " \"failsafe_latency_ms\": %.3f, \"failsafe_previous_check_age_ms\": %.3f,"
                 " \"first_arm_after_start_s\": %.3f},\n",
                 arming_name(arming_.state()), ac.arms, ac.failsafes, ac.rearms, ac.invalid_updates,
                 static_cast<double>(ArmingStateMachine::kArmAfterUs) * 1e-6,
                 static_cast<double>(ArmingStateMachine::kStateTimeoutUs) * 1e-6,
                 failsafe_at_us_ != 0 ? static_cast<double>(failsafe_latency_us_) * 1e-3 : -1.0,
                 failsafe_at_us_ != 0 ? static_cast<double>(failsafe_previous_check_age_us_) * 1e-3 : -1.0,
                 first_arm_wall_us_ != 0 ? static_cast<double>(first_arm_wall_us_ - start_wall_us) * 1e-6 : -1.0);
    (void)std::fprintf(f, " \"arming_transitions\": [");
    for (std::size_t i = 0; i < transitions_count_; ++i) {
      (void)std::fprintf(f, "%s{\"from\": \"%s\", \"to\": \"%s\", \"at_s\": %.4f}", i ? ", " : "", arming_name(transitions_[i].from),
                   arming_name(transitions_[i].to), static_cast<double>(transitions_[i].at_us - start_wall_us) * 1e-6);
    }
    (void)std::fprintf(f, "],\n");
  }

 private:
  static const char* arming_name(ArmingState a) {
    return a == ArmingState::kArmed ? "armed" : a == ArmingState::kFailsafe ? "failsafe" : "disarmed";
  }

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

  // Arming transitions (rare): recorded for the JSON, printed to stderr with FC_NODE_TRACE=1.
  void trace_transition(ArmingState from, ArmingState to, std::uint64_t now_us, std::uint64_t state_us) {
    const std::uint64_t wall_us = clock_.now_us();
    if (transitions_count_ < transitions_.size()) transitions_[transitions_count_++] = Transition{from, to, wall_us};
    if (trace_) {
      (void)std::fprintf(stderr, "fc_node: %s -> %s (state age %.3f ms)\n", arming_name(from), arming_name(to),
                   static_cast<double>(static_cast<std::int64_t>(now_us - state_us)) * 1e-3);
    }
  }

  fc::hal::linux_host::LinuxMonotonicClock clock_{};
  FlightController<T> controller_{};
  ArmingStateMachine arming_{};
  const HelixTrajectory<T> helix_{};
  std::uint64_t position_divider_ = 5;
  LoopSchedule schedule_ = LoopSchedule::kPositionFirst;
  std::uint64_t sample_time_us_ = 0;
  std::uint64_t flight_tick_ = 0;
  bool flying_ = false;
  std::uint32_t flights_started_ = 0;
  std::uint64_t armed_ticks_ = 0, stop_commands_ = 0;
  std::uint64_t first_arm_wall_us_ = 0;
  std::uint64_t failsafe_at_us_ = 0, failsafe_latency_us_ = 0;
  std::uint64_t failsafe_previous_check_age_us_ = 0, last_arming_update_us_ = 0;
  struct Transition {
    ArmingState from, to;
    std::uint64_t at_us;
  };
  std::array<Transition, 16> transitions_{};
  std::size_t transitions_count_ = 0;
  const bool trace_ = std::getenv("FC_NODE_TRACE") != nullptr;
};

}  // namespace fc::app::linux_node
