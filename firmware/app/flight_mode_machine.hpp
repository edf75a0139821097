// The flight mode machine: which mode the vehicle is in, what the rotors get, and which
// reference the flight controller tracks, decided once per 1 kHz tick from explicit inputs
// (the time, the newest state and its age, the ground-station link's age, the boot health and
// one command). Platform-free: no HAL, no clock of its own, no heap, no exceptions, fixed size,
// so host tests drive it tick by tick. Diagram and transition table: firmware/app/README.md;
// the failsafe descent and the authority check: docs/flight-modes.md.
//
// One tick (update()):
//   1. kill: from every mode to disarmed, rotors stopped on this very tick (never refused);
//   2. the stated conditions (state lost, link lost or back, timeouts, arrival, touchdown);
//   3. the command, accepted only where the table allows it, otherwise refused with a reason
//      (CommandResult, counted per reason; arm refusals also per pre-arm reason);
//   4. the output for the mode now.
// Never a silent re-arm: the only way out of disarmed is an accepted arm command.
// Bad input: a non-finite or implausible state is "no state"; a time that runs backwards
// counts as no time elapsed; a command kind outside the enum is refused (kUnknownCommand).
// Cost: bounded, one reference sample and at most kMaxWaypoints comparisons per tick; a
// go-to or reference command also builds a reference (a few hundred flops, on that tick only).
#pragma once

#include <array>
#include <cstdint>
#include <type_traits>

#include "firmware/app/braking_offset.hpp"
#include "firmware/app/failsafe_descent.hpp"
#include "firmware/app/flight_controller.hpp"
#include "firmware/app/flight_mode.hpp"
#include "firmware/app/flight_mode_config.hpp"
#include "firmware/app/pose_loss_descent.hpp"
#include "firmware/app/trajectory_admission.hpp"
#include "firmware/guidance/reference_trajectory.hpp"
#include "firmware/interfaces/vehicle_io.hpp"

namespace fc::app {

namespace mode_detail {
/// A valid configuration's time (> 0, finite) in whole microseconds, rounded.
template <typename T>
std::uint64_t s_to_us(T seconds) {
  if constexpr (math::kIsFixed<T>) {
    // Q31.32 has no conversion to an integer type: the integer part of the rounded value
    // (non-negative for a valid time) is the raw value shifted by the fraction bits.
    return static_cast<std::uint64_t>(math::floor(seconds * T(1e6) + T(0.5)).raw()) >> T::kFractionBits;
  } else if constexpr (std::is_same_v<T, float>) {
    // The same truncation as a float -> uint64 conversion, without it: on the Cortex-M4F that
    // conversion is libgcc's __aeabi_f2ulz, which works in soft double (about 2.4 kB of
    // double routines in the flight image). Above 2^32 the split is exact: both halves are
    // multiples of the value's ulp (>= 2^9) below 2^32, representable in 24 bits.
    const float v = seconds * 1e6F + 0.5F;
    constexpr float kTwo32 = 4294967296.0F;
    if (v < kTwo32) return static_cast<std::uint32_t>(v);
    const float high = math::floor(v / kTwo32);
    return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(high)) << 32U) |
           static_cast<std::uint32_t>(v - high * kTwo32);
  } else {
    return static_cast<std::uint64_t>(seconds * T(1e6) + T(0.5));
  }
}
}  // namespace mode_detail

/// Boot and system health for the pre-arm checks. The defaults refuse: a caller that does not
/// report its health cannot arm.
struct HealthInputs {
  bool fault_record_unread = true;            ///< a recorded fault (of any earlier run) not yet acknowledged
  bool crystal_running = false;               ///< the system clock runs from the crystal (HSE)
  bool watchdog_reset_unacknowledged = true;  ///< a watchdog reset since the last acknowledge
  bool parameters_valid = false;              ///< the flight parameters configured
  bool escs_reporting = false;                ///< every ESC reported within its timeout
  bool esc_errors_steady = false;             ///< no ESC's error count rose lately (esc_health_monitor.hpp)
};

