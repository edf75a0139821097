// Everything a FlightController is configured with, and the paper's values for it.
// Gains, observer poles, envelope parameters and the ESO's gains are those of the
// paper's tables and pole-placement paragraph; the constants the paper does not give
// are named in docs/derivation.md ("Constants not in the paper").
#pragma once

#include <array>
#include <string_view>

#include "firmware/control/attitude/attitude_command_filter.hpp"
#include "firmware/control/position/ppc_position_law.hpp"
#include "firmware/control/prescribed_performance.hpp"
#include "firmware/estimation/higher_order_sliding_mode_observer.hpp"
#include "firmware/math/linear_algebra.hpp"
#include "firmware/model/vehicle_model.hpp"

namespace fc {

enum class PositionLawKind { kBndic, kNdicEso, kNdicHdo, kPpcNdicHdo };

inline constexpr std::array<PositionLawKind, 4> kAllPositionLaws = {
    PositionLawKind::kBndic, PositionLawKind::kNdicEso, PositionLawKind::kNdicHdo, PositionLawKind::kPpcNdicHdo};

constexpr std::string_view position_law_name(PositionLawKind kind) {
  switch (kind) {
    case PositionLawKind::kBndic: return "bndic";
    case PositionLawKind::kNdicEso: return "ndic-eso";
    case PositionLawKind::kNdicHdo: return "ndic-hdo";
    case PositionLawKind::kPpcNdicHdo: return "ppc-ndic-hdo";
  }
  return "unknown";
}

/// What the position observers are told the vehicle's acceleration was.
enum class PositionObserverFeed {
  kSetpoint,        ///< the limited acceleration the position loop asked for (the paper's reading)
  kMeasuredThrust,  ///< the lift the (lagged, clipped) rotors produce along the measured attitude
  /// the lift the clipped rotors produce along the attitude the command filter asks for:
  /// the position observers no longer see the attitude loop's lag (docs/derivation.md 21.7)
  kCommandedAttitude,
};

/// Where the attitude law takes the attitude-error rate from.
enum class AttitudeRateSource {
  kObserver,  ///< the HOSM's e_dot_hat from the differentiated Euler angles (the paper)
  kGyro,      ///< W(Theta) Omega_measured - Theta_dot_cmd: the measured body rates
};

template <typename T>
struct FlightControllerConfig {
  PositionLawKind position_law = PositionLawKind::kPpcNdicHdo;
  VehicleModel<T> vehicle = VehicleModel<T>::paper_nominal();

  // Position loop: k_d = 2 q_C, k_p = q_C^2 with q_C = 2 rad/s (paper).
  Vec3<T> position_k_p_1_s2 = Vec3<T>::Constant(T(4));
  Vec3<T> position_k_d_1_s = Vec3<T>::Constant(T(4));
  // Attitude loop: k_A1 = 2 q, k_A2 = q^2 with q = 6 rad/s (paper).
  Vec3<T> attitude_k_rate_1_s = Vec3<T>::Constant(T(12));
  Vec3<T> attitude_k_angle_1_s2 = Vec3<T>::Constant(T(36));

  // HDO: triple pole p_O = 10 rad/s at the disturbance frequency 0.3 pi rad/s (paper).
  T hdo_pole_rad_s = T(10);
  Vec3<T> hdo_frequency_rad_s = Vec3<T>::Constant(T(0.3) * math::kPi<T>);
  // ESO of the NDIC+ESO baseline (paper): l_p1 = 20, l_p2 = 100.
  T eso_l1_1_s = T(20);
  T eso_l2_1_s2 = T(100);
  // HOSM: L_Ao = (600, 650, 100) (paper).
  Vec3<T> hosm_lipschitz_rad_s3 = Vec3<T>(T(600), T(650), T(100));
  HosmDiscretisation hosm_discretisation = HosmDiscretisation::kImplicitEuler;

