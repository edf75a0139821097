// Harmonic disturbance observer (HDO) of the position loop, paper Eqs. (11)-(13).
//
// Per axis i, with the disturbance model of Assumption 1 (F_d = kappa_1 oscillating at
// the known frequency w_i):
//   z1' = known_i + z2 - l1 (z1 - e_dot_i)
//   z2' = w_i z3     - l2 (z1 - e_dot_i)
//   z3' = -w_i z2    - l3 (z1 - e_dot_i),        F_d_hat = m z2.
// Gains by pole placement of the error matrix H (docs/derivation.md, "HDO"):
//   l1 = 3 p, l2 = 3 p^2 - w^2 (ERRATA: printed "3 p - w^2"), l3 = (p^3 - l1 w^2) / w,
// so that det(sI - H) = (s + p)^3.
//
// constant_mode (not in the paper, off by default): a fourth state z4 models a constant
// disturbance beside the harmonic pair (the paper's HDO leaves l1 w^2 / p^3 = 2.7 % of a
// constant through):
//   z1' = known_i + z2 + z4 - l1 (z1 - e_dot_i),   z4' = -l4 (z1 - e_dot_i),
//   F_d_hat = m (z2 + z4), with det(sI - H4) = (s + p)^4 for
//   l1 = 4 p, l4 = p^4 / w^2, l2 = 6 p^2 - w^2 - l4, l3 = 4 p (p^2 - w^2) / w.
// (docs/derivation.md, "HDO with a constant mode").
//
// Discretised with explicit Euler at the position-loop period; with p = 10 rad/s and
// dt = 5 ms the discrete error poles sit at 1 - p dt = 0.95.
// Samples pass ObserverSampleGate first: a gap longer than max_step_s propagates the
// disturbance model exactly (rotation by w dt, the constant held) and re-anchors z1 on the
// measurement instead of one Euler step over the gap.
// Failure modes: a non-finite input or dt, a non-positive dt, or (gate on) an implausible
// jump of the velocity error is rejected (state kept, rejected_input_count()).
#pragma once

#include <cstdint>

#include "firmware/estimation/observer_sample_gate.hpp"
#include "firmware/estimation/position_observer_input.hpp"
#include "firmware/math/scalar_math.hpp"

namespace fc {

template <typename T>
class HarmonicDisturbanceObserver {
 public:
  struct Params {
    T pole_rad_s = T(10);                 ///< p_O, the triple (quadruple in constant mode) error pole.
    Vec3<T> disturbance_frequency_rad_s;  ///< varpi_i of Assumption 1.
    T mass_kg = T(0.8);
    bool constant_mode = false;           ///< Adds z4, a constant disturbance (not in the paper).
    T max_step_s = T(0);                  ///< Longer intervals are gaps; 0 (or +inf): off.
    T max_velocity_error_jump_m_s = T(0);  ///< Gate on e_dot jumps; 0: off.
    T max_velocity_error_rate_m_s2 = T(0);  ///< Gate widening per second since the last accepted sample.
  };

  struct Gains {
    Vec3<T> l1, l2, l3;
    Vec3<T> l4;  ///< Zero in the paper mode.
  };

  enum class ConfigureResult {
    kOk,
    kNonPositivePole,
    kNonPositiveFrequency,
    kNonPositiveMass,
    kInvalidMaxStep,
    kInvalidJumpGate,
  };

  ConfigureResult configure(const Params& params) {
    if (!(params.pole_rad_s > T(0))) return ConfigureResult::kNonPositivePole;
    if (!(params.mass_kg > T(0))) return ConfigureResult::kNonPositiveMass;
    for (int i = 0; i < 3; ++i) {
      if (!(params.disturbance_frequency_rad_s[i] > T(0))) return ConfigureResult::kNonPositiveFrequency;
    }
    using GateResult = typename ObserverSampleGate<T>::ConfigureResult;
    ObserverSampleGate<T> gate = gate_;
    const GateResult gate_result = gate.configure(params.max_step_s, params.max_velocity_error_jump_m_s,
                                                  params.max_velocity_error_rate_m_s2);
    if (gate_result == GateResult::kInvalidMaxStep) return ConfigureResult::kInvalidMaxStep;
    if (gate_result == GateResult::kInvalidJumpGate) return ConfigureResult::kInvalidJumpGate;
    gate_ = gate;
    params_ = params;
    lead_cos_.setOnes();  // a new frequency invalidates the lead's rotation
    lead_sin_.setZero();
    const T p = params.pole_rad_s;
    for (int i = 0; i < 3; ++i) {
      const T w = params.disturbance_frequency_rad_s[i];
      if (params.constant_mode) {
        gains_.l1[i] = T(4) * p;
        gains_.l4[i] = (p * p) * (p * p) / (w * w);
        gains_.l2[i] = T(6) * p * p - w * w - gains_.l4[i];
        gains_.l3[i] = T(4) * p * (p * p - w * w) / w;
      } else {
        gains_.l1[i] = T(3) * p;
        gains_.l2[i] = T(3) * p * p - w * w;
        gains_.l3[i] = (p * p * p - gains_.l1[i] * w * w) / w;
        gains_.l4[i] = T(0);
      }
    }
    reset();
    return ConfigureResult::kOk;
  }