template <typename T>
struct FlightModeInputs {
  std::uint64_t now_us = 0;
  bool has_state = false;            ///< a state sample was received (ever)
  std::uint64_t state_time_us = 0;   ///< when the newest was received
  VehicleState<T> state{};
  bool has_link = false;             ///< a ground-station message was received (ever)
  std::uint64_t link_time_us = 0;    ///< when the newest was received
  HealthInputs health{};
  FlightCommand<T> command{};
  /// How long the state's position and velocity have been the IMU's dead reckoning: an
  /// estimator's time since it last accepted a position fix. 0 for a source that measures the
  /// whole state (the truth over CAN). Beyond pose_loss_timeout_s: the pose-loss descent.
  std::uint64_t position_dead_reckoned_us = 0;
};

template <typename T>
struct FlightModeOutput {
  FlightMode mode = FlightMode::kDisarmed;
  RotorDrive drive = RotorDrive::kStopped;
  PositionReference<T> reference{};  ///< what the controller tracks (kClosedLoop only)
  RotorCommand<T> rotor_command{};   ///< the rotor speeds for kStopped, kIdle and kOpenLoop
  AttitudeSetpoint<T> attitude_setpoint{};  ///< kAttitudeHeld: roll, pitch and lift to fly
  T yaw_reference_rad = T(0);               ///< kAttitudeHeld: the yaw to hold
  bool start_flight = false;         ///< reset the controller before this tick's closed-loop run
  /// An acknowledge-faults command was accepted this tick: the platform clears what its boot
  /// found (the fault record, the watchdog resets), and reports HealthInputs clear from now on.
  bool acknowledge_boot_faults = false;
  CommandResult command_result = CommandResult::kNoCommand;
};

struct FlightModeCounters {
  std::array<std::uint32_t, kCommandResultCount> command_results{};  ///< every command, by result
  std::array<std::uint32_t, kCommandResultCount> arm_refusals{};     ///< arm commands refused, by reason
  std::array<std::uint32_t, kAutoTransitionCount> auto_transitions{};
  std::array<std::uint32_t, kFlightModeCount> mode_entries{};
  std::uint32_t kills = 0;
  std::uint32_t arms = 0;
  std::uint32_t boot_fault_acknowledges = 0;  ///< acknowledge-faults commands accepted
  std::uint32_t time_reversals = 0;  ///< ticks whose now_us was before the mode's start (taken as no time elapsed)
};

template <typename T>
class FlightModeMachine {
 public:
  using ReferenceParams = typename ReferenceTrajectory<T>::Params;

  /// False (nothing changes) for an invalid configuration; the machine then stays disarmed
  /// and refuses arming with kParametersInvalid. `reference_shapes`: the helix, lemniscate and
  /// waypoint shapes a start-reference command flies (kind and start point are set per command).
  bool configure(const FlightModeConfig<T>& config, const ReferenceParams& reference_shapes) {
    if (!configure(config)) return false;
    shapes_ = reference_shapes;
    return true;
  }
  /// The same with the guidance's default shapes.
  bool configure(const FlightModeConfig<T>& config) {
    if (!config.valid()) return false;
    config_ = config;
    state_timeout_us_ = mode_detail::s_to_us(config.state_timeout_s);
    link_timeout_us_ = mode_detail::s_to_us(config.link_timeout_s);
    pose_loss_timeout_us_ = mode_detail::s_to_us(config.pose_loss_timeout_s);
    configured_ = true;
    return true;
  }

  /// One tick: decide(), then output_after().
  FlightModeOutput<T> update(const FlightModeInputs<T>& in) { return output_after(in, decide(in)); }
  /// The tick's transitions alone (the conditions', then the command's), and the command's answer.
  CommandResult decide(const FlightModeInputs<T>& in);
  /// The tick's output after decide() on the same inputs: the drive and the reference now.
  /// Apart so that the flight image can time the reference's sample apart from the decision
  /// (firmware/app/stm32f405/flight_loops.cpp); every tick calls both, in this order.
  FlightModeOutput<T> output_after(const FlightModeInputs<T>& in, CommandResult decided);

