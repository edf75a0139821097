// Definitions of FlightController's members (templates, so they live in a header; the
// float and double instantiations are compiled once in firmware/core_instantiations.cpp).
#pragma once

namespace fc {

namespace detail {
template <typename T>
Vec3<T> to_vec3(const std::array<T, 3>& a) {
  return Vec3<T>(a[0], a[1], a[2]);
}
/// Magnitudes no flying vehicle reaches (docs/derivation.md section 16): a finite sample
/// beyond them is garbage and is refused like NaN, before it can start a filter or an
/// observer at 1e38 (whose next update would overflow to NaN and freeze the loop).
template <typename T>
inline constexpr T kMaxPlausiblePosition_m = T(1e4);
template <typename T>
inline constexpr T kMaxPlausibleVelocity_m_s = T(200);
template <typename T>
inline constexpr T kMaxPlausibleAngle_rad = T(1e3);  ///< Euler angles are not wrapped by every source
template <typename T>
inline constexpr T kMaxPlausibleBodyRate_rad_s = T(100);  ///< a 2000 deg/s gyro saturates at 35
/// The reference is bounded like the state (position, velocity, yaw as an angle), and its
/// acceleration at 100 g, forty times what the lift limit (2.5 g) can give: a finite 1e38
/// reference acceleration passed the finiteness check, overflowed inside the HDO to NaN
/// and froze the position loop (found by tests/fuzz, docs/reliability.md).
template <typename T>
inline constexpr T kMaxPlausibleReferenceAccel_m_s2 = T(1e3);

template <typename T>
bool plausible(T x, T bound) {
  return math::is_finite(x) && math::abs(x) <= bound;
}
template <typename T>
bool plausible_attitude(const VehicleState<T>& s) {
  for (std::size_t i = 0; i < 3; ++i) {
    if (!plausible(s.euler_rad[i], kMaxPlausibleAngle_rad<T>) ||
        !plausible(s.body_rate_rad_s[i], kMaxPlausibleBodyRate_rad_s<T>)) {
      return false;
    }
  }
  return true;
}
template <typename T>
bool plausible_vec3(const Vec3<T>& v, T bound) {
  return plausible(v[0], bound) && plausible(v[1], bound) && plausible(v[2], bound);
}
template <typename T>
bool plausible_reference(const PositionReference<T>& r) {
  return plausible_vec3(r.position_m, kMaxPlausiblePosition_m<T>) &&
         plausible_vec3(r.velocity_m_s, kMaxPlausibleVelocity_m_s<T>) &&
         plausible_vec3(r.accel_m_s2, kMaxPlausibleReferenceAccel_m_s2<T>) && plausible(r.yaw_rad, kMaxPlausibleAngle_rad<T>);
}
template <typename T>
bool plausible_state(const VehicleState<T>& s) {
  for (std::size_t i = 0; i < 3; ++i) {
    if (!plausible(s.position_m[i], kMaxPlausiblePosition_m<T>) ||
        !plausible(s.velocity_m_s[i], kMaxPlausibleVelocity_m_s<T>)) {
      return false;
    }
  }
  return plausible_attitude(s);
}
/// Within max_velocity_jump_m_s of the last accepted sample, widened by the periods since it
/// accepted (true while the gate is off or not armed).
template <typename T>
bool velocity_within_gate(const Vec3<T>& velocity, const VelocityGate<T>& gate) {
  if (!gate.armed) return true;
  for (int i = 0; i < 3; ++i) {
    if (!(math::abs(velocity[i] - gate.accepted_velocity_m_s[i]) <= gate.bound_m_s)) return false;
  }
  return true;
}
}  // namespace detail

template <typename T>
typename FlightController<T>::ConfigureResult FlightController<T>::configure(const FlightControllerConfig<T>& c) {
  if (c.position_divider < 1 || !(c.attitude_period_s > T(0))) return ConfigureResult::kBadSchedule;
  for (const auto& axis : c.envelope) {
    if (!axis.valid()) return ConfigureResult::kBadEnvelope;
  }
  for (int i = 0; i < 3; ++i) {
    if (!(c.position_k_p_1_s2[i] > T(0)) || !(c.position_k_d_1_s[i] > T(0)) || !(c.attitude_k_rate_1_s[i] > T(0)) ||
        !(c.attitude_k_angle_1_s2[i] > T(0)) || !(c.vehicle.inertia_kg_m2[static_cast<std::size_t>(i)] > T(0))) {
      return ConfigureResult::kBadGain;
    }
  }
  if (!(c.command_filter.natural_frequency_rad_s > T(0)) || !(c.command_filter.damping_ratio > T(0)) ||
      !(c.bndic_differentiator_time_constant_s >= T(0))) {
    return ConfigureResult::kBadGain;
  }
  const VehicleModel<T>& v = c.vehicle;
  const T weight_N = v.mass_kg * v.gravity_m_s2;
  const T drag_over_mass = v.drag_coeff_kg_s / v.mass_kg;

  using Hdo = HarmonicDisturbanceObserver<T>;
  if (hdo_.configure({c.hdo_pole_rad_s, c.hdo_frequency_rad_s, v.mass_kg, c.hdo_constant_mode,
                      c.observer_max_step_s}) != Hdo::ConfigureResult::kOk ||
      !hdo_.set_feedforward_lead(c.hdo_feedforward_lead_s)) {
    return ConfigureResult::kBadObserver;
  }
  using Eso = ExtendedStateObserver<T>;
  if (eso_.configure({Vec3<T>::Constant(c.eso_l1_1_s), Vec3<T>::Constant(c.eso_l2_1_s2), v.mass_kg,
                      c.observer_max_step_s}) !=
      Eso::ConfigureResult::kOk) {
    return ConfigureResult::kBadObserver;
  }
  using Hosm = HigherOrderSlidingModeObserver<T>;
  if (hosm_.configure({c.hosm_lipschitz_rad_s3, c.hosm_discretisation}) != Hosm::ConfigureResult::kOk) {
    return ConfigureResult::kBadObserver;
  }
  using Tvi = ThrustVectorInversion<T>;
  if (inversion_.configure({v.mass_kg, v.gravity_m_s2, c.tilt_max_rad, c.lift_min_over_weight * weight_N,
                            c.lift_max_over_weight * weight_N}) != Tvi::ConfigureResult::kOk) {
    return ConfigureResult::kBadLimits;
  }
  using Mixer = RotorMixer<T>;
  if (mixer_.configure({v.lift_coeff_N_s2, v.yaw_torque_coeff_N_m_s2, v.arm_length_m, v.rotor_speed_min_rad_s,
                        v.rotor_speed_max_rad_s}) != Mixer::ConfigureResult::kOk) {
    return ConfigureResult::kBadMixer;
  }
  const typename CompositeNdiPositionLaw<T>::Params ndi{c.position_k_p_1_s2, c.position_k_d_1_s, drag_over_mass};
  ndi_law_.configure(ndi);
  ppc_law_.configure({ndi, c.envelope, c.ppc_form, c.ppc_barrier_lambda_max, c.ppc_barrier_error_time_constant_s});
  if (!(c.ppc_barrier_lambda_max > T(0)) || !(c.ppc_barrier_lambda_max < T(0.99)) ||
      !(c.ppc_barrier_error_time_constant_s >= T(0)) ||
      !(c.rotor_time_constant_s >= T(0)) || !(c.observer_max_step_s >= T(0)) || !(c.max_velocity_jump_m_s >= T(0)) ||
      !(c.max_position_jump_m >= T(0)) || c.gate_accept_after < 1 ||
      !(c.attitude_error_fusion_time_constant_s >= T(0))) {
    return ConfigureResult::kBadGain;
  }
  command_filter_.configure(c.command_filter);
  differentiator_.configure({c.bndic_differentiator_time_constant_s});
  attitude_law_.configure({c.attitude_k_rate_1_s, c.attitude_k_angle_1_s2, detail::to_vec3(v.inertia_kg_m2)});
  config_ = c;
  cos_tilt_max_ = math::cos(c.tilt_max_rad);  // once here, not on every 1 kHz tick
  reset();
  return ConfigureResult::kOk;
}

template <typename T>
void FlightController<T>::reset() {
  hdo_.reset();
  eso_.reset();
  hosm_.reset();
  differentiator_.reset();
  // Until the first position tick the attitude loop holds level attitude at hover lift.
  setpoint_.reset();
  setpoint_.publish({T(0), T(0), config_.vehicle.mass_kg * config_.vehicle.gravity_m_s2});
  hosm_known_accel_.setZero();
  previous_vehicle_accel_.setZero();
  has_previous_vehicle_accel_ = false;
  attitude_started_ = false;
  position_started_ = false;
  last_attitude_tick_ = 0;
  last_position_tick_ = 0;
  last_command_.rotor_speed_rad_s.fill(config_.vehicle.rotor_speed_min_rad_s);
  tick_count_ = 0;
  status_ = FlightControllerStatus<T>{};
  thrust_window_.reset();
  thrust_accel_sum_.setZero();
  thrust_accel_samples_ = 0;
  rotor_speed_estimate_.setZero();
  has_rotor_speed_estimate_ = false;
  pending_observer_input_ = PositionObserverInput<T>{};
  pending_observer_tick_ = 0;
  has_pending_observer_input_ = false;
  gate_armed_ = false;
  gate_consecutive_rejections_ = 0;
  fused_attitude_error_.setZero();
  has_fused_attitude_error_ = false;
  velocity_sum_m_s_.setZero();
  velocity_samples_ = 0;
  velocity_gate_.reset();
  ppc_law_.reset();
}

template <typename T>
RotorCommand<T> FlightController<T>::tick(const VehicleState<T>& state, const PositionReference<T>& reference) {
  return scheduled_tick<LoopSchedule::kPositionFirst>(state, reference);
}

template <typename T>
RotorCommand<T> FlightController<T>::tick_position_deferred(const VehicleState<T>& state,
                                                            const PositionReference<T>& reference) {
  return scheduled_tick<LoopSchedule::kPositionDeferred>(state, reference);
}

template <typename T>
template <LoopSchedule Schedule>
inline RotorCommand<T> FlightController<T>::scheduled_tick(const VehicleState<T>& state,
                                                           const PositionReference<T>& reference) {
  const std::uint64_t k = tick_count_++;
  status_.tick_count = tick_count_;
  if (k % static_cast<std::uint64_t>(config_.position_divider) != 0) {
    prepare_position_state(state, nullptr);
    return attitude_tick(k, state, reference.yaw_rad);
  }
  VehicleState<T> position_state = state;
  prepare_position_state(state, &position_state);
  if constexpr (Schedule == LoopSchedule::kPositionFirst) {
    position_tick(k, position_state, reference);
    return attitude_tick(k, state, reference.yaw_rad);
  } else {
    const RotorCommand<T> command = attitude_tick(k, state, reference.yaw_rad);
    position_tick(k, position_state, reference);
    return command;
  }
}

template <typename T>
void FlightController<T>::prepare_position_state(const VehicleState<T>& state, VehicleState<T>* position_state) {
  if (!config_.average_velocity_over_position_period) return;
  const bool averaged = accumulate_velocity(state);
  if (position_state == nullptr) return;
  if (averaged) {
    const Vec3<T> mean_velocity = velocity_sum_m_s_ / static_cast<T>(velocity_samples_);
    for (std::size_t i = 0; i < 3; ++i) position_state->velocity_m_s[i] = mean_velocity[static_cast<int>(i)];
  }
  velocity_sum_m_s_.setZero();
  velocity_samples_ = 0;
}

template <typename T>
bool FlightController<T>::accumulate_velocity(const VehicleState<T>& state) {
  if (!detail::plausible_state(state)) return false;
  // The position loop's own velocity gate: an intermediate glitch is left out of the mean,
  // not divided into it.
  const Vec3<T> velocity = detail::to_vec3(state.velocity_m_s);
  if (!detail::velocity_within_gate(velocity, velocity_gate_.read())) {
    ++status_.velocity_samples_left_out_of_mean;
    return false;
  }
  velocity_sum_m_s_ += velocity;
  ++velocity_samples_;
  return true;
}

template <typename T>
VelocityGate<T> FlightController<T>::current_velocity_gate() const {
  VelocityGate<T> g;
  if (!gate_armed_ || !(config_.max_velocity_jump_m_s > T(0))) return g;
  g.armed = true;
  g.accepted_velocity_m_s = gate_velocity_;
  g.bound_m_s = static_cast<T>(gate_consecutive_rejections_ + 1) * config_.max_velocity_jump_m_s;
  return g;
}

template <typename T>
Vec3<T> FlightController<T>::position_disturbance_accel() const {
  switch (config_.position_law) {
    case PositionLawKind::kBndic: return Vec3<T>::Zero();
    case PositionLawKind::kNdicEso: return eso_.disturbance_acceleration_m_s2();
    case PositionLawKind::kNdicHdo:
    case PositionLawKind::kPpcNdicHdo:
      // Zero lead is the paper's estimate exactly (cos 0 = 1, sin 0 = 0).
      return hdo_.disturbance_acceleration_ahead_m_s2();
  }
  return Vec3<T>::Zero();
}

template <typename T>
void FlightController<T>::position_tick(std::uint64_t tick, const VehicleState<T>& state,
                                        const PositionReference<T>& ref) {
  if (!detail::plausible_state(state) || !detail::plausible_reference(ref)) {
    ++status_.rejected_position_samples;
    return;
  }
  if (!position_sample_plausible(detail::to_vec3(state.position_m), detail::to_vec3(state.velocity_m_s))) {
    ++status_.implausible_position_samples;
    return;
  }
  const T time_s = static_cast<T>(tick) * config_.attitude_period_s;
  // Nominally one position period; longer if a rejected sample skipped a position tick.
  const std::uint64_t elapsed_ticks =
      position_started_ ? tick - last_position_tick_ : static_cast<std::uint64_t>(config_.position_divider);
  const T dt = config_.attitude_period_s * static_cast<T>(elapsed_ticks);
  last_position_tick_ = tick;
  position_started_ = true;

  const Vec3<T> position = detail::to_vec3(state.position_m);
  const Vec3<T> velocity = detail::to_vec3(state.velocity_m_s);
  const Vec3<T> error = position - ref.position_m;
  const Vec3<T> error_rate = velocity - ref.velocity_m_s;
  if (!hdo_.initialized()) hdo_.initialize(error_rate);
  if (!eso_.initialized()) eso_.initialize(error_rate);

  const bool window_feed = config_.position_observer_feed != PositionObserverFeed::kSetpoint;
  if (window_feed) {
    // The observers advance over the interval that just ended, with what the vehicle did
    // over it (the attitude loop's thrust window), from the previous tick's measurement:
    // explicit Euler as in the paper, with the input known instead of assumed.
    const ThrustAccelerationWindow<T> window = thrust_window_.read();
    if (has_pending_observer_input_ && window.valid) {
      const T obs_dt = config_.attitude_period_s * static_cast<T>(tick - pending_observer_tick_);
      PositionObserverInput<T> obs = pending_observer_input_;
      obs.known_acceleration_m_s2 += window.mean_accel_m_s2;
      hdo_.update(obs, obs_dt);
      eso_.update(obs, obs_dt);
    }
  }

  const PositionLawInput<T> in{time_s, error, error_rate, velocity, ref.accel_m_s2, position_disturbance_accel()};
  const Vec3<T> requested = config_.position_law == PositionLawKind::kPpcNdicHdo ? ppc_law_.update(in)
                                                                                 : ndi_law_.update(in);
  const ThrustVectorCommand<T> thrust = inversion_.invert(requested, state.euler_rad[2]);

  // Observers see the acceleration that survived the limits (anti-windup).
  const T drag_over_mass = config_.vehicle.drag_coeff_kg_s / config_.vehicle.mass_kg;
  if (window_feed) {
    pending_observer_input_ = {-drag_over_mass * velocity - ref.accel_m_s2, error_rate};
    pending_observer_tick_ = tick;
    has_pending_observer_input_ = true;
  } else {
    const PositionObserverInput<T> obs{-drag_over_mass * velocity - ref.accel_m_s2 + thrust.achieved_accel_m_s2,
                                       error_rate};
    hdo_.update(obs, dt);
    eso_.update(obs, dt);
  }

  setpoint_.publish({thrust.roll_rad, thrust.pitch_rad, thrust.lift_N});

  status_.requested_accel_m_s2 = requested;
  status_.achieved_accel_m_s2 = thrust.achieved_accel_m_s2;
  status_.lift_N = thrust.lift_N;
  status_.tilt_limited_count += thrust.tilt_limited ? 1U : 0U;
  status_.thrust_limited_count += thrust.thrust_limited ? 1U : 0U;
  status_.envelope_clamp_count = ppc_law_.clamp_count();
  for (int i = 0; i < 3; ++i) status_.envelope_m[i] = config_.envelope[static_cast<std::size_t>(i)].rho_m(time_s);
  status_.disturbance_force_estimate_N = config_.vehicle.mass_kg * position_disturbance_accel();
  status_.position_component_rejections =
      hdo_.rejected_input_count() + eso_.rejected_input_count() + inversion_.rejected_input_count();
}

template <typename T>
bool FlightController<T>::position_sample_plausible(const Vec3<T>& position, const Vec3<T>& velocity) {
  const bool gated = config_.max_velocity_jump_m_s > T(0) || config_.max_position_jump_m > T(0);
  if (!gated) return true;
  const T dt = config_.attitude_period_s * static_cast<T>(config_.position_divider);
  bool plausible = true;
  if (gate_armed_) {
    // Scale the bounds with the time since the last accepted sample (rejections and
    // dropouts widen what physics allows).
    const T periods = static_cast<T>(gate_consecutive_rejections_ + 1);
    const Vec3<T> predicted = gate_position_ + (periods * dt) * gate_velocity_;
    if (!detail::velocity_within_gate(velocity, current_velocity_gate())) plausible = false;
    for (int i = 0; i < 3; ++i) {
      if (config_.max_position_jump_m > T(0) &&
          !(math::abs(position[i] - predicted[i]) <= periods * config_.max_position_jump_m)) {
        plausible = false;
      }
    }
  }
  if (!plausible && ++gate_consecutive_rejections_ < config_.gate_accept_after) {
    velocity_gate_.publish(current_velocity_gate());  // widened by one more period
    return false;
  }
  if (!plausible) {
    // The new level persisted: a real change (a kick), not a glitch. The observers
    // re-anchor on it instead of reading the jump as a disturbance.
    hdo_.reset();
    eso_.reset();
    has_pending_observer_input_ = false;
  }
  gate_consecutive_rejections_ = 0;
  gate_position_ = position;
  gate_velocity_ = velocity;
  gate_armed_ = true;
  velocity_gate_.publish(current_velocity_gate());
  return true;
}

template <typename T>
RotorCommand<T> FlightController<T>::attitude_tick(std::uint64_t tick, const VehicleState<T>& state,
                                                   T yaw_reference_rad) {
  const Vec3<T> euler = detail::to_vec3(state.euler_rad);
  const Vec3<T> body_rate = detail::to_vec3(state.body_rate_rad_s);
  if (!detail::plausible_attitude(state) || !detail::plausible(yaw_reference_rad, detail::kMaxPlausibleAngle_rad<T>)) {
    ++status_.rejected_attitude_samples;
    return last_command_;
  }
  // Nominally one attitude period; longer after rejected samples.
  const std::uint64_t elapsed_ticks = attitude_started_ ? tick - last_attitude_tick_ : 1U;
  const T dt = config_.attitude_period_s * static_cast<T>(elapsed_ticks);
  last_attitude_tick_ = tick;
  status_.time_s = static_cast<T>(tick) * config_.attitude_period_s;

  const AttitudeSetpoint<T> setpoint = setpoint_.read();
  const Vec3<T> reference(setpoint.roll_rad, setpoint.pitch_rad, yaw_reference_rad);
  if (!attitude_started_) {
    command_filter_.initialize(euler);
    attitude_started_ = true;
  }
  const AttitudeCommand<T>& cmd = command_filter_.update(reference, dt);

  // Roll and yaw are angles on a circle: the short way round (pitch stays in +-90 deg).
  Vec3<T> error = euler - cmd.angle_rad;
  error[0] = math::wrap_pi(error[0]);
  error[2] = math::wrap_pi(error[2]);
  const AttitudeKinematics<T> kin = attitude_kinematics(euler, body_rate);
  status_.pitch_floor_count += kin.pitch_floored ? 1U : 0U;
  const Vec3<T> inertia = detail::to_vec3(config_.vehicle.inertia_kg_m2);
  const Vec3<T> drift = attitude_drift(kin, body_rate, inertia);

  // Complementary fusion of the attitude error (flight configuration): the gyro's rate error
  // carries it from tick to tick, the measured angles pull it back with time constant T_f.
  const Vec3<T> gyro_error_rate = kin.w * body_rate - cmd.rate_rad_s;
  if (config_.attitude_error_fusion_time_constant_s > T(0)) {
    if (!has_fused_attitude_error_) {
      fused_attitude_error_ = error;
      has_fused_attitude_error_ = true;
    } else {
      fused_attitude_error_ += dt * gyro_error_rate;
      Vec3<T> innovation = error - fused_attitude_error_;
      innovation[0] = math::wrap_pi(innovation[0]);
      innovation[2] = math::wrap_pi(innovation[2]);
      const T pull = math::clamp(dt / config_.attitude_error_fusion_time_constant_s, T(0), T(1));
      fused_attitude_error_ += pull * innovation;
    }
    error = fused_attitude_error_;
  }

  const bool composite = config_.position_law != PositionLawKind::kBndic;
  Vec3<T> error_rate;
  Vec3<T> disturbance = Vec3<T>::Zero();
  if (composite) {
    // Correct with this tick's error, predicting with what the rotors did last tick.
    if (!hosm_.initialized()) {
      hosm_.initialize(error, kin.w * body_rate - cmd.rate_rad_s);
    } else {
      hosm_.update(error, hosm_known_accel_, dt);
    }
    if (!math::all_finite(hosm_.error_rate_estimate_rad_s()) || !math::all_finite(hosm_.lumped_disturbance_rad_s2())) {
      // An observer whose own state is no longer finite starts again from this tick.
      ++status_.observer_resets;
      hosm_.initialize(error, gyro_error_rate);
    }
    error_rate = config_.attitude_rate_source == AttitudeRateSource::kGyro ? gyro_error_rate
                                                                          : hosm_.error_rate_estimate_rad_s();
    disturbance = hosm_.lumped_disturbance_rad_s2();
  } else {
    error_rate = differentiator_.update(error, dt);
  }

  const Vec3<T> virtual_torque = attitude_law_.virtual_torque(drift, error, error_rate, disturbance, cmd.accel_rad_s2);
  const Vec3<T> torque = attitude_law_.body_torque_N_m(kin, virtual_torque);
  const MixerOutput<T> mixed = mixer_.mix(setpoint.lift_N, torque);

  // The observer will be told what the clamped rotors produce, not what was asked for.
  // The rotors hold their torque over the tick, so the vehicle's second difference over
  // ticks k-1, k, k+1 is dt^2 times the MEAN of the last two intervals' accelerations,
  // while the filter's command advances by exactly dt^2 accel_k (derivation, "HOSM
  // input timing"); feeding the latest interval alone leaves -delta/2 in D_hat.
  // With lagged rotors the vehicle feels the speeds the rotors have reached, not the ones
  // commanded: the nominal first-order lag predicts them (docs/derivation.md 21.3).
  T produced_lift_N = mixed.achieved_lift_N;
  Vec3<T> produced_torque_N_m = mixed.achieved_torque_N_m;
  if (config_.rotor_time_constant_s > T(0)) {
    if (!has_rotor_speed_estimate_) {
      rotor_speed_estimate_ = mixed.rotor_speed_rad_s;
      has_rotor_speed_estimate_ = true;
    }
    const T blend = T(1) - math::exp(-dt / config_.rotor_time_constant_s);
    rotor_speed_estimate_ += blend * (mixed.rotor_speed_rad_s - rotor_speed_estimate_);
    mixer_.forward(rotor_speed_estimate_, produced_lift_N, produced_torque_N_m);
  }
  if (config_.position_observer_feed != PositionObserverFeed::kSetpoint) {
    // f = -(Y_L / m) b3 + g e_z: the lift along the measured body z axis (z down), or along
    // the one the command filter asks the attitude loop for (derivation 21.7).
    const Vec3<T>& att = config_.position_observer_feed == PositionObserverFeed::kMeasuredThrust ? euler : cmd.angle_rad;
    const T s_phi = math::sin(att[0]);
    const T c_phi = math::cos(att[0]);
    const T s_theta = math::sin(att[1]);
    const T c_theta = math::cos(att[1]);
    const T s_psi = math::sin(att[2]);
    const T c_psi = math::cos(att[2]);
    const Vec3<T> body_z(c_phi * s_theta * c_psi + s_phi * s_psi, c_phi * s_theta * s_psi - s_phi * c_psi,
                         c_phi * c_theta);
    thrust_accel_sum_ += -(produced_lift_N / config_.vehicle.mass_kg) * body_z +
                         Vec3<T>(T(0), T(0), config_.vehicle.gravity_m_s2);
    ++thrust_accel_samples_;
    if ((tick + 1U) % static_cast<std::uint64_t>(config_.position_divider) == 0U) {
      thrust_window_.publish({thrust_accel_sum_ / static_cast<T>(thrust_accel_samples_), tick, true});
      thrust_accel_sum_.setZero();
      thrust_accel_samples_ = 0;
    }
  }
  const T cos_tilt = kin.cos_tilt;
  status_.tilt_over_limit_count += cos_tilt < cos_tilt_max_ ? 1U : 0U;

  const Vec3<T> vehicle_accel = attitude_law_.virtual_from_body_torque(kin, produced_torque_N_m) + drift;
  if (!has_previous_vehicle_accel_) previous_vehicle_accel_ = vehicle_accel;
  hosm_known_accel_ = T(0.5) * (vehicle_accel + previous_vehicle_accel_) - cmd.accel_rad_s2;
  previous_vehicle_accel_ = vehicle_accel;
  has_previous_vehicle_accel_ = true;

  status_.mixer_saturation_count = mixer_.saturation_count();
  status_.attitude_component_rejections =
      hosm_.rejected_input_count() + mixer_.rejected_input_count() + differentiator_.rejected_input_count();
  status_.attitude_reference_rad = reference;
  status_.attitude_command_rad = cmd.angle_rad;
  status_.attitude_disturbance_estimate_rad_s2 = disturbance;

  for (std::size_t i = 0; i < kRotorCount; ++i) {
    last_command_.rotor_speed_rad_s[i] = mixed.rotor_speed_rad_s[static_cast<int>(i)];
  }
  return last_command_;
}

}  // namespace fc
