// Higher-order sliding-mode (HOSM) observer of the attitude loop, paper Eqs. (17)-(19):
// a second-order Levant differentiator with the known input, per channel j:
//   v1 = -3 L^(1/3) |z1 - e|^(2/3) sign(z1 - e) + z2
//   v2 = -1.5 L^(1/2) |z2 - v1|^(1/2) sign(z2 - v1) + z3
//   z1' = v1,   z2' = known_j + v2,   z3' = -1.1 L sign(z3 - v2),
// where known_j = tau_j + f_Aj - theta_ddot_cmd_j (the commanded attitude acceleration
// is fed forward, so D_hat = z3 estimates only the lumped disturbance W tau_d plus model
// error), e_dot_hat = z2 and D_hat = z3.
//
// With s = z1 - e the recursion collapses (z2 - v1 = k1 |s|^(2/3) sign s, and
// z3 - v2 = k2' |s|^(1/3) sign s), so every sign in the observer is sign(s):
//   z1' = z2 - k1 phi1(s),  z2' = known + z3 - k2 phi2(s),  z3' = -k3 sign(s)
//   k1 = 3 L^(1/3), k2 = 1.5 sqrt(3) L^(2/3), k3 = 1.1 L, phi1 = |s|^(2/3) sgn, phi2 = |s|^(1/3) sgn.
//
// Discretisation (docs/derivation.md, "HOSM discretisation"):
//  * kImplicitEuler (default): backward Euler in s. The new s solves
//      s + dt k1 phi1(s) + dt^2 k2 phi2(s) + dt^3 k3 Sgn(s) = a,
//    a = z1 + dt z2 + dt^2 (known + z3) - e_new, whose left side is monotone, so the
//    solution is unique: s = 0 inside |a| <= dt^3 k3 (the sliding set, where Sgn takes
//    the value a / (dt^3 k3) and z3 moves smoothly), otherwise |s| = x^3 with x the
//    positive root of x^3 + dt k1 x^2 + dt^2 k2 x = |a| - dt^3 k3, found by a fixed
//    number of Newton steps from above (monotone convergence: the cubic is convex).
//    Chattering-free: the estimate does not jump by 1.1 L dt each step.
//  * kExplicitEuler: forward Euler of the printed equations (state, measurement and
//    input of the previous tick), kept for comparison; its z3 moves by +-1.1 L dt every
//    step (0.66 rad/s^2 at L = 600, dt = 1 ms).
// Failure modes: a non-finite input is rejected (state kept, counter incremented).
#pragma once

#include <cstdint>

#include "firmware/math/linear_algebra.hpp"
#include "firmware/math/scalar_math.hpp"

namespace fc {

enum class HosmDiscretisation { kImplicitEuler, kExplicitEuler };

template <typename T>
class HigherOrderSlidingModeObserver {
 public:
  struct Params {
    Vec3<T> lipschitz_rad_s3;  ///< L_Ao of Eq. (16): bound on |D_A_dot|.
    HosmDiscretisation discretisation = HosmDiscretisation::kImplicitEuler;
  };

  enum class ConfigureResult { kOk, kNonPositiveGain };

  /// Newton steps of the implicit update; from above on a convex cubic, 6 steps reach
  /// float resolution for every |a| the loop produces (tested).
  static constexpr int kNewtonSteps = 6;

  ConfigureResult configure(const Params& params) {
    for (int i = 0; i < 3; ++i) {
      if (!(params.lipschitz_rad_s3[i] > T(0))) return ConfigureResult::kNonPositiveGain;
    }
    params_ = params;
    for (int i = 0; i < 3; ++i) {
      const T l = params.lipschitz_rad_s3[i];
      const T l_cbrt = math::cbrt(l);
      k1_[i] = T(3) * l_cbrt;
      k2_[i] = T(1.5) * math::sqrt(T(3)) * l_cbrt * l_cbrt;
      k3_[i] = T(1.1) * l;
    }
    reset();
    return ConfigureResult::kOk;
  }

  void reset() {
    z1_.setZero();
    z2_.setZero();
    z3_.setZero();
    initialized_ = false;
  }

  /// Starts from the first measurement: z1 = e, z2 = the rate error seen by the gyro.
  void initialize(const Vec3<T>& error_rad, const Vec3<T>& error_rate_rad_s) {
    previous_error_ = error_rad;
    z1_ = error_rad;
    z2_ = error_rate_rad_s;
    z3_.setZero();
    initialized_ = true;
  }

