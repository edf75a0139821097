// The flight controller: both loops of the paper and their schedule, in one object of
// fixed size that the in-process experiment, the SIL node and the microcontroller image
// drive unchanged.
//
// tick() is the 1 kHz schedule used by the SIL and the emulated target: on every
// `position_divider`-th tick (the first included) position_tick() runs first, then
// attitude_tick(). The flight image calls the two loops from two interrupts instead (the
// position loop at the lower priority, requested by the 1 kHz one and run after it, so the
// new setpoint flies from the next tick: tick_position_deferred() is that order on one
// thread, for the SIL and the in-process runs that fly the image's schedule); they share nothing but the attitude setpoint,
// handed over lock-free (LatestValue), and each keeps its own clock from the 1 kHz tick
// index it is given. Position loop:
//   observer estimate -> position law (BNDIC / NDIC+ESO / NDIC+HDO / PPC+NDIC+HDO)
//   -> thrust-vector inversion with tilt and thrust limits -> observer propagation
//      with the LIMITED acceleration.
// Then the attitude loop:
//   command filter on (phi_E, theta_E, psi_E) -> attitude error and f_A
//   -> HOSM correction with this tick's error (or BNDIC's differentiator) -> Eq. (28)
//   -> mixer (Eq. 1 inverse, clamped); the torque the clamped rotors really produce is
//   what the HOSM predicts with on the next tick.
// No heap, no exceptions, no I/O: every state is a member of fixed size.
// Bad input: a non-finite state sample is rejected by the loop that receives it (counted
// per loop); the attitude loop then repeats its previous command, the position loop keeps
// the previous setpoint, and neither advances its state (the next run integrates over
// the time that really elapsed).
#pragma once

#include <cstdint>

#include "firmware/app/flight_controller_config.hpp"
#include "firmware/app/latest_value.hpp"
#include "firmware/control/attitude/attitude_command_filter.hpp"
#include "firmware/control/attitude/attitude_kinematics.hpp"
#include "firmware/control/attitude/ndi_attitude_law.hpp"
#include "firmware/control/position/composite_ndi_position_law.hpp"
#include "firmware/control/position/ppc_position_law.hpp"
#include "firmware/control/rotor_mixer.hpp"
#include "firmware/control/thrust_vector_inversion.hpp"
#include "firmware/estimation/extended_state_observer.hpp"
#include "firmware/estimation/filtered_differentiator.hpp"
#include "firmware/estimation/harmonic_disturbance_observer.hpp"
#include "firmware/estimation/higher_order_sliding_mode_observer.hpp"
#include "firmware/guidance/position_reference.hpp"
#include "firmware/interfaces/vehicle_io.hpp"

namespace fc {

/// What the position loop hands the attitude loop.
template <typename T>
struct AttitudeSetpoint {
  T roll_rad = T(0);
  T pitch_rad = T(0);
  T lift_N = T(0);
};

/// When a position tick's new setpoint reaches the attitude loop.
enum class LoopSchedule : std::uint8_t {
  kPositionFirst,     ///< tick(): on the same tick (the paper's experiment, the SIL by default)
  kPositionDeferred,  ///< tick_position_deferred(): from the next tick, as the flight image's interrupts run
};

/// The mean acceleration the rotors' lift gave the vehicle along its measured attitude over
/// one position period (gravity included), handed from the attitude loop to the position
/// loop's observers (PositionObserverFeed::kMeasuredThrust).
template <typename T>
struct ThrustAccelerationWindow {
  Vec3<T> mean_accel_m_s2 = Vec3<T>::Zero();
  std::uint64_t end_tick = 0;  ///< the window covers ticks [end_tick - divider + 1, end_tick]
  bool valid = false;
};

/// The velocity gate of the position loop's jump gates as the 1 kHz side's velocity mean needs
/// it: a sample is within it when each axis is within `bound_m_s` of the last accepted velocity.
template <typename T>
struct VelocityGate {
  Vec3<T> accepted_velocity_m_s = Vec3<T>::Zero();
  T bound_m_s = T(0);  ///< max_velocity_jump_m_s widened by the periods since the last acceptance
  bool armed = false;  ///< false: the gate is off or has accepted nothing yet (everything passes)
};

/// Fields are written by exactly one loop each (marked), so the two interrupts of the
/// flight image never write the same word.
template <typename T>
struct FlightControllerStatus {
  std::uint64_t tick_count = 0;  ///< tick(): 1 kHz ticks so far
  T time_s = T(0);               ///< attitude loop: time of its last run
  // --- written by the position loop
  Vec3<T> envelope_m = Vec3<T>::Zero();
  /// m times the disturbance estimate of the position law's kind, after this tick's observer
  /// update: the HDO's advanced by hdo_feedforward_lead_s (zero lead: the plain estimate), or
  /// the ESO's [N].
  Vec3<T> disturbance_force_estimate_N = Vec3<T>::Zero();
  Vec3<T> requested_accel_m_s2 = Vec3<T>::Zero();    ///< a_u before the limits.
  Vec3<T> achieved_accel_m_s2 = Vec3<T>::Zero();     ///< a_u after the limits.
  T lift_N = T(0);
  std::uint32_t tilt_limited_count = 0;     ///< position ticks with the tilt limit active.
  std::uint32_t thrust_limited_count = 0;   ///< position ticks with a lift limit active.
  std::uint32_t envelope_clamp_count = 0;   ///< PPC axis-ticks outside the transform's domain.
  std::uint32_t rejected_position_samples = 0;  ///< non-finite or implausible state or reference.
  std::uint32_t position_component_rejections = 0;  ///< non-finite values stopped inside HDO/ESO/inversion.
  std::uint32_t implausible_position_samples = 0;  ///< finite samples refused by the jump gates.
  // --- written by the attitude loop (the 1 kHz side)
  std::uint32_t velocity_samples_left_out_of_mean = 0;  ///< samples beyond the velocity gate, kept out of the period's mean (the position tick's own included).
  Vec3<T> attitude_disturbance_estimate_rad_s2 = Vec3<T>::Zero();
  Vec3<T> attitude_reference_rad = Vec3<T>::Zero();  ///< (phi_E, theta_E, psi_E) before the filter.
  Vec3<T> attitude_command_rad = Vec3<T>::Zero();    ///< after the command filter.
  std::uint32_t mixer_saturation_count = 0; ///< attitude ticks with a rotor clamped.
  std::uint32_t pitch_floor_count = 0;      ///< ticks with |theta| beyond 80 deg.
  std::uint32_t rejected_attitude_samples = 0;  ///< non-finite or implausible attitude, rates or yaw reference.
  std::uint32_t observer_resets = 0;  ///< attitude ticks on which the HOSM's own state was not finite.
  std::uint32_t attitude_component_rejections = 0;  ///< non-finite values stopped inside HOSM/mixer/differentiator.
  std::uint32_t tilt_over_limit_count = 0;  ///< attitude ticks with the MEASURED tilt beyond the tilt limit.
};

template <typename T>
class FlightController {
 public:
  enum class ConfigureResult { kOk, kBadObserver, kBadLimits, kBadMixer, kBadEnvelope, kBadSchedule, kBadGain };