  FlightMode mode() const { return mode_; }
  const FlightModeCounters& counters() const { return counters_; }
  const FlightModeConfig<T>& config() const { return config_; }
  /// The pre-arm checks alone (what an arm command would answer now), for status reports.
  CommandResult pre_arm_check(const FlightModeInputs<T>& in) const;
  /// The hover point (meaningful in hover and failsafe-hold).
  const Vec3<T>& hover_point_m() const { return hover_point_m_; }

 private:
  struct Facts {
    bool state_ok = false;  ///< fresh and plausible
    bool state_fresh = false;
    bool link_ok = false;
    bool position_ok = false;  ///< measured, or dead-reckoned no longer than pose_loss_timeout_s
  };

  Facts facts(const FlightModeInputs<T>& in) const;
  T seconds_since(std::uint64_t since_us, std::uint64_t now_us) const;
  void enter(FlightMode mode, std::uint64_t now_us);
  void auto_transition(AutoTransition cause, FlightMode to, std::uint64_t now_us);
  void apply_conditions(const FlightModeInputs<T>& in, const Facts& f);
  CommandResult apply_command(const FlightModeInputs<T>& in);
  CommandResult start_segment(const Vec3<T>& from_m, const Vec3<T>& to_m, T yaw_rad);
  void start_hover(const Vec3<T>& point_m, T yaw_rad);
  void start_land(const Vec3<T>& from_m, T yaw_rad);
  PositionReference<T> land_reference(T elapsed_s) const;
  /// Starts the smooth stop of the last closed-loop reference (braking_offset.hpp) and
  /// returns the point it stops at.
  Vec3<T> begin_brake(std::uint64_t now_us);
  /// `base` with the running stop added (base + s(t) - D, its velocity and acceleration).
  PositionReference<T> with_brake(PositionReference<T> base, std::uint64_t now_us) const;
  bool settled_at_hover(const VehicleState<T>& s) const;
  bool touchdown_now(const VehicleState<T>& s, const PositionReference<T>& ref) const;
  FlightModeOutput<T> output(const FlightModeInputs<T>& in);

  FlightModeConfig<T> config_{};
  ReferenceParams shapes_{};
  bool configured_ = false;
  std::uint64_t state_timeout_us_ = 0;  ///< ages are compared in whole microseconds (inclusive)
  std::uint64_t link_timeout_us_ = 0;
  std::uint64_t pose_loss_timeout_us_ = 0;

  FlightMode mode_ = FlightMode::kDisarmed;
  std::uint64_t mode_since_us_ = 0;
  Vec3<T> ground_point_m_ = Vec3<T>::Zero();  ///< where the vehicle armed
  T ground_yaw_rad_ = T(0);
  Vec3<T> hover_point_m_ = Vec3<T>::Zero();
  T hover_yaw_rad_ = T(0);
  ReferenceTrajectory<T> reference_{};   ///< the takeoff or go-to segment, or the guidance reference
  // Scratch of a go-to, takeoff or start-reference command (its parameters and the reference
  // being admitted): members, not locals, so that the command's tick stays within the flight
  // image's interrupt stack (firmware/app/stm32f405/README.md "Stack"). Meaningless between ticks.
  ReferenceParams params_scratch_{};
  ReferenceTrajectory<T> candidate_scratch_{};
  bool reference_has_end_ = false;       ///< a segment path: hover when it ends
  Vec3<T> land_start_m_ = Vec3<T>::Zero();
  T land_yaw_rad_ = T(0);
  PositionReference<T> last_reference_{};  ///< the last closed-loop reference output
  bool touchdown_holding_ = false;
  std::uint64_t touchdown_since_us_ = 0;
  bool recovery_holding_ = false;
  bool descent_attitude_held_ = false;  ///< failsafe-descent entered on pose loss, the IMU still flying it
  PoseLossDescent<T> pose_loss_descent_{};
  std::uint64_t last_update_us_ = 0;
  std::uint64_t recovery_since_us_ = 0;
  bool start_flight_pending_ = false;
  bool braking_ = false;  ///< hover, failsafe-hold or land is still stopping the previous reference
  BrakingOffset<T> brake_{};
  std::uint64_t brake_since_us_ = 0;
  FlightModeCounters counters_{};
};

}  // namespace fc::app

#include "firmware/app/flight_mode_machine_impl.hpp"