  // Envelope: rho_0 = (3.5, 3, 2.5) m, rho_inf = 0.01 m, h = (0.6, 0.6, 1) 1/s (paper).
  std::array<PerformanceEnvelopeAxis<T>, 3> envelope = {
      PerformanceEnvelopeAxis<T>{T(3.5), T(0.01), T(0.6)}, PerformanceEnvelopeAxis<T>{T(3), T(0.01), T(0.6)},
      PerformanceEnvelopeAxis<T>{T(2.5), T(0.01), T(1)}};

  // Limits the paper does not have (docs/derivation.md).
  T tilt_max_rad = T(45) * math::kPi<T> / T(180);
  T lift_min_over_weight = T(0.25);
  T lift_max_over_weight = T(2.5);

  typename AttitudeCommandFilter<T>::Params command_filter{};
  T bndic_differentiator_time_constant_s = T(0.005);

  // Schedule: attitude loop at 1 kHz, position loop on every 5th attitude tick (200 Hz).
  T attitude_period_s = T(0.001);
  int position_divider = 5;

  // --- The flight configuration's additions (docs/derivation.md section 21); each default
  // is the paper's behaviour, so paper() flies exactly as before.
  PpcLawForm ppc_form = PpcLawForm::kPaper;
  T ppc_barrier_lambda_max = T(0.866);
  /// > 0: the barrier gain follows the error low-passed with this time constant (21.8).
  T ppc_barrier_error_time_constant_s = T(0);
  PositionObserverFeed position_observer_feed = PositionObserverFeed::kSetpoint;
  AttitudeRateSource attitude_rate_source = AttitudeRateSource::kObserver;
  bool hdo_constant_mode = false;
  /// > 0: the attitude error the HOSM and the law see is a complementary blend of the
  /// measured angles (low-passed with this time constant) and the integrated gyro rate error
  /// (high-passed), so angle noise does not reach D_hat twice differentiated (section 21.5).
  T attitude_error_fusion_time_constant_s = T(0);
  /// Nominal first-order time constant of the rotors, known to the controller (0: ideal).
  T rotor_time_constant_s = T(0);
  /// Observers do not integrate one step longer than this (0: no cap, the paper).
  T observer_max_step_s = T(0);
  /// Plausibility gates at the entrance (0: off). A sample whose velocity differs from the
  /// last accepted one by more than max_velocity_jump_m_s, or whose position differs from
  /// the last accepted one propagated by its velocity by more than max_position_jump_m, is
  /// rejected and counted; the gate_accept_after-th such sample in a row (gate_accept_after - 1
  /// rejected before it) is accepted as the new level (a real kick, not a glitch) and the
  /// observers re-anchor on it.
  T max_velocity_jump_m_s = T(0);
  T max_position_jump_m = T(0);
  int gate_accept_after = 3;
  /// true: the position loop takes the mean of the velocity samples of its period (every
  /// plausible 1 kHz sample since the previous position tick) instead of the last one alone:
  /// the decimation filter of the 1 kHz -> 200 Hz step, so white velocity noise is not
  /// aliased into the 200 Hz loop at full power (docs/derivation.md 21.6).
  bool average_velocity_over_position_period = false;
  /// > 0 on an axis: the position law cancels the HDO's estimate this far ahead (the
  /// harmonic pair rotated by w lead, the constant held), so the disturbance is cancelled
  /// when the command reaches the vehicle, not when it leaves the law (derivation 21.7).
  Vec3<T> hdo_feedforward_lead_s = Vec3<T>::Zero();

  /// The paper's configuration (Tables, pole placement, the project's feasible decay rates
  /// are NOT applied: set_decay_rates() chooses the envelope).
  static FlightControllerConfig paper() { return FlightControllerConfig{}; }
  /// The flight configuration (docs/derivation.md section 21): the same four laws, made to
  /// survive sensing noise, rotor lag, model error and faults.
  static FlightControllerConfig flight();
  /// flight() with the position observers fed the commanded attitude and the HDO's
  /// estimate applied one command-filter delay ahead (docs/derivation.md 21.7).
  static FlightControllerConfig flight_decoupled();

