// Linear extended state observer (ESO) of the NDIC+ESO baseline (paper, "The ESO for
// NDIC+ESO"), per axis:
//   z1' = known_i + z2 - l1 (z1 - e_dot_i)
//   z2' =             - l2 (z1 - e_dot_i),       F_d_hat = m z2,
// with the paper's l1 = 20, l2 = 100, i.e. a double error pole at -10 rad/s
// (ERRATA: the printed k_t and x_d are eta and x_E). The ESO models the disturbance as a
// constant, so it lags a sinusoid; that is the point of the comparison.
// Discretised with explicit Euler at the position-loop period. Samples pass
// ObserverSampleGate first (docs/derivation.md, section 6): a gap longer than max_step_s
// holds z2 (the model's constant) and re-anchors z1 on the measurement instead of one
// Euler step over the gap.
// Failure modes: a non-finite input or dt, a non-positive dt, or (gate on) an implausible
// jump of the velocity error is rejected (state kept, rejected_input_count()).
#pragma once

#include <cstdint>

#include "firmware/estimation/observer_sample_gate.hpp"
#include "firmware/estimation/position_observer_input.hpp"
#include "firmware/math/scalar_math.hpp"

namespace fc {

template <typename T>
class ExtendedStateObserver {
 public:
  struct Params {
    Vec3<T> l1 = Vec3<T>::Constant(T(20));
    Vec3<T> l2 = Vec3<T>::Constant(T(100));
    T mass_kg = T(0.8);
    T max_step_s = T(0);                    ///< Longer intervals are gaps; 0 (or +inf): off.
    T max_velocity_error_jump_m_s = T(0);   ///< Gate on e_dot jumps; 0: off.
    T max_velocity_error_rate_m_s2 = T(0);  ///< Gate widening per second since the last accepted sample.
  };

  enum class ConfigureResult { kOk, kNonPositiveGain, kNonPositiveMass, kInvalidMaxStep, kInvalidJumpGate };

  ConfigureResult configure(const Params& params) {
    if (!(params.mass_kg > T(0))) return ConfigureResult::kNonPositiveMass;
    for (int i = 0; i < 3; ++i) {
      if (!(params.l1[i] > T(0)) || !(params.l2[i] > T(0))) return ConfigureResult::kNonPositiveGain;
    }
    using GateResult = typename ObserverSampleGate<T>::ConfigureResult;
    ObserverSampleGate<T> gate = gate_;
    const GateResult gate_result = gate.configure(params.max_step_s, params.max_velocity_error_jump_m_s,
                                                  params.max_velocity_error_rate_m_s2);
    if (gate_result == GateResult::kInvalidMaxStep) return ConfigureResult::kInvalidMaxStep;
    if (gate_result == GateResult::kInvalidJumpGate) return ConfigureResult::kInvalidJumpGate;
    gate_ = gate;
    params_ = params;
    reset();
    return ConfigureResult::kOk;
  }

  void reset() {
    z1_.setZero();
    z2_.setZero();
    last_step_s_ = T(0);
    gate_.reset();
    initialized_ = false;
  }

  void initialize(const Vec3<T>& velocity_error_m_s) {
    z1_ = velocity_error_m_s;
    z2_.setZero();
    gate_.anchor(velocity_error_m_s);
    initialized_ = true;
  }

  void update(const PositionObserverInput<T>& in, T dt_s) {
    if (!initialized_ && math::all_finite(in.known_acceleration_m_s2) && math::all_finite(in.velocity_error_m_s)) {
      initialize(in.velocity_error_m_s);
    }
    const typename ObserverSampleGate<T>::Decision decision = gate_.judge(in, dt_s);
    using Verdict = typename ObserverSampleGate<T>::Verdict;
    if (decision.verdict == Verdict::kReject) return;
    if (decision.verdict == Verdict::kGap) {
      // The modelled disturbance is constant: z2 is its exact propagation. The state stands
      // one step ahead of the sample, hence the zero-innovation step after the re-anchor.
      z1_ = in.velocity_error_m_s;
      if (last_step_s_ > T(0)) euler_step(in, last_step_s_);
      return;
    }
    euler_step(in, decision.step_s);
    last_step_s_ = decision.step_s;
  }

  Vec3<T> disturbance_force_N() const { return params_.mass_kg * z2_; }
  const Vec3<T>& disturbance_acceleration_m_s2() const { return z2_; }
  bool initialized() const { return initialized_; }
  std::uint32_t rejected_input_count() const { return gate_.rejected_count(); }
  /// Gaps longer than max_step_s bridged by exact propagation.
  std::uint32_t gap_count() const { return gate_.gap_count(); }

 private:
  void euler_step(const PositionObserverInput<T>& in, T dt_s) {
    const Vec3<T> innovation = z1_ - in.velocity_error_m_s;
    const Vec3<T> z1_dot = in.known_acceleration_m_s2 + z2_ - params_.l1.cwiseProduct(innovation);
    const Vec3<T> z2_dot = -params_.l2.cwiseProduct(innovation);
    z1_ += dt_s * z1_dot;
    z2_ += dt_s * z2_dot;
  }

  Params params_{};
  ObserverSampleGate<T> gate_{};
  Vec3<T> z1_ = Vec3<T>::Zero();
  Vec3<T> z2_ = Vec3<T>::Zero();
  T last_step_s_ = T(0);
  bool initialized_ = false;
};

}  // namespace fc