  void reset() {
    z1_.setZero();
    z2_.setZero();
    z3_.setZero();
    z4_.setZero();
    estimate_m_s2_.setZero();
    last_step_s_ = T(0);
    gate_.reset();
    initialized_ = false;
  }

  /// Starts the observer from the first measurement (z1 = e_dot, no disturbance yet):
  /// an observer started at zero peaks through l3 ~ 1000 and can flip the vehicle.
  void initialize(const Vec3<T>& velocity_error_m_s) {
    z1_ = velocity_error_m_s;
    z2_.setZero();
    z3_.setZero();
    z4_.setZero();
    estimate_m_s2_.setZero();
    gate_.anchor(velocity_error_m_s);
    initialized_ = true;
  }

  /// Propagates the observer by dt_s. Call after the control law has used the current
  /// estimate, with the input that was actually applied over the coming interval.
  void update(const PositionObserverInput<T>& in, T dt_s) {
    if (!initialized_ && math::all_finite(in.known_acceleration_m_s2) && math::all_finite(in.velocity_error_m_s)) {
      initialize(in.velocity_error_m_s);
    }
    const typename ObserverSampleGate<T>::Decision decision = gate_.judge(in, dt_s);
    using Verdict = typename ObserverSampleGate<T>::Verdict;
    if (decision.verdict == Verdict::kReject) return;
    if (decision.verdict == Verdict::kGap) {
      bridge_gap(in, decision.step_s);
    } else {
      euler_step(in, decision.step_s);
      last_step_s_ = decision.step_s;
    }
    refresh_estimate();
  }

  /// F_d_hat = m z2 (paper), m (z2 + z4) (constant mode) [N].
  Vec3<T> disturbance_force_N() const { return params_.mass_kg * estimate_m_s2_; }
  /// F_d_hat / m [m/s^2], what the control laws subtract.
  const Vec3<T>& disturbance_acceleration_m_s2() const { return estimate_m_s2_; }
  /// Sets how far ahead disturbance_acceleration_ahead_m_s2() looks, per axis [s]; the
  /// rotation by w lead is computed here, once, not on the tick. Refused (false, lead
  /// unchanged) unless every entry is finite and in [0, kMaxFeedforwardLead_s].
  bool set_feedforward_lead(const Vec3<T>& lead_s) {
    for (int i = 0; i < 3; ++i) {
      if (!(lead_s[i] >= T(0) && lead_s[i] <= kMaxFeedforwardLead_s)) return false;
    }
    for (int i = 0; i < 3; ++i) {
      const T angle_rad = math::wrap_pi(params_.disturbance_frequency_rad_s[i] * lead_s[i]);
      lead_cos_[i] = math::cos(angle_rad);
      lead_sin_[i] = math::sin(angle_rad);
    }
    return true;
  }
  /// Longer leads than this predict a harmonic whose phase the observer does not know well
  /// enough (the estimate lags the truth by ~3/p): a quarter second is ample for the
  /// command filter's 50 ms.
  static constexpr T kMaxFeedforwardLead_s = T(0.25);
  /// The estimate lead ahead (set_feedforward_lead): the harmonic pair of Assumption 1
  /// advanced exactly, z2(t + d) = z2 cos(w d) + z3 sin(w d), the constant held [m/s^2].
  Vec3<T> disturbance_acceleration_ahead_m_s2() const {
    return z4_ + z2_.cwiseProduct(lead_cos_) + z3_.cwiseProduct(lead_sin_);
  }
  /// z2, the harmonic part of the estimate [m/s^2].
  const Vec3<T>& harmonic_disturbance_acceleration_m_s2() const { return z2_; }
  /// z4, the constant part (zero in the paper mode) [m/s^2].
  const Vec3<T>& constant_disturbance_acceleration_m_s2() const { return z4_; }
  const Vec3<T>& velocity_error_estimate_m_s() const { return z1_; }
  const Gains& gains() const { return gains_; }
  bool initialized() const { return initialized_; }
  std::uint32_t rejected_input_count() const { return gate_.rejected_count(); }
  /// Gaps longer than max_step_s bridged by exact propagation.
  std::uint32_t gap_count() const { return gate_.gap_count(); }