  ConfigureResult configure(const FlightControllerConfig<T>& config);
  void reset();

  /// One 1 kHz tick: the measured state now, the reference sampled at the same instant.
  RotorCommand<T> tick(const VehicleState<T>& state, const PositionReference<T>& reference);
  /// The same tick in the flight image's order (LoopSchedule::kPositionDeferred): the
  /// attitude loop on the setpoint it has, then, on a position tick, the position loop on
  /// the same inputs tick() gives it; its setpoint flies from the next tick, one tick later
  /// than tick()'s. What the image's two interrupts do when the deferred run finishes before
  /// the next 1 kHz tick (a run still busy when the next position run is due is counted,
  /// position_overruns; one that ends later than the next tick but within the period is not).
  RotorCommand<T> tick_position_deferred(const VehicleState<T>& state, const PositionReference<T>& reference);

  /// The 200 Hz position loop, run for 1 kHz tick index `tick`; publishes the setpoint.
  void position_tick(std::uint64_t tick, const VehicleState<T>& state, const PositionReference<T>& reference);
  /// The 1 kHz side's share of the position loop's input; call it on every closed-loop tick
  /// before any position_tick() of that tick. With config average_velocity_over_position_period
  /// it adds the sample's velocity to the period's mean and, on a position tick
  /// (`position_state` not null, holding a copy of `state`), puts the period's mean velocity
  /// into *position_state and starts the next period; a sample left out of the mean leaves
  /// *position_state as it came, so the loop's own checks reject and count it. Without the
  /// mean it does nothing. tick() calls it; the two-interrupt image calls it in its 1 kHz
  /// interrupt and hands *position_state to the position loop with the reference.
  void prepare_position_state(const VehicleState<T>& state, VehicleState<T>* position_state);
  /// The 1 kHz attitude loop, run for tick index `tick` with the newest setpoint.
  RotorCommand<T> attitude_tick(std::uint64_t tick, const VehicleState<T>& state, T yaw_reference_rad);
  /// One 1 kHz tick of the attitude loop alone, on `setpoint` instead of the position loop's
  /// (the pose-loss descent, pose_loss_descent.hpp); advances tick()'s clock.
  RotorCommand<T> attitude_hold_tick(const VehicleState<T>& state, const AttitudeSetpoint<T>& setpoint,
                                     T yaw_reference_rad) {
    const std::uint64_t k = tick_count_++;
    status_.tick_count = tick_count_;
    return attitude_hold_tick(k, state, setpoint, yaw_reference_rad);
  }
  /// The same for the two-interrupt schedule, at its tick index `tick`. It publishes the
  /// setpoint itself: the caller guarantees that no position_tick() runs meanwhile (the
  /// setpoint's hand-off has one writer).
  RotorCommand<T> attitude_hold_tick(std::uint64_t tick, const VehicleState<T>& state,
                                     const AttitudeSetpoint<T>& setpoint, T yaw_reference_rad) {
    setpoint_.publish(setpoint);
    return attitude_tick(tick, state, yaw_reference_rad);
  }

