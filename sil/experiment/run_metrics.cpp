#include "sil/experiment/run_metrics.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace sil {

double EnvelopeSpec::rho_m(std::size_t axis, double t_s) const {
  return (rho_0_m[axis] - rho_inf_m[axis]) * std::exp(-decay_rate_1_s[axis] * t_s) + rho_inf_m[axis];
}

RunMetrics::RunMetrics(const EnvelopeSpec& envelope, double window_start_s, double window_end_s,
                       double final_window_start_s, double final_window_end_s, double tilt_limit_deg)
    : envelope_(envelope),
      window_start_s_(window_start_s),
      window_end_s_(window_end_s),
      final_window_start_s_(final_window_start_s),
      final_window_end_s_(final_window_end_s),
      tilt_limit_deg_(tilt_limit_deg) {}

void RunMetrics::add_sample(double t_s, const std::array<double, 3>& error_m, const std::array<double, 3>& euler_rad,
                            const std::array<double, 4>& rotor_speed_rad_s) {
  if (t_s <= window_start_s_) window_started_ = true;
  ++samples_;
  s_.final_time_s = t_s;
  bool violated = false;
  bool tumble_now = false;
  for (std::size_t i = 0; i < 3; ++i) {
    const double e = error_m[i];
    if (!std::isfinite(e)) {
      s_.finite = false;
      continue;
    }
    const double ratio = std::abs(e) / envelope_.rho_m(i, t_s);
    s_.max_err_over_rho[i] = std::max(s_.max_err_over_rho[i], ratio);
    if (ratio >= 1.0) {
      violated = true;
      if (!s_.first_violation_s[i]) s_.first_violation_s[i] = t_s;
    }
    sum_sq_[i] += e * e;
    if (t_s >= window_start_s_ && t_s <= window_end_s_) {
      s_.max_abs_err_window_m[i] = std::max(s_.max_abs_err_window_m[i], std::abs(e));
    }
    if (final_window_start_s_ >= 0.0 && t_s >= final_window_start_s_ && t_s <= final_window_end_s_) {
      final_window_max_[i] = std::max(final_window_max_[i], std::abs(e));
    }
    if (std::abs(e) > kTumbleError_m) tumble_now = true;
  }
  if (violated) ++s_.envelope_violations;
  // Tilt of the body z axis from the vertical: cos(tilt) = cos(phi) cos(theta).
  const double cos_tilt = std::cos(euler_rad[0]) * std::cos(euler_rad[1]);
  if (!std::isfinite(cos_tilt)) s_.finite = false;
  const double tilt_deg = std::acos(std::clamp(cos_tilt, -1.0, 1.0)) * 180.0 / std::numbers::pi;
  s_.max_tilt_deg = std::max(s_.max_tilt_deg, tilt_deg);
  if (tilt_deg > tilt_limit_deg_) ++s_.true_tilt_over_limit_ticks;
  if (tilt_deg > kTumbleTilt_deg || !std::isfinite(cos_tilt)) tumble_now = true;
  if (tumble_now && !s_.tumbled) {
    s_.tumbled = true;
    s_.first_tumble_s = t_s;
  }
  for (double w : rotor_speed_rad_s) {
    if (!std::isfinite(w)) {
      s_.finite = false;
      continue;
    }
    rotor_min_ = std::min(rotor_min_, w);
    rotor_max_ = std::max(rotor_max_, w);
  }
}

RunSummary RunMetrics::summary() const {
  RunSummary out = s_;
  // 1 us of slack: t_s is a tick count times 1 ms in floating point.
  out.window_flown = window_started_ && samples_ > 0 && s_.final_time_s >= window_end_s_ - 1e-6;
  for (std::size_t i = 0; i < 3; ++i) {
    out.rms_err_m[i] = samples_ > 0 ? std::sqrt(sum_sq_[i] / static_cast<double>(samples_)) : 0.0;
  }
  // A window is reported only if the flight covered it to its end.
  if (out.window_flown) out.window_err_m = s_.max_abs_err_window_m;
  if (samples_ > 0 && final_window_start_s_ >= 0.0 && s_.final_time_s >= final_window_end_s_ - 1e-9) {
    out.final_window_err_m = final_window_max_;
  }
  out.rotor_speed_min_rad_s = samples_ > 0 ? rotor_min_ : 0.0;
  out.rotor_speed_max_rad_s = samples_ > 0 ? rotor_max_ : 0.0;
  return out;
}

}  // namespace sil