  /// Advances the estimate by dt_s to the instant of `error_rad` (measured now), given
  /// the known part of e_ddot that the applied (post-saturation) torque produced over
  /// the interval that just ended.
  void update(const Vec3<T>& error_rad, const Vec3<T>& known_accel_rad_s2, T dt_s) {
    if (!math::all_finite(error_rad) || !math::all_finite(known_accel_rad_s2) || !(dt_s > T(0))) {
      ++rejected_input_count_;
      return;
    }
    for (int j = 0; j < 3; ++j) {
      if (params_.discretisation == HosmDiscretisation::kImplicitEuler) {
        implicit_step(j, error_rad[j], known_accel_rad_s2[j], dt_s);
      } else {
        explicit_step(j, previous_error_[j], known_accel_rad_s2[j], dt_s);
      }
    }
    previous_error_ = error_rad;
  }

  const Vec3<T>& error_estimate_rad() const { return z1_; }
  /// e_dot_hat of Eqs. (17)-(19).
  const Vec3<T>& error_rate_estimate_rad_s() const { return z2_; }
  /// D_A_hat of Eqs. (17)-(19).
  const Vec3<T>& lumped_disturbance_rad_s2() const { return z3_; }
  bool initialized() const { return initialized_; }
  std::uint32_t rejected_input_count() const { return rejected_input_count_; }

 private:
  /// Forward Euler from t_{k-1} to t_k: state, measurement and input all of t_{k-1}.
  void explicit_step(int j, T e, T known, T dt) {
    // As printed: v1, v2 from the current state, then forward Euler.
    const T v1 = -k1_[j] * math::signed_pow_two_thirds(z1_[j] - e) + z2_[j];
    const T v2 = -T(1.5) * math::sqrt(params_.lipschitz_rad_s3[j]) * math::signed_pow_half(z2_[j] - v1) + z3_[j];
    const T z3_dot = -k3_[j] * math::sign(z3_[j] - v2);
    z1_[j] += dt * v1;
    z2_[j] += dt * (known + v2);
    z3_[j] += dt * z3_dot;
  }

  void implicit_step(int j, T e, T known, T dt) {
    const T dt2 = dt * dt;
    const T a = z1_[j] + dt * z2_[j] + dt2 * (known + z3_[j]) - e;
    const T threshold = math::cube_times(dt, k3_[j]);  // dt^3 k3
    T phi1 = T(0);  // |s|^(2/3) sign(s) at the new step
    T phi2 = T(0);  // |s|^(1/3) sign(s)
    T sgn = a / threshold;  // the selection of Sgn(0) inside the sliding set
    if (math::abs(a) > threshold) {
      sgn = math::sign(a);
      const T rhs = math::abs(a) - threshold;
      const T b = dt * k1_[j];
      const T c = dt2 * k2_[j];
      T x = math::cbrt(rhs);  // p(cbrt(rhs)) >= 0: start above the root
      for (int n = 0; n < kNewtonSteps; ++n) {
        const T p = ((x + b) * x + c) * x - rhs;
        const T dp = (T(3) * x + T(2) * b) * x + c;
        x -= p / dp;
      }
      phi1 = sgn * x * x;
      phi2 = sgn * x;
    }
    z3_[j] -= dt * k3_[j] * sgn;
    z2_[j] += dt * (known + z3_[j] - k2_[j] * phi2);
    z1_[j] += dt * (z2_[j] - k1_[j] * phi1);
  }

  Params params_{Vec3<T>::Ones(), HosmDiscretisation::kImplicitEuler};
  Vec3<T> k1_ = Vec3<T>::Zero();
  Vec3<T> k2_ = Vec3<T>::Zero();
  Vec3<T> k3_ = Vec3<T>::Zero();
  Vec3<T> z1_ = Vec3<T>::Zero();
  Vec3<T> z2_ = Vec3<T>::Zero();
  Vec3<T> z3_ = Vec3<T>::Zero();
  Vec3<T> previous_error_ = Vec3<T>::Zero();  ///< e of the last tick, for the explicit scheme
  bool initialized_ = false;
  std::uint32_t rejected_input_count_ = 0;
};

}  // namespace fc