  const FlightControllerStatus<T>& status() const { return status_; }
  const FlightControllerConfig<T>& config() const { return config_; }

 private:
  /// The body of tick() and tick_position_deferred(): `Schedule` says whether a position tick's
  /// position loop runs before or after the attitude loop. Forced inline, so each of the two
  /// stays the out-of-line function holding its whole tick, as before (tools/target roots its
  /// stack-usage and floating-point checks at tick()); a member template, so the class's
  /// explicit instantiations do not emit a third copy.
  template <LoopSchedule Schedule>
  [[gnu::always_inline]] inline RotorCommand<T> scheduled_tick(const VehicleState<T>& state,
                                                               const PositionReference<T>& reference);
  Vec3<T> position_disturbance_accel() const;

  FlightControllerConfig<T> config_{};
  HarmonicDisturbanceObserver<T> hdo_{};
  ExtendedStateObserver<T> eso_{};
  CompositeNdiPositionLaw<T> ndi_law_{};
  PpcPositionLaw<T> ppc_law_{};
  ThrustVectorInversion<T> inversion_{};
  AttitudeCommandFilter<T> command_filter_{};
  HigherOrderSlidingModeObserver<T> hosm_{};
  FilteredDifferentiator<T> differentiator_{};
  NdiAttitudeLaw<T> attitude_law_{};
  RotorMixer<T> mixer_{};

  bool position_sample_plausible(const Vec3<T>& position, const Vec3<T>& velocity);
  /// What the velocity gate is now (position side), for velocity_within_gate() and for the
  /// 1 kHz side's copy.
  VelocityGate<T> current_velocity_gate() const;
  /// Adds a plausible sample's velocity to the period's mean; false if it was left out.
  bool accumulate_velocity(const VehicleState<T>& state);

  LatestValue<AttitudeSetpoint<T>> setpoint_{};
  /// The position loop owns the gate; the 1 kHz side's velocity mean reads this copy, which
  /// position_tick() publishes whenever the gate changes (the 1 kHz interrupt preempts it).
  /// In the image a position run that has not finished by the next 1 kHz tick leaves that tick
  /// on the previous period's gate: defined, not tick()'s bit for bit (a run is about 2.7 k of
  /// the 168 k instructions of 1 ms, docs/target.md).
  LatestValue<VelocityGate<T>> velocity_gate_{};
  // Flight configuration state (each unused by paper()).
  LatestValue<ThrustAccelerationWindow<T>> thrust_window_{};
  Vec3<T> thrust_accel_sum_{Vec3<T>::Zero()};
  int thrust_accel_samples_ = 0;
  Vec4<T> rotor_speed_estimate_{Vec4<T>::Zero()};
  bool has_rotor_speed_estimate_ = false;
  PositionObserverInput<T> pending_observer_input_{};  ///< measured at the last position tick
  std::uint64_t pending_observer_tick_ = 0;
  bool has_pending_observer_input_ = false;
  Vec3<T> gate_position_{Vec3<T>::Zero()};
  Vec3<T> gate_velocity_{Vec3<T>::Zero()};
  std::uint64_t gate_tick_ = 0;
  bool gate_armed_ = false;
  T cos_tilt_max_ = T(1);  ///< cos(tilt_max_rad), for the measured-tilt counter
  Vec3<T> fused_attitude_error_{Vec3<T>::Zero()};
  Vec3<T> velocity_sum_m_s_{Vec3<T>::Zero()};  ///< plausible velocity samples since the last position tick
  int velocity_samples_ = 0;
  bool has_fused_attitude_error_ = false;
  int gate_consecutive_rejections_ = 0;
  Vec3<T> hosm_known_accel_{Vec3<T>::Zero()};       ///< e_ddot's known part for the next HOSM step.
  Vec3<T> previous_vehicle_accel_{Vec3<T>::Zero()};  ///< W I^-1 tau + f_A of the last interval.
  bool has_previous_vehicle_accel_ = false;
  std::uint64_t last_attitude_tick_ = 0;  ///< tick index of the last attitude-loop run
  std::uint64_t last_position_tick_ = 0;  ///< tick index of the last position-loop run
  bool attitude_started_ = false;
  bool position_started_ = false;
  std::uint64_t tick_count_ = 0;  ///< tick()'s own 1 kHz counter
  RotorCommand<T> last_command_{};
  FlightControllerStatus<T> status_{};
};

}  // namespace fc

#include "firmware/app/flight_controller_impl.hpp"

// Compiled once in fc_core (core_instantiations.cpp; why: firmware/CMakeLists.txt).
#if defined(FC_EXTERN_CORE_INSTANTIATIONS)
namespace fc {
extern template class FlightController<float>;
extern template class FlightController<double>;
}  // namespace fc
#endif
