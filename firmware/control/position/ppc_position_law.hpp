// Prescribed-performance composite dynamic inversion, paper Theorem 1, Eq. (27):
//   a_u = eta v/m - F_d_hat/m + p_ref_ddot + e_dot v + e v_dot
//         - (k_d eps_dot + k_p eps + r_dot (e_dot - e v)) / r
// which makes eps_ddot = -k_d eps_dot - k_p eps - r (F_d_hat - F_d)/m.
// Defined reaction outside the transform's domain: on an axis where |e| >= 0.999 rho the
// transform is clamped and that axis falls back to the composite NDI law (same gains, same
// observer) until the error is back inside; clamp_count() counts those axis-ticks.
//
// PpcLawForm::kBarrierGain (the flight configuration, docs/derivation.md section 21.1):
//   lambda_c = clamp(e / rho, -lambda_max, lambda_max),  beta = 1 / (1 - lambda_c^2)
//   a_u = eta v/m - F_d_hat/m + p_ref_ddot - k_d sqrt(beta) e_dot - k_p beta e
// Continuous and bounded in (e, e_dot) everywhere, no switch, no r^2 term; the restoring
// acceleration k_p beta e grows toward the edge and keeps growing (at k_p beta_max) beyond
// it, so a residual disturbance below k_p beta_max rho is held inside the envelope.
#pragma once

#include <array>
#include <cstdint>

#include "firmware/control/position/composite_ndi_position_law.hpp"
#include "firmware/control/prescribed_performance.hpp"

namespace fc {

enum class PpcLawForm { kPaper, kBarrierGain };

template <typename T>
class PpcPositionLaw {
 public:
  struct Params {
    typename CompositeNdiPositionLaw<T>::Params ndi{};
    std::array<PerformanceEnvelopeAxis<T>, 3> envelope{};
    PpcLawForm form = PpcLawForm::kPaper;
    /// kBarrierGain: |lambda| at which the gain stops growing (beta_max = 1/(1 - lambda_max^2)).
    T barrier_lambda_max = T(0.866);
    /// kBarrierGain: > 0: beta is taken from the error low-passed with this time constant
    /// (first order), not from the instantaneous error, so the gain rises against a slow
    /// residual but not with an oscillation (docs/derivation.md 21.8). 0: the instantaneous
    /// error (21.1).
    T barrier_error_time_constant_s = T(0);
  };

  void configure(const Params& params) {
    params_ = params;
    fallback_.configure(params.ndi);
  }

  Vec3<T> update(const PositionLawInput<T>& in) {
    if (params_.form == PpcLawForm::kBarrierGain) return barrier_gain_update(in);
    const Vec3<T> ndi = fallback_.update(in);
    Vec3<T> a_u;
    for (int i = 0; i < 3; ++i) {
      const PrescribedPerformanceState<T> s = prescribed_performance_transform(
          params_.envelope[static_cast<std::size_t>(i)], in.time_s, in.error_m[i], in.error_rate_m_s[i]);
      last_[static_cast<std::size_t>(i)] = s;
      if (s.clamped) {
        ++clamp_count_;
        a_u[i] = ndi[i];
        continue;
      }
      const T feedback = (params_.ndi.k_d_1_s[i] * s.epsilon_dot + params_.ndi.k_p_1_s2[i] * s.epsilon +
                          s.r_dot * s.e_dot_minus_e_v) /
                         s.r;
      a_u[i] = params_.ndi.drag_over_mass_1_s * in.velocity_m_s[i] - in.disturbance_accel_m_s2[i] +
               in.reference_accel_m_s2[i] + in.error_rate_m_s[i] * s.v + in.error_m[i] * s.v_dot - feedback;
    }
    return a_u;
  }

  /// beta of each axis at the last kBarrierGain update (1 at the centre of the envelope).
  const Vec3<T>& last_barrier_gain() const { return barrier_gain_; }
  void reset_counters() { clamp_count_ = 0; }
  /// Counters and the barrier's error filter (the next update starts it on its error).
  void reset() {
    reset_counters();
    filtered_error_m_.setZero();
    filter_time_s_ = T(0);
    filter_started_ = false;
  }
  /// The low-passed error beta was taken from at the last update. With
  /// barrier_error_time_constant_s 0 the filter is off: beta is taken from the input's error
  /// itself (not copied, this runs every position tick) and this stays where reset() left it.
  const Vec3<T>& barrier_error_m() const { return filtered_error_m_; }

  const std::array<PrescribedPerformanceState<T>, 3>& last_transform() const { return last_; }
  std::uint32_t clamp_count() const { return clamp_count_; }
  const Params& params() const { return params_; }

 private:
  Vec3<T> barrier_gain_update(const PositionLawInput<T>& in) {
    Vec3<T> a_u;
    const T lambda_max = params_.barrier_lambda_max;
    const Vec3<T>& gain_error_m = barrier_error(in);
    for (int i = 0; i < 3; ++i) {
      const PerformanceEnvelopeAxis<T>& env = params_.envelope[static_cast<std::size_t>(i)];
      const T lambda_raw = gain_error_m[i] / env.rho_m(in.time_s);
      // NaN compares false both ways: it lands on +lambda_max, so the gain stays finite.
      const T lambda = lambda_raw < lambda_max ? (lambda_raw > -lambda_max ? lambda_raw : -lambda_max) : lambda_max;
      if (!(math::abs(lambda_raw) < lambda_max)) ++clamp_count_;
      const T beta = T(1) / (T(1) - lambda * lambda);
      barrier_gain_[i] = beta;
      a_u[i] = params_.ndi.drag_over_mass_1_s * in.velocity_m_s[i] - in.disturbance_accel_m_s2[i] +
               in.reference_accel_m_s2[i] - params_.ndi.k_d_1_s[i] * math::sqrt(beta) * in.error_rate_m_s[i] -
               params_.ndi.k_p_1_s2[i] * beta * in.error_m[i];
    }
    return a_u;
  }

  /// The error beta is taken from: the input's own (by reference, the default path does no
  /// work) when the filter is off, else its first-order low-pass, backward Euler (stable for
  /// any step): x += dt/(T + dt) (e - x). A non-finite error or a non-positive step leaves
  /// the filter where it was.
  const Vec3<T>& barrier_error(const PositionLawInput<T>& in) {
    const T tau = params_.barrier_error_time_constant_s;
    if (!(tau > T(0))) return in.error_m;
    if (!filter_started_) {
      if (!math::all_finite(in.error_m)) return filtered_error_m_;
      filtered_error_m_ = in.error_m;
      filter_time_s_ = in.time_s;
      filter_started_ = true;
      return filtered_error_m_;
    }
    const T dt = in.time_s - filter_time_s_;
    if (!(dt > T(0)) || !math::all_finite(in.error_m)) return filtered_error_m_;
    filter_time_s_ = in.time_s;
    filtered_error_m_ += (dt / (tau + dt)) * (in.error_m - filtered_error_m_);
    return filtered_error_m_;
  }

  Params params_{};
  Vec3<T> filtered_error_m_ = Vec3<T>::Zero();
  T filter_time_s_ = T(0);
  bool filter_started_ = false;
  Vec3<T> barrier_gain_ = Vec3<T>::Ones();
  CompositeNdiPositionLaw<T> fallback_{};
  std::array<PrescribedPerformanceState<T>, 3> last_{};
  std::uint32_t clamp_count_ = 0;
};

}  // namespace fc
