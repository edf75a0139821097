// Prescribed-performance envelope and error transform, paper Eqs. (20)-(26).
//
//   rho(t)   = (rho_0 - rho_inf) exp(-h t) + rho_inf                       (21)
//   lambda   = e / rho,   eps = atanh(lambda) = 0.5 ln((1+lambda)/(1-lambda))  (22)-(24)
//   r        = 1 / ((1 - lambda^2) rho),   v = rho_dot / rho                   (25)
//   eps_dot  = r (e_dot - e v)                                               (26)
//   r_dot    = 2 lambda r^2 (e_dot - e v) - r v   (derived, docs/derivation.md)
//   v_dot    = rho_ddot / rho - v^2
// The transform is singular at |e| = rho. It never produces NaN: lambda is clamped to
// +-lambda_max, and while clamped the transform reports `clamped` so the caller can use
// its defined fallback (the PPC law then acts as plain NDIC on that axis); r, eps and
// their derivatives are then those of the clamped lambda with lambda_dot = 0, so they
// stay bounded (an unclamped r_dot reached ~1e6 in a trial).
#pragma once

#include "firmware/math/scalar_math.hpp"

namespace fc {

template <typename T>
struct PerformanceEnvelopeAxis {
  T rho_0_m;
  T rho_inf_m;
  T decay_rate_1_s;  ///< h of Eq. (21).

  /// exp(-h t): the one transcendental of Eq. (21); rho and its derivatives share it.
  T decay(T t_s) const { return math::exp(-decay_rate_1_s * t_s); }
  // The *_from_decay forms are the same expressions with exp(-h t) passed in: the same
  // operations in the same order, so float and double give the same bits either way.
  T rho_from_decay_m(T decay) const { return (rho_0_m - rho_inf_m) * decay + rho_inf_m; }
  T rho_dot_from_decay_m_s(T decay) const { return -decay_rate_1_s * (rho_0_m - rho_inf_m) * decay; }
  T rho_ddot_from_decay_m_s2(T decay) const { return decay_rate_1_s * decay_rate_1_s * (rho_0_m - rho_inf_m) * decay; }
  T rho_m(T t_s) const { return rho_from_decay_m(decay(t_s)); }
  T rho_dot_m_s(T t_s) const { return rho_dot_from_decay_m_s(decay(t_s)); }
  T rho_ddot_m_s2(T t_s) const { return rho_ddot_from_decay_m_s2(decay(t_s)); }
  bool valid() const { return rho_0_m > rho_inf_m && rho_inf_m > T(0) && decay_rate_1_s > T(0); }
};

template <typename T>
struct PrescribedPerformanceState {
  T rho_m;
  T lambda;       ///< e / rho, after the clamp.
  T epsilon;      ///< transformed error.
  T epsilon_dot;
  T r;            ///< 1/((1-lambda^2) rho) [1/m]
  T r_dot;
  T v;            ///< rho_dot / rho [1/s]
  T v_dot;
  T e_dot_minus_e_v;  ///< e_dot - e v, the bracket shared by eps_dot and r_dot.
  bool clamped;
};

/// Largest |lambda| the transform evaluates. 0.999 keeps 1 - lambda^2 = 2e-3 well above
/// float resolution and eps = atanh(0.999) = 3.8 finite.
template <typename T>
inline constexpr T kLambdaMax = T(0.999);

template <typename T>
PrescribedPerformanceState<T> prescribed_performance_transform(const PerformanceEnvelopeAxis<T>& env, T t_s,
                                                               T e_m, T e_dot_m_s) {
  PrescribedPerformanceState<T> s{};
  const T decay = env.decay(t_s);  // one exp for rho, rho_dot and rho_ddot (was three)
  s.rho_m = env.rho_from_decay_m(decay);
  s.v = env.rho_dot_from_decay_m_s(decay) / s.rho_m;
  s.v_dot = env.rho_ddot_from_decay_m_s2(decay) / s.rho_m - s.v * s.v;
  const T lambda_raw = e_m / s.rho_m;
  s.clamped = !(math::abs(lambda_raw) < kLambdaMax<T>);  // also true for NaN
  s.lambda = s.clamped ? (lambda_raw < T(0) ? -kLambdaMax<T> : kLambdaMax<T>) : lambda_raw;
  s.epsilon = math::atanh(s.lambda);
  s.r = T(1) / ((T(1) - s.lambda * s.lambda) * s.rho_m);
  // While clamped lambda does not move, so its rate bracket is zero by definition.
  s.e_dot_minus_e_v = s.clamped ? T(0) : e_dot_m_s - e_m * s.v;
  s.epsilon_dot = s.r * s.e_dot_minus_e_v;
  // Near the clamp 2 lambda r^2 = 2 lambda / ((1 - lambda^2)^2 rho^2) exceeds Q31.32's 2^31
  // (|lambda| > 0.9986 at rho_inf = 0.01 m; at the clamp once rho < 0.0153 m) while r_dot
  // itself is in range: the campaign's diverging runs saturated that intermediate. Clamped,
  // the bracket is zero and r_dot = -r v exactly (0 - x == -x in every scalar type); not
  // clamped, the fixed-point build forms 2 lambda r (r (e_dot - e v)) = 2 lambda r eps_dot,
  // float and double keep the original order (their results unchanged bit for bit).
  if (s.clamped) {
    s.r_dot = T(0) - s.r * s.v;
  } else if constexpr (math::kIsFixed<T>) {
    s.r_dot = T(2) * s.lambda * s.r * s.epsilon_dot - s.r * s.v;
  } else {
    s.r_dot = T(2) * s.lambda * s.r * s.r * s.e_dot_minus_e_v - s.r * s.v;
  }
  return s;
}

}  // namespace fc