  /// The continuous error matrix H of axis i (paper, after Eq. 14): the harmonic block,
  /// (eps1, eps2, eps3), for design checks of the paper mode.
  Mat3<T> error_dynamics_matrix(int axis) const {
    const T w = params_.disturbance_frequency_rad_s[axis];
    Mat3<T> h;
    h << -gains_.l1[axis], T(1), T(0),
         -gains_.l2[axis], T(0), w,
         -gains_.l3[axis], -w, T(0);
    return h;
  }

  /// The error matrix H4 of axis i for a disturbance "harmonic at w + constant", states
  /// (eps1, eps2, eps3, eps4 = z4 - constant). Constant mode: det(sI - H4) = (s + p)^4.
  /// Paper mode (l4 = 0, z4 = 0): the fourth row is zero, the eigenvalue at s = 0 that
  /// lets a constant through.
  Mat4<T> error_dynamics_matrix_with_constant(int axis) const {
    const T w = params_.disturbance_frequency_rad_s[axis];
    Mat4<T> h;
    h << -gains_.l1[axis], T(1), T(0), T(1),
         -gains_.l2[axis], T(0), w, T(0),
         -gains_.l3[axis], -w, T(0), T(0),
         -gains_.l4[axis], T(0), T(0), T(0);
    return h;
  }

 private:
  void euler_step(const PositionObserverInput<T>& in, T dt_s) {
    const Vec3<T>& w = params_.disturbance_frequency_rad_s;
    const Vec3<T> innovation = z1_ - in.velocity_error_m_s;
    // Two expressions so that the paper mode's arithmetic stays exactly the paper code's.
    const Vec3<T> z1_dot = params_.constant_mode
                               ? Vec3<T>(in.known_acceleration_m_s2 + z2_ + z4_ - gains_.l1.cwiseProduct(innovation))
                               : Vec3<T>(in.known_acceleration_m_s2 + z2_ - gains_.l1.cwiseProduct(innovation));
    const Vec3<T> z2_dot = w.cwiseProduct(z3_) - gains_.l2.cwiseProduct(innovation);
    const Vec3<T> z3_dot = -w.cwiseProduct(z2_) - gains_.l3.cwiseProduct(innovation);
    z1_ += dt_s * z1_dot;
    z2_ += dt_s * z2_dot;
    z3_ += dt_s * z3_dot;
    if (params_.constant_mode) z4_ -= dt_s * gains_.l4.cwiseProduct(innovation);
  }

  /// The state after an update stands one step ahead of the sample. Over a gap: rotate the
  /// harmonic pair to the sample's time (elapsed minus the last ordinary step), hold z4,
  /// set z1 to the measurement, then take the usual step with zero innovation.
  void bridge_gap(const PositionObserverInput<T>& in, T elapsed_s) {
    const T span_s = elapsed_s - last_step_s_;
    for (int i = 0; i < 3; ++i) {
      const T angle_rad = math::wrap_pi(params_.disturbance_frequency_rad_s[i] * span_s);
      const T c = math::cos(angle_rad);
      const T s = math::sin(angle_rad);
      const T z2 = z2_[i];
      const T z3 = z3_[i];
      z2_[i] = c * z2 + s * z3;
      z3_[i] = c * z3 - s * z2;
    }
    z1_ = in.velocity_error_m_s;
    if (last_step_s_ > T(0)) euler_step(in, last_step_s_);
  }

  void refresh_estimate() {
    if (params_.constant_mode) {
      estimate_m_s2_ = z2_ + z4_;
    } else {
      estimate_m_s2_ = z2_;
    }
  }

  Params params_{T(10), Vec3<T>::Ones(), T(0.8)};
  Gains gains_{Vec3<T>::Zero(), Vec3<T>::Zero(), Vec3<T>::Zero(), Vec3<T>::Zero()};
  ObserverSampleGate<T> gate_{};
  Vec3<T> z1_ = Vec3<T>::Zero();
  Vec3<T> z2_ = Vec3<T>::Zero();
  Vec3<T> z3_ = Vec3<T>::Zero();
  Vec3<T> z4_ = Vec3<T>::Zero();
  Vec3<T> estimate_m_s2_ = Vec3<T>::Zero();
  Vec3<T> lead_cos_ = Vec3<T>::Ones();   ///< cos(w lead): no lead until set_feedforward_lead()
  Vec3<T> lead_sin_ = Vec3<T>::Zero();
  T last_step_s_ = T(0);
  bool initialized_ = false;
};

}  // namespace fc