  /// The paper's decay rates h (infeasible from the paper's initial state, see
  /// docs/derivation.md "Envelope feasibility").
  static constexpr std::array<T, 3> kPaperDecayRates{T(0.6), T(0.6), T(1)};
  /// The project's feasible decay rates (docs/derivation.md "Envelope feasibility").
  static constexpr std::array<T, 3> kFeasibleDecayRates{T(0.25), T(0.6), T(0.7)};

  void set_decay_rates(const std::array<T, 3>& h) {
    for (std::size_t i = 0; i < 3; ++i) envelope[i].decay_rate_1_s = h[i];
  }
};

template <typename T>
FlightControllerConfig<T> FlightControllerConfig<T>::flight() {
  FlightControllerConfig c;
  c.set_decay_rates(kFeasibleDecayRates);
  c.ppc_form = PpcLawForm::kBarrierGain;
  // Chosen on 40 realistic campaign draws (docs/derivation.md 21.4): a stiffer barrier or a
  // faster HDO holds more residual but tumbles more often with rotor lag beyond 25 ms.
  c.ppc_barrier_lambda_max = T(0.7071);  // beta_max = 2
  // ppc_barrier_error_time_constant_s stays 0: a filtered barrier (0.1 or 0.2 s) moves the
  // lag and mass breaking points to NDIC+HDO's but held the envelope in fewer of 200
  // realistic draws (63 -> 56 on the noisy truth, 96 -> 88 on the estimate; derivation 21.8).
  c.hdo_pole_rad_s = T(6);
  // Attitude loop k_A1 = 2 q, k_A2 = q^2 at q = 4.5 rad/s (paper: 6): with 25-40 ms of rotor
  // lag the faster loop tumbled 45 of 200 realistic draws at q = 8, 13 at q = 6, 3 here.
  c.attitude_k_rate_1_s = Vec3<T>::Constant(T(9));
  c.attitude_k_angle_1_s2 = Vec3<T>::Constant(T(20.25));
  // Measured (docs/derivation.md 21.3): the measured-thrust feed makes the HDO estimate the
  // external force, but biased by any lift-coefficient error (5 % -> 22 mm on the helix), and
  // the lag model below made noisy flights diverge; both stay options, off here.
  c.position_observer_feed = PositionObserverFeed::kSetpoint;
  c.attitude_rate_source = AttitudeRateSource::kGyro;
  c.attitude_error_fusion_time_constant_s = T(0.5);
  // The constant mode at p = 6 rad/s (at p = 10 it tumbled the nominal helix at ~7 s with
  // the setpoint feed; docs/derivation.md 21.3).
  c.hdo_constant_mode = true;
  c.rotor_time_constant_s = T(0);
  c.observer_max_step_s = T(0.02);
  c.max_velocity_jump_m_s = T(0.3);
  c.max_position_jump_m = T(0.1);
  c.gate_accept_after = 3;
  // 200 realistic draws (seed 7): envelope held 24 -> 57, window p50 12.6 -> 10.0 mm,
  // p95 18.4 -> 16.6 mm, tumbles 10 -> 11 (docs/derivation.md 21.6).
  c.average_velocity_over_position_period = true;
  return c;
}

template <typename T>
FlightControllerConfig<T> FlightControllerConfig<T>::flight_decoupled() {
  FlightControllerConfig c = flight();
  c.position_observer_feed = PositionObserverFeed::kCommandedAttitude;
  // The command filter (critically damped, w_n) delays a ramp by 2 zeta / w_n (0.05 s at
  // 40 rad/s): the tilt, and with it the horizontal force, arrives that much later. Lift
  // acts on z without the filter, so z gets no lead.
  const T filter_delay_s = T(2) * c.command_filter.damping_ratio / c.command_filter.natural_frequency_rad_s;
  c.hdo_feedforward_lead_s = Vec3<T>(filter_delay_s, filter_delay_s, T(0));
  return c;
}

}  // namespace fc
