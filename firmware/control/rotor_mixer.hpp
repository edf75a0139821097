// Rotor mixer: inverts Eq. (1) for the squared rotor speeds, then clamps to the ESCs'
// range [w_min, w_max].
//   w1^2 = A/4 - Q/2 + R/4,  w2^2 = A/4 + P/2 - R/4,
//   w3^2 = A/4 + Q/2 + R/4,  w4^2 = A/4 - P/2 - R/4,
// with A = Y_L/C_L, P = tau_phi/(r C_L), Q = tau_theta/(r C_L), R = tau_psi/b
// (ERRATA: the printed yaw column has the opposite sign).
// Eq. (1) is then evaluated on the clamped speeds, giving the lift and torque the
// rotors really produce: that is what the HOSM observer must be fed.
// Failure mode: a non-finite request is rejected (counted) and the last valid output is
// repeated (all rotors at the minimum speed before the first valid request); the clamp
// keeps every output finite and inside the range.
#pragma once

#include <array>
#include <cstdint>

#include "firmware/math/linear_algebra.hpp"
#include "firmware/math/scalar_math.hpp"

namespace fc {

template <typename T>
struct MixerOutput {
  Vec4<T> rotor_speed_rad_s;
  T achieved_lift_N;
  Vec3<T> achieved_torque_N_m;
  bool saturated;
};

template <typename T>
class RotorMixer {
 public:
  struct Params {
    T lift_coeff_N_s2 = T(2.98e-5);
    T yaw_torque_coeff_N_m_s2 = T(2e-6);
    T arm_length_m = T(0.2);
    T rotor_speed_min_rad_s = T(60);
    T rotor_speed_max_rad_s = T(500);
  };

  enum class ConfigureResult { kOk, kBadCoefficient, kBadSpeedRange };

  ConfigureResult configure(const Params& p) {
    if (!(p.lift_coeff_N_s2 > T(0)) || !(p.yaw_torque_coeff_N_m_s2 > T(0)) || !(p.arm_length_m > T(0))) {
      return ConfigureResult::kBadCoefficient;
    }
    if (!(p.rotor_speed_min_rad_s >= T(0)) || !(p.rotor_speed_max_rad_s > p.rotor_speed_min_rad_s)) {
      return ConfigureResult::kBadSpeedRange;
    }
    params_ = p;
    return ConfigureResult::kOk;
  }

  /// Squared rotor speeds that produce (lift, torque) exactly, before any clamp.
  Vec4<T> squared_speeds(T lift_N, const Vec3<T>& torque_N_m) const {
    const T a = lift_N / params_.lift_coeff_N_s2;
    const T p = torque_N_m[0] / (params_.arm_length_m * params_.lift_coeff_N_s2);
    const T q = torque_N_m[1] / (params_.arm_length_m * params_.lift_coeff_N_s2);
    const T r = torque_N_m[2] / params_.yaw_torque_coeff_N_m_s2;
    return Vec4<T>(T(0.25) * a - T(0.5) * q + T(0.25) * r, T(0.25) * a + T(0.5) * p - T(0.25) * r,
                   T(0.25) * a + T(0.5) * q + T(0.25) * r, T(0.25) * a - T(0.5) * p - T(0.25) * r);
  }

  /// Eq. (1): lift [N] and body torque [N m] of four rotor speeds.
  void forward(const Vec4<T>& w, T& lift_N, Vec3<T>& torque_N_m) const {
    const Vec4<T> w2 = w.cwiseProduct(w);
    lift_N = params_.lift_coeff_N_s2 * w2.sum();
    torque_N_m[0] = params_.arm_length_m * params_.lift_coeff_N_s2 * (w2[1] - w2[3]);
    torque_N_m[1] = params_.arm_length_m * params_.lift_coeff_N_s2 * (w2[2] - w2[0]);
    torque_N_m[2] = params_.yaw_torque_coeff_N_m_s2 * (w2[0] - w2[1] + w2[2] - w2[3]);
  }

  MixerOutput<T> mix(T lift_N, Vec3<T> torque_N_m) {
    if (!math::is_finite(lift_N) || !math::all_finite(torque_N_m)) {
      ++rejected_input_count_;
      if (has_last_) return last_;
      lift_N = T(0);
      torque_N_m.setZero();
    }
    const Vec4<T> w2 = squared_speeds(lift_N, torque_N_m);
    const T lo = params_.rotor_speed_min_rad_s * params_.rotor_speed_min_rad_s;
    const T hi = params_.rotor_speed_max_rad_s * params_.rotor_speed_max_rad_s;
    MixerOutput<T> out{};
    out.saturated = false;
    for (int i = 0; i < 4; ++i) {
      const T clamped = math::clamp(w2[i], lo, hi);
      out.saturated = out.saturated || clamped != w2[i];
      out.rotor_speed_rad_s[i] = math::sqrt(clamped);
    }
    if (out.saturated) ++saturation_count_;
    forward(out.rotor_speed_rad_s, out.achieved_lift_N, out.achieved_torque_N_m);
    last_ = out;
    has_last_ = true;
    return out;
  }

  std::uint32_t saturation_count() const { return saturation_count_; }
  std::uint32_t rejected_input_count() const { return rejected_input_count_; }
  const Params& params() const { return params_; }

 private:
  Params params_{};
  std::uint32_t saturation_count_ = 0;
  std::uint32_t rejected_input_count_ = 0;
  MixerOutput<T> last_{};
  bool has_last_ = false;
};

}  // namespace fc
